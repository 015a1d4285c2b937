#include "sim/falsify_space.hpp"

#include <algorithm>
#include <cmath>

#include "model/error.hpp"
#include "model/road_constraint.hpp"
#include "safeset/discriminating_domain.hpp"
#include "sim/random_road.hpp"

namespace advroad {
namespace {

constexpr int kLeading = 4;  // speed limit, start speed, offset, heading

double unit(const std::vector<double>& x, std::size_t i) { return std::clamp(x.at(i), 0.0, 1.0); }

double speed_limit_of(const FalsifySpaceSpec& spec, const std::vector<double>& x) {
  return spec.speed_limit_min + unit(x, 0) * (spec.speed_limit_max - spec.speed_limit_min);
}

LaneWidths widths_of(const FalsifySpaceSpec& spec) { return {spec.half_width, spec.half_width}; }

// Free room of the car's centre each side at heading mu: w - C_w(mu).
double free_room(const FalsifySpaceSpec& spec, const VehicleParams& car, double mu) {
  return spec.half_width - (car.half_width() * std::cos(mu) + car.half_length() * std::sin(std::abs(mu)));
}

double hold_of(const FalsifySpaceSpec& spec, double u) { return spec.hold_min_m + u * (spec.hold_max_m - spec.hold_min_m); }

// The knot from the current curvature to `target`, then its hold.
RoadSegment knot(const FalsifySpaceSpec& spec, const VehicleParams& car, double speed_limit, double from, double target,
                 double hold) {
  double transition = 1.0;
  if (spec.rate_bound) {
    RandomRoadSpec road;
    road.kappa_max = spec.kappa_max;
    road.half_width = spec.half_width;
    road.speed_limit = speed_limit;
    road.steering_rate = spec.steering_rate;
    road.ts = spec.ts;
    transition = std::max(1.0, std::abs(target - from) / random_road_curvature_slope(road, car));
  }
  const LaneWidths w = widths_of(spec);
  return {RoadPiece::clothoid(transition, from, target, speed_limit, w),
          target == 0.0 ? RoadPiece::straight(hold, speed_limit, w) : RoadPiece::arc(hold, target, speed_limit, w)};
}

// The road space: every knot fixed by x, handed out in order.
std::vector<RoadSegment> fixed_knots(const FalsifySpaceSpec& spec, const VehicleParams& car, const std::vector<double>& x) {
  std::vector<RoadSegment> segments;
  const double limit = speed_limit_of(spec, x);
  double kappa = 0.0;
  for (int k = 0; k < spec.knots; ++k) {
    const std::size_t i = kLeading + 2 * static_cast<std::size_t>(k);
    const double target = (2.0 * unit(x, i) - 1.0) * spec.kappa_max;
    segments.push_back(knot(spec, car, limit, kappa, target, hold_of(spec, unit(x, i + 1))));
    kappa = target;
  }
  return segments;
}

class ReactiveKnots final : public SegmentSource {
 public:
  ReactiveKnots(const FalsifySpaceSpec& spec, const VehicleParams& car, const std::vector<double>& x)
      : spec_(spec), car_(car), x_(x), limit_(speed_limit_of(spec, x)) {}
  RoadSegment next(const RevealState& state) override {
    if (next_ >= spec_.knots) return {};
    const std::size_t i = kLeading + 3 * static_cast<std::size_t>(next_++);
    const double magnitude = unit(x_, i) * spec_.kappa_max;
    const double w = unit(x_, i + 2);
    // The side the car is on (w = 0) or heading to (w = 1), each scaled by its range.
    const double side = (1.0 - w) * state.d / free_room(spec_, car_, 0.0) + w * state.mu / std::max(spec_.start_mu_max, 0.01);
    const double target = side >= 0.0 ? -magnitude : magnitude;
    return knot(spec_, car_, limit_, state.kappa_end, target, hold_of(spec_, unit(x_, i + 1)));
  }

 private:
  FalsifySpaceSpec spec_;
  VehicleParams car_;
  std::vector<double> x_;
  double limit_;
  int next_ = 0;
};

// The leader space's car ahead, from the coordinates after the road's knots.
ScriptedLeaderSpec leader_of(const FalsifySpaceSpec& spec, const VehicleParams& car, const std::vector<double>& x,
                             double speed_limit, double start_v) {
  std::size_t i = kLeading + 2 * static_cast<std::size_t>(spec.knots);
  ScriptedLeaderSpec leader;
  leader.worst_decel_mps2 = spec.leader_decel;
  leader.standstill_gap_m = spec.standstill_gap_m;
  leader.start_gap_m = spec.standstill_gap_m + start_v * start_v / (2.0 * car.a_comb_max) + 0.5 +
                       unit(x, i) * spec.leader_gap_max_m;
  leader.speed_mps = unit(x, i + 1) * speed_limit;
  i += 2;
  for (int k = 0; k < spec.brakings; ++k, i += 3)
    leader.brakings.push_back({unit(x, i) * spec.braking_window_s, (0.05 + 0.95 * unit(x, i + 1)) * spec.leader_decel,
                               0.3 + 8.0 * unit(x, i + 2)});
  return leader;
}

void check_range(const char* option, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    throw InputError(std::string(option) + " " + std::to_string(value) + " must be in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
}

}  // namespace

std::string space_name(FalsifySpace space) {
  switch (space) {
    case FalsifySpace::road: return "road";
    case FalsifySpace::reactive: return "reactive";
    case FalsifySpace::leader: return "leader";
  }
  return "unknown";
}

FalsifySpace parse_space(const std::string& name) {
  if (name == "road") return FalsifySpace::road;
  if (name == "reactive") return FalsifySpace::reactive;
  if (name == "leader") return FalsifySpace::leader;
  throw InputError("--space: unknown search space '" + name + "' (road, reactive, leader)");
}

void validate(const FalsifySpaceSpec& spec, const VehicleParams& car) {
  if (spec.knots < 10 || spec.knots > 30) throw InputError("--knots " + std::to_string(spec.knots) + " must be in [10, 30]");
  check_range("--kappa-max", spec.kappa_max, 1e-6, 1.0);
  check_range("--steering-rate", spec.steering_rate, 1e-6, 1.0);
  check_range("--hold-min", spec.hold_min_m, 0.5, 1e4);
  check_range("--hold-max", spec.hold_max_m, spec.hold_min_m, 1e4);
  check_range("--run-up", spec.run_up_m, 5.0, 1e4);
  check_range("--speed-limit-min", spec.speed_limit_min, 0.5, 22.2);
  check_range("--speed-limit-max", spec.speed_limit_max, spec.speed_limit_min, 22.2);
  check_range("--start-d-fraction", spec.start_d_fraction, 0.0, 1.0);
  check_range("--start-mu", spec.start_mu_max, 0.0, 0.2);
  try {
    check_dd_parameters(spec.kappa_max, car, widths_of(spec));
  } catch (const InputError& e) {
    throw InputError(std::string("--kappa-max / --half-width: ") + e.what());
  }
  if (spec.space == FalsifySpace::leader) {
    if (spec.brakings < 1 || spec.brakings > 20)
      throw InputError("--brakings " + std::to_string(spec.brakings) + " must be in [1, 20]");
    ScriptedLeaderSpec leader;
    leader.worst_decel_mps2 = spec.leader_decel;
    leader.standstill_gap_m = spec.standstill_gap_m;
    validate(leader);
    check_range("--leader-gap-max", spec.leader_gap_max_m, 0.0, 1e4);
    check_range("--braking-window", spec.braking_window_s, 0.0, 1e4);
  }
  if (!(free_room(spec, car, spec.start_mu_max) > 0))
    throw InputError("--half-width " + std::to_string(spec.half_width) + " leaves the car no room at --start-mu");
}

int space_dimension(const FalsifySpaceSpec& spec) {
  if (spec.space == FalsifySpace::leader) return kLeading + 2 * spec.knots + 2 + 3 * spec.brakings;
  return kLeading + (spec.space == FalsifySpace::road ? 2 : 3) * spec.knots;
}

FalsifyCase decode_case(const FalsifySpaceSpec& spec, const VehicleParams& car, const std::vector<double>& x,
                        const FalsifyCase& base) {
  if (static_cast<int>(x.size()) != space_dimension(spec)) throw InputError("falsify: a point of the wrong dimension");
  FalsifyCase c = base;
  c.space = space_name(spec.space);
  c.reveal = spec.space == FalsifySpace::reactive ? RoadReveal::lookahead : RoadReveal::whole;
  const double limit = speed_limit_of(spec, x);
  c.start_v = unit(x, 1) * limit;
  c.start_mu = (2.0 * unit(x, 3) - 1.0) * spec.start_mu_max;
  c.start_d = -car.rear_to_centre * std::sin(c.start_mu) +
              (2.0 * unit(x, 2) - 1.0) * spec.start_d_fraction * free_room(spec, car, c.start_mu);
  c.segments = {{RoadPiece::straight(spec.run_up_m, limit, widths_of(spec))}};
  if (spec.space == FalsifySpace::leader) c.leader = leader_of(spec, car, x, limit, c.start_v);
  return c;
}

std::unique_ptr<SegmentSource> decode_source(const FalsifySpaceSpec& spec, const VehicleParams& car,
                                             const std::vector<double>& x) {
  if (spec.space != FalsifySpace::reactive) return std::make_unique<RecordedSegments>(fixed_knots(spec, car, x));
  return std::make_unique<ReactiveKnots>(spec, car, x);
}

}  // namespace advroad
