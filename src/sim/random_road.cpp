#include "sim/random_road.hpp"

#include <algorithm>
#include <cmath>

#include "safeset/discriminating_domain.hpp"

namespace advroad {
namespace {

// SplitMix64: a tiny generator whose sequence is fixed by its seed on every
// platform (std distributions are not).
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * (next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

}  // namespace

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
    const double transition = std::max(1.0, std::abs(target - kappa) / slope);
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
