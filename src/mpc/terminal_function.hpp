#pragma once
// A smooth scalar terminal function h(d, mu, v; kmax) with exact first and second
// derivatives in (d, mu, v), entering the NLP as h(x_{N+1}) >= c. This is how the
// NNDK network (SPEC section 6) plugs into the MPC; its file format is defined
// elsewhere, the MPC only needs this interface.
#include <array>
#include <memory>
#include <string_view>
#include <utility>

#include "mpc/autodiff.hpp"

namespace advroad {

using TerminalPoint = std::array<double, 3>;  // (d, mu, v)

class SmoothTerminalFunction {
 public:
  virtual ~SmoothTerminalFunction() = default;
  // h at z for the given kmax; fills the gradient / Hessian in (d, mu, v) when the
  // pointers are not null. Must be twice continuously differentiable in z.
  virtual double evaluate(const TerminalPoint& z, double kmax, Eigen::Vector3d* gradient,
                          Eigen::Matrix3d* hessian) const = 0;
  // The kmax range the function is valid for and the cut-off c of its set h >= c; by
  // default those of the paper's network (SPEC section 5). A model file states its own
  // (NndkTerminal).
  virtual double kmax_min() const { return 0.001; }
  virtual double kmax_max() const { return 0.1; }
  virtual double cutoff() const { return 0.25; }
  // The trained lane: the range of d the function was fitted on (the network's
  // training grid); outside it the function extrapolates. By default the paper's.
  virtual double d_min() const { return -0.3415; }
  virtual double d_max() const { return 0.3415; }
};

// Why a step of nndk-adaptive used Z_DD instead of the network (MpcStepResult,
// log.csv's network_fallback). none: the network was used, or the variant has none.
enum class NetworkFallback {
  none,
  kmax_above_range,  // kmax above the model's kmax range (clamping it down is unsound)
  narrower_lane,     // a lane ahead narrower than the trained one
  relaxed,           // the terminal set was relaxed (a Z_DD speed bound)
  solve_failed,      // the network's solve failed; the Z_DD retry was accepted
};
// "none", "kmax-above-range", "narrower-lane", "relaxed", "solve-failed".
const char* network_fallback_name(NetworkFallback reason);
// The reason of a name above; none for any other text.
NetworkFallback parse_network_fallback(std::string_view name);

// Wraps a generic callable f(std::array<T,3> z, double kmax) -> T (T double or AutoDiff)
// and provides exact derivatives with AutoDiff. Handy for networks whose forward pass
// is written once for any scalar type, and for tests.
template <typename F>
class AutoDiffTerminalFunction final : public SmoothTerminalFunction {
 public:
  explicit AutoDiffTerminalFunction(F f) : f_(std::move(f)) {}
  double evaluate(const TerminalPoint& z, double kmax, Eigen::Vector3d* gradient,
                  Eigen::Matrix3d* hessian) const override {
    auto bound = [&](const auto& y) { return f_(y, kmax); };
    double value = 0.0;
    if (gradient) {
      mpc::Gradient<3> g;
      value = mpc::value_and_gradient<3>(bound, z, g);
      *gradient = g;
    } else {
      value = f_(z, kmax);
    }
    if (hessian) {
      mpc::HessianMatrix<3> h;
      mpc::hessian<3>(bound, z, h);
      *hessian = h;
    }
    return value;
  }

 private:
  F f_;
};

template <typename F>
std::shared_ptr<const SmoothTerminalFunction> make_autodiff_terminal_function(F f) {
  return std::make_shared<AutoDiffTerminalFunction<F>>(std::move(f));
}

}  // namespace advroad
