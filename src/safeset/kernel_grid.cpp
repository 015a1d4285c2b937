#include "safeset/kernel_grid.hpp"

#include <sstream>

#include "model/error.hpp"
#include "safeset/discriminating_domain.hpp"

namespace advroad {

const char* game_name(Game g) { return g == Game::disc ? "disc" : "robust"; }

Game parse_game(const std::string& name) {
  if (name == "disc") return Game::disc;
  if (name == "robust") return Game::robust;
  throw InputError("unknown game '" + name + "' (valid: disc, robust)");
}

KernelSpec paper_spec(const VehicleParams& car, const LaneWidths& lane, double kappa_max, int nd, int nmu, int nv) {
  KernelSpec spec;
  spec.car = car;
  spec.lane = lane;
  spec.kappa_max = kappa_max;
  spec.d = {-lane.right + car.half_width(), lane.left - car.half_width(), nd};
  spec.mu = {-car.mu_max, car.mu_max, nmu};
  const double v_top = kappa_max > 0 ? std::min(std::sqrt(car.a_comb_max / kappa_max), car.v_cap) : car.v_cap;
  spec.v = {0.0, v_top, nv};
  return spec;
}

void validate(const KernelSpec& spec) {
  check_dd_parameters(spec.kappa_max, spec.car, spec.lane);
  auto axis_ok = [](const char* name, const Axis& a) {
    if (a.n < 2) throw InputError(std::string("grid axis ") + name + " has " + std::to_string(a.n) + " points (need at least 2)");
    if (!(a.end > a.start) || !std::isfinite(a.start) || !std::isfinite(a.end)) {
      std::ostringstream msg;
      msg << "grid axis " << name << " range [" << a.start << ", " << a.end << "] is empty or not finite";
      throw InputError(msg.str());
    }
  };
  axis_ok("d", spec.d);
  axis_ok("mu", spec.mu);
  axis_ok("v", spec.v);
  // Before anything multiplies the sizes in 64-bit integers.
  const double cells = static_cast<double>(spec.d.n) * spec.mu.n * spec.v.n;
  if (cells > kMaxKernelCells) {
    std::ostringstream msg;
    msg << "grid of " << spec.d.n << " x " << spec.mu.n << " x " << spec.v.n << " = " << cells << " cells is larger than the "
        << kMaxKernelCells << " supported";
    throw InputError(msg.str());
  }
  if (spec.v.start < 0) throw InputError("grid axis v must start at 0 or above");
  if (spec.n_kappa < 2) throw InputError("adversary grid needs at least 2 curvature values, got " + std::to_string(spec.n_kappa));
  if (spec.n_delta < 2 || spec.n_accel < 2) throw InputError("input grids need at least 2 values per input");
  if (spec.n_delta > 64 || spec.n_accel > 64) throw InputError("input grids are limited to 64 values per input");
  if (!(spec.ts > 0) || !std::isfinite(spec.ts)) throw InputError("kernel sampling time must be > 0");
}

}  // namespace advroad
