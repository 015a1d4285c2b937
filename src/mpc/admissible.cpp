#include "mpc/admissible.hpp"

#include <algorithm>
#include <cmath>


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

}  // namespace advroad
