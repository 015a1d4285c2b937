#pragma once
// Synthetic roads from analytic pieces (straight, arc, clothoid), for tests and
// for the study's roads.
//
// The pieces' curvature is piecewise linear in s and jumps between pieces. Each
// joint is smoothed by a blend of width T centred on it,
//   kappa = f_left + (f_right - f_left) * S((s - joint) / T + 1/2),
//   S(t) = 6 t^5 - 15 t^4 + 10 t^3,
// with f_left, f_right the two pieces' linear curvature continued across the
// joint. S has zero first and second derivatives at both ends, so the profile is
// C2; S(t) + S(1 - t) = 1 makes the blend antisymmetric about the joint, so a
// step keeps its integral (the heading change of every piece is kept); and the
// blend stays between the two sides, so an arc keeps its own |kappa| over its
// middle (T is limited to half of each neighbour so that middle exists).
#include <span>
#include <vector>

#include "road/path_point.hpp"
#include "road/pose.hpp"

namespace advroad {

// Curvature linear from kappa_start to kappa_end over length; the attributes hold
// over the whole piece.
struct RoadPiece {
  double length = 0.0;
  double kappa_start = 0.0;
  double kappa_end = 0.0;
  double speed_limit = 13.89;
  LaneWidths widths{};

  static RoadPiece straight(double length, double speed_limit, LaneWidths widths = {});
  static RoadPiece arc(double length, double kappa, double speed_limit, LaneWidths widths = {});
  static RoadPiece clothoid(double length, double kappa_start, double kappa_end, double speed_limit,
                            LaneWidths widths = {});
};

// The smoothed C2 curvature profile of a list of pieces, s = 0 at the first start.
class SmoothedCurvatureProfile {
 public:
  // Throws InputError for an empty list, a non-positive or non-finite length,
  // curvature, speed limit or width, or a non-positive transition length.
  SmoothedCurvatureProfile(std::span<const RoadPiece> pieces, double transition_length);

  double kappa(double s) const;
  double length() const { return starts_.back(); }
  // s at which piece i starts (i = piece count gives the end).
  double piece_start(std::size_t i) const { return starts_[i]; }
  std::size_t piece_count() const { return pieces_.size(); }
  const RoadPiece& piece(std::size_t i) const { return pieces_[i]; }

 private:
  double linear(std::size_t piece, double s) const;  // piece's own kappa, continued
  double blend_at_joint(std::size_t joint, double s) const;

  std::vector<RoadPiece> pieces_;
  std::vector<double> starts_;      // piece starts plus the end
  std::vector<double> half_blend_;  // per joint (index = piece after it), T / 2
};

// Centreline points every <= spacing along the pieces from `start` (plus one at
// every piece start, carrying that piece's attributes), by integrating the
// smoothed curvature with RK4: the points lie on a curve whose curvature is the
// smoothed profile.
std::vector<PathPoint> sample_pieces(const Pose2& start, std::span<const RoadPiece> pieces, double transition_length,
                                     double spacing);

}  // namespace advroad
