#include "mpc/nndk_terminal.hpp"

#include <algorithm>

#include "mpc/autodiff.hpp"

namespace advroad {

NndkTerminal::NndkTerminal(NnKernel network, const std::string& origin) : network_(std::move(network)) {
  network_.require_smooth(origin);
}

double NndkTerminal::evaluate(const TerminalPoint& z, double kmax, Eigen::Vector3d* gradient, Eigen::Matrix3d* hessian) const {
  auto h = [this, kmax](const auto& y) -> mpc::ScalarOf<decltype(y)> { return network_.forward(y, kmax); };
  double value = 0.0;
  if (gradient) {
    mpc::Gradient<3> g;
    value = mpc::value_and_gradient<3>(h, z, g);
    *gradient = g;
  } else {
    value = network_.forward(z, kmax);
  }
  if (hessian) {
    mpc::HessianMatrix<3> H;
    mpc::hessian<3>(h, z, H);
    *hessian = H;
  }
  return value;
}

std::shared_ptr<const NndkTerminal> load_nndk_network(const std::string& model_path) {
  return std::make_shared<const NndkTerminal>(NnKernel::load(model_path), model_path);
}

std::shared_ptr<const SmoothTerminalFunction> load_nndk_terminal(const std::string& model_path) {
  return load_nndk_network(model_path);
}

NetworkUse nndk_network_use(const SmoothTerminalFunction& network, double kmax, const LaneWidths& lane_ahead,
                            double car_half_width, bool relaxed) {
  // A lane equal to the trained one computes its band with other roundings.
  constexpr double kLaneTolerance = 1e-9;
  NetworkUse use;
  if (!(kmax <= network.kmax_max())) {
    use.fallback = NetworkFallback::kmax_above_range;
  } else if (lane_ahead.left - car_half_width < network.d_max() - kLaneTolerance ||
             -(lane_ahead.right - car_half_width) > network.d_min() + kLaneTolerance) {
    use.fallback = NetworkFallback::narrower_lane;
  } else if (relaxed) {
    use.fallback = NetworkFallback::relaxed;
  } else {
    use.kmax = std::max(kmax, network.kmax_min());
    use.d_lower = network.d_min();
    use.d_upper = network.d_max();
  }
  return use;
}

const char* network_fallback_name(NetworkFallback reason) {
  switch (reason) {
    case NetworkFallback::none: return "none";
    case NetworkFallback::kmax_above_range: return "kmax-above-range";
    case NetworkFallback::narrower_lane: return "narrower-lane";
    case NetworkFallback::relaxed: return "relaxed";
    case NetworkFallback::solve_failed: return "solve-failed";
  }
  return "none";
}

NetworkFallback parse_network_fallback(std::string_view name) {
  for (NetworkFallback r : {NetworkFallback::kmax_above_range, NetworkFallback::narrower_lane, NetworkFallback::relaxed,
                            NetworkFallback::solve_failed})
    if (name == network_fallback_name(r)) return r;
  return NetworkFallback::none;
}

}  // namespace advroad
