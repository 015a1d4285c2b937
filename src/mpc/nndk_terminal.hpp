#pragma once
// The NNDK network (SPEC section 6, safeset/nn_kernel) as the MPC's terminal function
// h_nn(d, mu, v; kmax) in [0, 1]; the NLP imposes h_nn(x_{N+1}) >= cutoff.
//
// Derivatives in (d, mu, v) are exact (Eigen AutoDiff through the network's forward
// pass). With ELU (the paper's network) h_nn is C1 everywhere and C2 except on the
// measure-zero set where a hidden pre-activation is exactly 0 (ELU's second
// derivative jumps there; the Hessian of the branch x > 0 is returned). ReLU networks
// are refused.
//
// kmax: the network is trained on [kmax_min, kmax_max] (0.001 to 0.1 1/m for the paper
// set) and extrapolates outside it. The caller decides (nndk_kmax() below):
//  - kmax < kmax_min: raise it to kmax_min. Conservative: a larger kmax gives a
//    smaller safe set.
//  - kmax > kmax_max: do not use the network (clamping down would claim states safe
//    for a road curvier than trained on); fall back to Z_DD.
// evaluate() itself uses the kmax it is given, unclamped.
#include <memory>
#include <optional>
#include <string>

#include "mpc/terminal_function.hpp"
#include "safeset/nn_kernel.hpp"

namespace advroad {

class NndkTerminal final : public SmoothTerminalFunction {
 public:
  // Throws InputError naming `origin` for a ReLU network.
  NndkTerminal(NnKernel network, const std::string& origin);

  double evaluate(const TerminalPoint& z, double kmax, Eigen::Vector3d* gradient, Eigen::Matrix3d* hessian) const override;

  const NnKernel& network() const { return network_; }
  double cutoff() const override { return network_.cutoff(); }
  double kmax_min() const override { return network_.kmax_min(); }
  double kmax_max() const override { return network_.kmax_max(); }

 private:
  NnKernel network_;
};

// Reads the model file (InputError naming the file and the problem: missing, bad
// format or version, shapes, non-finite values, ReLU).
std::shared_ptr<const SmoothTerminalFunction> load_nndk_terminal(const std::string& model_path);
// The same, typed, for callers that want the trained kmax range and cut-off.
std::shared_ptr<const NndkTerminal> load_nndk_network(const std::string& model_path);

// The kmax to evaluate the network with for an adaptive kmax: max(kmax, kmax_min) when
// kmax <= kmax_max, nothing above (use Z_DD).
std::optional<double> nndk_kmax(double kmax, double kmax_min, double kmax_max);

}  // namespace advroad
