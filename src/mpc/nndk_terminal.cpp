#include "mpc/nndk_terminal.hpp"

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

std::optional<double> nndk_kmax(double kmax, double kmax_min, double kmax_max) {
  if (!(kmax <= kmax_max)) return std::nullopt;
  return std::max(kmax, kmax_min);
}

}  // namespace advroad
