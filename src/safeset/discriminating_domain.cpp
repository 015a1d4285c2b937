#include "safeset/discriminating_domain.hpp"

#include <algorithm>
#include <sstream>

#include "model/error.hpp"

namespace advroad {

double dd_max_offset(const VehicleParams& car, const LaneWidths& lane) {
  return std::max(std::abs(lane.left - car.half_width()), std::abs(lane.right - car.half_width()));
}

double dd_kmax_bound(const VehicleParams& car, const LaneWidths& lane) {
  const double t = std::tan(car.delta_max);
  return t / (car.wheelbase + dd_max_offset(car, lane) * t);
}

double dd_speed_bound(double d, double kmax, double v_bar, const VehicleParams& car) {
  if (kmax <= 0.0) return v_bar;
  const double slack = 1.0 - std::abs(d * kmax);
  if (slack <= 0.0) return 0.0;
  return std::min(v_bar, std::sqrt(car.a_comb_max * slack / kmax));
}

Input<double> steady_state_policy(double d, double kappa, const VehicleParams& car) {
  return {std::atan(kappa * car.wheelbase / (1.0 - d * kappa)), 0.0};
}

double dd_curvature_rate_bound(double d_delta, double kmax, const VehicleParams& car, const LaneWidths& lane) {
  const double slack = 1.0 - dd_max_offset(car, lane) * kmax;
  return d_delta * slack * slack / car.wheelbase;
}

double dd_curvature_rate_bound_as_printed(double d_delta, double kmax, const VehicleParams& car, const LaneWidths& lane) {
  return std::tan(d_delta) * (1.0 - dd_max_offset(car, lane) * kmax) / car.wheelbase;
}

bool DiscriminatingDomain::contains(const ReducedState<double>& z, double tol) const {
  return z.d >= d_min() - tol && z.d <= d_max() + tol && std::abs(z.mu) <= tol && z.v >= -tol &&
         z.v <= speed_bound(z.d) + tol;
}

void check_dd_parameters(double kmax, const VehicleParams& car, const LaneWidths& lane) {
  if (!(lane.left > car.half_width()) || !(lane.right > car.half_width())) {
    std::ostringstream msg;
    msg << "lane half-widths " << lane.left << " / " << lane.right << " m are narrower than the car's half-width "
        << car.half_width() << " m";
    throw InputError(msg.str());
  }
  const double bound = dd_kmax_bound(car, lane);
  if (!(kmax > 0.0) || !std::isfinite(kmax)) {
    std::ostringstream msg;
    msg << "kappa-max " << kmax << " must be a positive number";
    throw InputError(msg.str());
  }
  if (kmax > bound) {
    std::ostringstream msg;
    msg << "kappa-max " << kmax << " exceeds the steering-limit bound " << bound
        << " 1/m (tan(delta_max) / (L + d_max tan(delta_max)))";
    throw InputError(msg.str());
  }
}

}  // namespace advroad
