#pragma once
// The road: a reference path parametrised by arc length s, with C2 curvature,
// speed limit and lane half-widths, and the Frenet geometry the vehicle is
// measured against.
//
// Built from a polyline of centreline points (lane shapes from SUMO) or from
// analytic pieces. Pipeline (see centreline_spline.hpp and curvature_spline.hpp
// for the why):
//   polyline --resample along segments--> weighted samples (s = cumulative chord)
//            --penalised quintic smoothing spline--> r(s) = (x(s), y(s))
//            --turn rate at the knots, cubic quasi-interpolant--> kappa(s).
// The geometry (pose, to_global, project) is r(s) and its tangent direction; kappa
// is the spline of that same curve's turn rate d heading / ds, so the heading
// change over any window equals the integral of kappa up to the O(h^4) error of
// the quasi-interpolant. s is the cumulative chord length of the input vertices
// (on a bend it falls short of the arc length of r by (c kappa)^2 / 24 relative,
// c the vertex spacing: 2e-4 for 1 m on R = 15 m).
#include <Eigen/Core>
#include <algorithm>
#include <span>
#include <string>

#include "road/centreline_spline.hpp"
#include "road/curvature_spline.hpp"
#include "road/path_point.hpp"
#include "road/polyline_samples.hpp"
#include "road/pose.hpp"
#include "road/road_pieces.hpp"
#include "road/road_view.hpp"
#include "road/step_profile.hpp"

namespace advroad {

struct RoadOptions {
  // [m] knot spacing of the geometry and curvature splines; also the step at
  // which polyline segments are resampled.
  double knot_spacing = 0.5;
  // [m] length over which the fit smooths: a corner is rounded over about this
  // length; bends of radius >> this keep their curvature (see CentrelineSpline).
  double smoothing_length = 3.0;
  // [m] extra weight of an input vertex, as if it stood for this much polyline.
  double vertex_weight = 1.0;
  // [m] the fit is reweighted until every vertex is this close to the path
  // (across it), within max_vertex_boost: see Road::refit.
  double fidelity_tolerance = 0.015;
  double max_vertex_boost = 100.0;
  // [m] a point this close to the previous one is a duplicate and dropped.
  double duplicate_distance = 1e-3;
  // [m] how far behind the old far end extend() may change the road; at least
  // 10 knot spacings (the end of a fit is less certain than its middle).
  double refit_length = 15.0;
  // [m] project(): a foot found from the hint with |d| above this is checked
  // against the globally nearest point, and the nearer one is taken.
  double capture_distance = 5.0;
  // [m] project(): how far along s the search from the hint may walk before it
  // falls back to a global search.
  double search_window = 50.0;

  void validate() const;  // InputError naming the bad option
};

struct PieceRoadOptions {
  double transition_length = 4.0;  // [m] width of the C2 blend at each joint
  double sample_spacing = 0.25;    // [m] of the points the pieces are sampled to
  // The points are exact, so the fit only needs to resolve the blends.
  RoadOptions fit{.knot_spacing = 0.25, .smoothing_length = 0.15};
};

class Road final : public RoadView {
 public:
  // Throws InputError for fewer than two distinct points, a bad point/option, or a
  // road of more than 2e6 knot intervals (1000 km at the default spacing).
  static Road from_polyline(std::span<const PathPoint> points, const RoadOptions& options = {});
  // The pieces sampled by sample_pieces() and fitted as a polyline.
  static Road from_pieces(const Pose2& start, std::span<const RoadPiece> pieces,
                          const PieceRoadOptions& options = {});

  // Known road: s in [start(), length()]; start() is 0 until trim_before().
  double start() const { return start_; }
  double length() const override { return end_; }
  // While the road may still be extended (set_open_end(true)), the last refit_length
  // metres can change: they are not settled yet.
  double settled_length() const override {
    return open_end_ ? std::max(start_, end_ - options_.refit_length) : end_;
  }
  // Whether more road will be appended at the far end (a road fed piecewise).
  void set_open_end(bool open) { open_end_ = open; }
  // O(1), no allocation. Held constant (derivatives 0) outside the known road.
  CurvatureSample curvature(double s) const override { return kappa_.at(s); }
  double speed_limit(double s) const override { return speed_limits_.at(s); }
  LaneWidths widths(double s) const override { return widths_.at(s); }
  // Exact max |kappa| of the spline over [s0, s1] clamped to the known road.
  double max_abs_curvature(double s0, double s1) const override { return kappa_.max_abs(s0, s1); }

  // Centreline point and direction of travel at s. Outside the known road the
  // path continues on the arc of the end curvature (consistent with kappa).
  Pose2 pose(double s) const;
  // Global position and yaw of the Frenet pose (s, d, mu); yaw wrapped to (-pi, pi].
  Pose2 to_global(double s, double d, double mu) const;
  // The foot point of (x, y) on the path: the local minimum of the distance
  // reached by descending from s_hint (the right branch where the road passes
  // near itself), with a global search if that walk fails or lands farther than
  // capture_distance. mu wrapped to (-pi, pi]. s may leave the known road by up
  // to 20 m on the end arcs.
  FrenetPose project(double x, double y, double yaw, double s_hint) const;

  // Appends points at the far end; duplicates (also of the current last point)
  // are dropped, their attributes still apply from that s on. s of existing
  // points does not change; the road changes only after length() - refit_length.
  // Returns the number of points appended. Throws InputError (and changes nothing)
  // for a bad point or when the road would exceed 2e6 knot intervals.
  std::size_t extend(std::span<const PathPoint> points);
  // Forgets the road before s (kept: at least refit_length plus a margin behind
  // the end). s values, and everything at and after start(), do not change.
  void trim_before(double s);

  const RoadOptions& options() const { return options_; }
  // Spline intervals held; memory is proportional (trim_before bounds it).
  int stored_intervals() const { return geometry_.interval_count(); }

 private:
  struct SameWidths {
    bool operator()(const LaneWidths& a, const LaneWidths& b) const {
      return a.left == b.left && a.right == b.right;
    }
  };
  // Local frame of the path at s, relative to origin_.
  struct Frame {
    Eigen::Vector2d r;
    Eigen::Vector2d tangent;  // unit
    double heading;
    double turn_rate;  // d heading / ds
    double speed;      // |dr/ds|
  };

  explicit Road(const RoadOptions& options);
  bool append(const PathPoint& point);  // validated; false for a duplicate
  void check_extent(std::span<const PathPoint> points, const std::string& what) const;
  std::vector<FitSample>::iterator first_sample_at(double s);
  void refit(int first_free_control);
  bool boost_missed_vertices(double from);
  Frame frame(double s) const;
  double foot_residual(const Eigen::Vector2d& p, double s) const;
  double descend_to_foot(const Eigen::Vector2d& p, double s, double max_walk, bool& found) const;
  double refine_foot(const Eigen::Vector2d& p, double behind, double ahead) const;
  double nearest_knot_s(const Eigen::Vector2d& p) const;

  RoadOptions options_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();  // all geometry is relative to it
  PolylineSamples samples_;
  std::size_t vertex_count_ = 0;
  CentrelineSpline geometry_;
  CurvatureSpline kappa_;
  StepProfile<double> speed_limits_;
  StepProfile<LaneWidths, SameWidths> widths_;
  double start_ = 0.0;
  double end_ = 0.0;
  bool open_end_ = false;
};

}  // namespace advroad
