#include "road/road_pieces.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "model/error.hpp"

namespace advroad {
namespace {

double smoother_step(double t) {
  if (t <= 0.0) return 0.0;
  if (t >= 1.0) return 1.0;
  return t * t * t * (t * (6.0 * t - 15.0) + 10.0);
}

void validate_piece(const RoadPiece& piece, std::size_t index) {
  const std::string where = "road piece " + std::to_string(index);
  if (!(std::isfinite(piece.length) && piece.length > 0.0)) {
    std::ostringstream message;
    message << where << ": length must be positive and finite, got " << piece.length;
    throw InputError(message.str());
  }
  if (!std::isfinite(piece.kappa_start) || !std::isfinite(piece.kappa_end)) {
    throw InputError(where + ": curvature must be finite");
  }
  validate_path_point({0.0, 0.0, piece.speed_limit, piece.widths}, where);
}

struct PathState {
  double x, y, heading;
};

}  // namespace

RoadPiece RoadPiece::straight(double length, double speed_limit, LaneWidths widths) {
  return {length, 0.0, 0.0, speed_limit, widths};
}
RoadPiece RoadPiece::arc(double length, double kappa, double speed_limit, LaneWidths widths) {
  return {length, kappa, kappa, speed_limit, widths};
}
RoadPiece RoadPiece::clothoid(double length, double kappa_start, double kappa_end, double speed_limit,
                              LaneWidths widths) {
  return {length, kappa_start, kappa_end, speed_limit, widths};
}

SmoothedCurvatureProfile::SmoothedCurvatureProfile(std::span<const RoadPiece> pieces, double transition_length)
    : pieces_(pieces.begin(), pieces.end()) {
  if (pieces_.empty()) throw InputError("road pieces: the list is empty");
  if (!(std::isfinite(transition_length) && transition_length > 0.0)) {
    std::ostringstream message;
    message << "road pieces: transition length must be positive and finite, got " << transition_length;
    throw InputError(message.str());
  }
  starts_.push_back(0.0);
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    validate_piece(pieces_[i], i);
    starts_.push_back(starts_.back() + pieces_[i].length);
  }
  half_blend_.assign(pieces_.size(), 0.0);
  for (std::size_t i = 1; i < pieces_.size(); ++i) {
    const double shortest_half = 0.5 * std::min(pieces_[i - 1].length, pieces_[i].length);
    half_blend_[i] = 0.5 * std::min(transition_length, shortest_half);
  }
}

double SmoothedCurvatureProfile::linear(std::size_t i, double s) const {
  const RoadPiece& piece = pieces_[i];
  const double slope = (piece.kappa_end - piece.kappa_start) / piece.length;
  return piece.kappa_start + slope * (s - starts_[i]);
}

double SmoothedCurvatureProfile::blend_at_joint(std::size_t joint, double s) const {
  const double half = half_blend_[joint];
  const double left = linear(joint - 1, s);
  const double right = linear(joint, s);
  return left + (right - left) * smoother_step((s - starts_[joint] + half) / (2.0 * half));
}

double SmoothedCurvatureProfile::kappa(double s) const {
  s = std::clamp(s, 0.0, length());
  const auto after = std::upper_bound(starts_.begin(), starts_.end() - 1, s);
  const std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (after - starts_.begin()) - 1));
  if (i > 0 && s < starts_[i] + half_blend_[i]) return blend_at_joint(i, s);
  if (i + 1 < pieces_.size() && s > starts_[i + 1] - half_blend_[i + 1]) return blend_at_joint(i + 1, s);
  return linear(i, s);
}

std::vector<PathPoint> sample_pieces(const Pose2& start, std::span<const RoadPiece> pieces, double transition_length,
                                     double spacing) {
  if (!(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(start.heading))) {
    throw InputError("road pieces: start pose must be finite");
  }
  if (!(std::isfinite(spacing) && spacing > 0.0)) throw InputError("road pieces: sample spacing must be positive");
  const SmoothedCurvatureProfile profile(pieces, transition_length);
  constexpr int kSubsteps = 4;

  const auto rate = [&](const PathState& p, double s) {
    return PathState{std::cos(p.heading), std::sin(p.heading), profile.kappa(s)};
  };
  const auto advance = [&](PathState p, double s, double step) {
    const auto shifted = [](const PathState& a, const PathState& k, double h) {
      return PathState{a.x + h * k.x, a.y + h * k.y, a.heading + h * k.heading};
    };
    const PathState k1 = rate(p, s);
    const PathState k2 = rate(shifted(p, k1, step / 2), s + step / 2);
    const PathState k3 = rate(shifted(p, k2, step / 2), s + step / 2);
    const PathState k4 = rate(shifted(p, k3, step), s + step);
    p.x += step / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
    p.y += step / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y);
    p.heading += step / 6 * (k1.heading + 2 * k2.heading + 2 * k3.heading + k4.heading);
    return p;
  };

  std::vector<PathPoint> points;
  PathState state{start.x, start.y, start.heading};
  for (std::size_t i = 0; i < profile.piece_count(); ++i) {
    const RoadPiece& piece = profile.piece(i);
    const int steps = std::max(1, static_cast<int>(std::ceil(piece.length / spacing)));
    const double step = piece.length / steps;
    double s = profile.piece_start(i);
    points.push_back({state.x, state.y, piece.speed_limit, piece.widths});
    for (int n = 0; n < steps; ++n) {
      for (int sub = 0; sub < kSubsteps; ++sub) {
        state = advance(state, s, step / kSubsteps);
        s += step / kSubsteps;
      }
      if (n + 1 < steps) points.push_back({state.x, state.y, piece.speed_limit, piece.widths});
    }
  }
  const RoadPiece& last = profile.piece(profile.piece_count() - 1);
  points.push_back({state.x, state.y, last.speed_limit, last.widths});
  return points;
}

}  // namespace advroad
