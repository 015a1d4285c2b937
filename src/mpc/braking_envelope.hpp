#pragma once
// The braking envelope of SPEC section 8.1: the largest speed V(s) from which the
// backup manoeuvre (mu = 0, d held in the Z_DD band by steady-state steering, braking
// with what U(v) leaves) respects everything known ahead and ends as the assumption
// beyond the known road requires. Computed by a backward pass on a grid; the NLP uses
// a smooth under-approximation (a C2 uniform cubic B-spline that never lies above the
// grid values) with exact derivatives.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <type_traits>
#include <vector>

#include "mpc/mpc_config.hpp"  // BeyondKnown
#include "road/road_view.hpp"
#include "road/uniform_bspline.hpp"

namespace advroad::mpc {


struct EnvelopeInput {
  const RoadView* road = nullptr;  // curvature, speed limit
  double s_begin = 0.0;            // the grid starts at or before this s
  double s_known = 0.0;            // the end of the road that no longer changes
  double a_max = 1.6;              // radius of U(v) [m/s^2] (the planning a_max)
  double d_max = 0.0;              // largest |d| of the band the backup holds [m]
  double v_bar = 35.0;             // top speed [m/s]
  BeyondKnown beyond = BeyondKnown::stop;
  double kmax_unknown = 0.2;              // [1/m], adversarial_road only
  std::span<const double> obstacles_s;    // points where V = 0 (those 1 m behind s_begin ignored)
  double spacing = 1.0;                   // grid spacing [m], in (0, 1]
  // The backup brakes with what U(v) leaves less a reserve of (1 - brake_fraction)
  // a_max (sound for any fraction in (0, 1]; below 1 the plan can brake harder than the
  // envelope assumes, which absorbs the plant's mismatch instead of leaving the next
  // NLP infeasible). On a straight that is brake_fraction a_max. A reserve in
  // proportion to what U(v) leaves would vanish at the lateral limit, where a heading
  // error of a few mrad already takes all of it: measured on the country road at
  // 2 s, 3 fallback steps in a bend at 22 m/s instead of none.
  double brake_fraction = 1.0;
};

// What the envelope's backup brakes with at lateral acceleration a_lat: what U(v) of
// a_max leaves, less the reserve (1 - brake_fraction) a_max (EnvelopeInput says why
// the reserve is absolute); never negative. The fallback's law (BackupTracker) must
// brake at least this much for the envelope's argument to hold.
double envelope_backup_brake(double a_lat, double a_max, double brake_fraction);

class BrakingEnvelope {
 public:
  BrakingEnvelope() = default;
  // The backward pass of SPEC 8.1 on the grid s_i = i h (anchored at s = 0, so that
  // the grids of successive steps coincide), from the last grid point at or before
  // s_known (or the first obstacle) down to s_begin.
  static BrakingEnvelope compute(const EnvelopeInput& in);

  bool empty() const { return values_.empty(); }
  // Where the car must have stopped: the first obstacle ahead, or s_known when the
  // assumption beyond it is `stop`; infinite otherwise. (V = 0 there does not keep a
  // plan from passing the point and stopping behind it: the terminal node's s is
  // bounded by it as well.)
  double stop_by() const { return stop_by_; }
  // Where the smooth envelope has fallen to 0 for good (the spline's last control
  // points are the stop's V = 0; min over their supports spreads the zero about two
  // spacings back): from here on a terminal state must be at rest. Infinite when the
  // envelope does not end in a stop.
  double rest_from() const { return rest_from_; }
  double spacing() const { return h_; }
  // Grid point i: s = (first_ + i) h, value V_i.
  int grid_points() const { return static_cast<int>(values_.size()); }
  double grid_s(int i) const { return (first_ + i) * h_; }
  double grid_value(int i) const { return values_[i]; }
  // The grid values linearly interpolated between grid points, held at the ends: not
  // the envelope itself, for reports and tests.
  double grid_at(double s) const;

  // The smooth envelope of V^2: on [s_i, s_{i+1}] a convex combination of four control
  // points, each the minimum of V^2 over its basis function's support, so never above
  // min(V_i, V_{i+1})^2; C2, constant beyond the grid's ends. Any scalar T (AutoDiff):
  // only T arithmetic with doubles.
  //
  // Why V^2: the terminal set needs the smooth envelope itself to be one the backup
  // can follow (from v <= V_s(s), braking keeps v <= V_s), i.e. d(V_s^2)/ds >= -2 b.
  // Braking at a constant rate is linear in v^2, which the cubic B-spline reproduces;
  // the minimum over the support shifts such a ramp by two spacings, and where it
  // meets the stop (a convex kink) the spline keeps its slopes between the data's.
  // A spline of V instead lies below a braking ramp by a growing margin towards the
  // stop (V^2 = 2 b (s_end - s) is steep in V there), and a plan that ends on it
  // cannot follow it: measured, 16 infeasible steps before a stop.
  // Where b changes along s (curvature, speed) the spline's slope on [s_i, s_{i+1}]
  // comes from the grid's intervals up to three spacings ahead; compute() evaluates
  // each interval's braking over that reach, so d(V_s^2)/ds >= -2 b(s, V_s(s))
  // everywhere.
  template <class T>
  T smooth_sq(const T& s) const;
  // sqrt of smooth_sq (for the warm start and reports).
  double smooth(double s) const { return std::sqrt(std::max(0.0, smooth_sq(s))); }

  // Where braking from speed v at s (the backup at the largest rate U(v) leaves, on
  // the grid's curvature) comes to a stop; at most the grid's end.
  double stop_position(double s, double v) const;

 private:
  template <class T>
  static double plain(const T& x) {
    if constexpr (std::is_same_v<T, double>) {
      return x;
    } else {
      return plain(x.value());
    }
  }

  // Ghost points beyond each end of the grid (values held), so that the spline's
  // first and last intervals are flat: C2 constant extrapolation.
  static constexpr int kPad = 3;
  double h_ = 1.0;
  double stop_by_ = std::numeric_limits<double>::infinity();
  double rest_from_ = std::numeric_limits<double>::infinity();
  long first_ = 0;                // grid index of the first point
  std::vector<double> values_;    // V_i
  std::vector<double> brake_;     // b_i of interval [s_i, s_{i+1}] at V_i (stop_position)
  std::vector<double> control_;   // spline control points of V^2, over the padded grid
};

template <class T>
T BrakingEnvelope::smooth_sq(const T& s) const {
  static constexpr bspline::Blending<3> kBasis = bspline::blending_matrix<3>();
  const int intervals = static_cast<int>(control_.size()) - 3;  // of the padded grid
  const double origin = (first_ - kPad) * h_;
  const double u = (plain(s) - origin) / h_;
  if (u <= 0.0 || u >= intervals) {
    T held = s * 0.0;  // a T with zero derivatives
    held = held + control_[u <= 0.0 ? 0 : control_.size() - 1];
    return held;
  }
  const int q = std::min(static_cast<int>(u), intervals - 1);
  const T t = (s - (origin + q * h_)) / h_;
  std::array<double, 4> poly{};
  for (int j = 0; j < 4; ++j)
    for (int m = 0; m < 4; ++m) poly[m] += kBasis[j][m] * control_[q + j];
  T result = t * poly[3] + poly[2];
  result = result * t + poly[1];
  result = result * t + poly[0];
  return result;
}

}  // namespace advroad::mpc
