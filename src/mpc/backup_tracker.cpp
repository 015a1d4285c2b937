#include "mpc/backup_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mpc/adaptive_kmax.hpp"
#include "mpc/admissible.hpp"
#include "safeset/discriminating_domain.hpp"

namespace advroad::mpc {

double BackupTracker::held_offset(double d_b, const LaneWidths& lane) const {
  const OffsetBand band = dd_offset_band(car_, lane);
  if (band.empty()) return 0.5 * (lane.left - lane.right);
  return std::clamp(std::isfinite(d_b) ? d_b : 0.0, band.lower, band.upper);
}

LaneWidths BackupTracker::narrowest_ahead(const PathState<double>& x, const RoadView& road, double factor,
                                          double step) const {
  // A non-finite state has no window (the lane at the car); the window ends with the road.
  if (!std::isfinite(x.s) || !std::isfinite(x.v)) return road.widths(x.s);
  LookaheadWindow window = kmax_lookahead(x.s, std::max(0.0, x.v), brake_a_max_, factor);
  window.end = std::max(window.begin, std::min(window.end, road.length()));
  return narrowest_lane(road, window, step);
}

double BackupTracker::steady_lateral(const PathState<double>& x, double kappa) const {
  const double v = std::max(0.0, x.v);
  const double room = 1.0 - std::abs(x.d * kappa);
  return room > 0.0 ? v * v * std::abs(kappa) / room : std::numeric_limits<double>::infinity();
}

double BackupTracker::braking(const PathState<double>& x, double kappa) const {
  return braking_at(steady_lateral(x, kappa));
}

double BackupTracker::braking_at(double steady) const {
  const double a_plan = brake_a_max_;
  // Beyond the centre of curvature (no steady state) the margin itself: no braking.
  if (!std::isfinite(steady)) return 0.0;
  if (steady <= a_plan) return brake_fraction_ * std::sqrt(a_plan * a_plan - steady * steady);
  // Above the margin: the overspeed's excess, at most what the car's U(v) leaves there.
  const double excess = std::sqrt(steady * steady - a_plan * a_plan);
  const double reserve = std::sqrt(std::max(0.0, car_.a_comb_max * car_.a_comb_max - a_plan * a_plan));
  return brake_fraction_ * std::min(excess, reserve);
}

Input<double> BackupTracker::input(const PathState<double>& x, double d_b, const RoadView& road,
                                   double min_brake) const {
  const double kappa = road.curvature(x.s).kappa;
  const double L = car_.wheelbase;
  const double w = gains_.natural_frequency;
  const double v_f = std::max(std::max(0.0, x.v), gains_.min_speed);
  const double k_d = L * w * w / (v_f * v_f);
  const double k_mu = 2.0 * gains_.damping * w * L / v_f;
  const double e = x.d - held_offset(d_b, road.widths(x.s));
  const double room = 1.0 - x.d * kappa;
  // Beyond the road's centre of curvature (room <= 0) the path coordinates break down:
  // no steady-state term, the feedback alone.
  const double steady = room > 0.0 ? kappa * L * std::cos(x.mu) / room : 0.0;
  double delta = std::atan(steady - k_d * e - k_mu * std::sin(x.mu));
  const double v = std::max(0.0, x.v);
  const double a_lat = steady_lateral(x, kappa);
  double brake = braking_at(a_lat);
  if (a_lat <= brake_a_max_) brake = std::max(brake, min_brake);
  brake = std::min(brake, v / ts_);
  if (v > 0.0 && std::isfinite(delta)) {
    const double a_max = car_.a_comb_max;
    if (a_lat <= brake_a_max_) {
      // Within the margin the correction comes first up to the planning margin's
      // lateral a_plan: the braking gets what such a steering leaves in U(v), at least
      // sqrt(a_max^2 - a_plan^2), and the steering the room that braking leaves.
      const double a_steer = std::min(v * v * std::abs(std::tan(delta)) / L, brake_a_max_);
      brake = std::min(brake, std::sqrt(std::max(0.0, a_max * a_max - a_steer * a_steer)));
    }
    // The steering gets its room in U(v) (lateral at most sqrt(a_max^2 - b^2)); above
    // the margin that is all: the overspeed braking comes first.
    const double lateral_room = std::sqrt(std::max(0.0, a_max * a_max - brake * brake));
    const double delta_room = std::atan(lateral_room * L / (v * v));
    delta = std::clamp(delta, -delta_room, delta_room);
  }
  // The projection clips the steering to its range and the lateral budget and trims
  // the braking to what U(v) leaves (a few ulps at most); a non-finite component
  // becomes 0.
  return project_to_admissible({delta, -brake}, x.v, car_);
}

}  // namespace advroad::mpc
