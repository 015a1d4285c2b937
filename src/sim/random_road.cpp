#include "sim/random_road.hpp"

#include <algorithm>
#include <cmath>

#include "safeset/discriminating_domain.hpp"
#include "sim/split_mix.hpp"

namespace advroad {

double random_road_curvature_slope(const RandomRoadSpec& spec, const VehicleParams& car) {
  const LaneWidths lane{spec.half_width, spec.half_width};
  const double per_step = dd_curvature_rate_bound(spec.steering_rate, spec.kappa_max, car, lane);
  const double v_top = std::min(spec.speed_limit, dd_speed_bound(0.0, spec.kappa_max, car.v_cap, car));
  // Per step the car covers at most v_top * ts metres.
  return per_step / (v_top * spec.ts);
}

std::vector<RoadPiece> random_road_pieces(const RandomRoadSpec& spec, const VehicleParams& car, std::uint64_t seed,
                                          int index) {
  SplitMix rng(seed * 1000003ull + static_cast<std::uint64_t>(index));
  const LaneWidths widths{spec.half_width, spec.half_width};
  const double slope = random_road_curvature_slope(spec, car);
  std::vector<RoadPiece> pieces{RoadPiece::straight(spec.straight_start_m, spec.speed_limit, widths)};
  double length = spec.straight_start_m, kappa = 0.0;
  while (length < spec.length_m) {
    // The adversary favours the extremes: half the targets at +-kmax.
    double target = rng.uniform(-spec.kappa_max, spec.kappa_max);
    if (rng.uniform(0, 1) < 0.5) target = target < 0 ? -spec.kappa_max : spec.kappa_max;
    // Without the rate bound, a step in curvature (over 1 m, as the falsifier's).
    const double transition = spec.rate_bound ? std::max(1.0, std::abs(target - kappa) / slope) : 1.0;
    pieces.push_back(RoadPiece::clothoid(transition, kappa, target, spec.speed_limit, widths));
    const double hold = rng.uniform(spec.hold_min_m, spec.hold_max_m);
    pieces.push_back(target == 0.0 ? RoadPiece::straight(hold, spec.speed_limit, widths)
                                   : RoadPiece::arc(hold, target, spec.speed_limit, widths));
    length += transition + hold;
    kappa = target;
  }
  return pieces;
}

Road random_road(const RandomRoadSpec& spec, const VehicleParams& car, std::uint64_t seed, int index) {
  const std::vector<RoadPiece> pieces = random_road_pieces(spec, car, seed, index);
  return Road::from_pieces(Pose2{0.0, 0.0, 0.0}, pieces);
}

}  // namespace advroad
