#include "mpc/admissible.hpp"

#include <algorithm>
#include <cmath>

#include "safeset/discriminating_domain.hpp"

namespace advroad {

namespace {
// Shrinks the budgets by a few ulps so that rounding in the check cannot flip a
// projected input to inadmissible.
constexpr double kShrink = 1.0 - 1e-12;
}  // namespace

bool is_admissible(const Input<double>& u, double v, const VehicleParams& car, double tol) {
  if (!std::isfinite(u.delta) || !std::isfinite(u.a)) return false;
  if (std::abs(u.delta) > car.delta_max + tol) return false;
  if (u.a < car.accel_min - tol || u.a > car.accel_max + tol) return false;
  const double a_lat = lateral_accel(v, u.delta, car.wheelbase);
  return a_lat * a_lat + u.a * u.a <= car.a_comb_max * car.a_comb_max + tol;
}

Input<double> project_to_admissible(const Input<double>& u, double v, const VehicleParams& car) {
  double delta = std::isfinite(u.delta) ? std::clamp(u.delta, -car.delta_max, car.delta_max) : 0.0;
  double a = std::isfinite(u.a) ? std::clamp(u.a, car.accel_min, car.accel_max) : 0.0;
  const double v2 = std::isfinite(v) ? v * v : 0.0;
  if (v2 > 0.0) {
    const double delta_lat = std::atan(car.a_comb_max * car.wheelbase / v2) * kShrink;
    delta = std::clamp(delta, -delta_lat, delta_lat);
  }
  const double a_lat = lateral_accel(std::sqrt(v2), delta, car.wheelbase);
  const double a_budget = std::sqrt(std::max(0.0, car.a_comb_max * car.a_comb_max - a_lat * a_lat)) * kShrink;
  a = std::clamp(a, -a_budget, a_budget);
  return {delta, a};
}

Input<double> failsafe_input(const PathState<double>& x, const RoadView& road, const VehicleParams& car, double ts) {
  const double kappa = road.curvature(x.s).kappa;
  const Input<double> steady = steady_state_policy(x.d, kappa, car);
  const double v = std::max(0.0, x.v);
  const double feedback = -x.mu - std::atan(x.d / std::max(v, 1.0));
  const double delta = std::isfinite(steady.delta + feedback) ? steady.delta + feedback : 0.0;
  // Full braking first; the projection trims it to the budget the steering leaves.
  const double brake = std::max(car.accel_min, -v / ts);
  return project_to_admissible({delta, brake}, x.v, car);
}

}  // namespace advroad
