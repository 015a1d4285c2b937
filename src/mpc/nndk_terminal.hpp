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
// Where the network applies (nndk_network_use() below, the rule the controller runs):
//  - kmax < kmax_min: raise it to kmax_min. Conservative: a larger kmax gives a
//    smaller safe set.
//  - kmax > kmax_max: do not use the network (clamping down would claim states safe
//    for a road curvier than trained on); Z_DD.
//  - the trained lane: the training kernels were computed for one lane (d in
//    [d_min, d_max], +-0.3415 m for the paper set). A wider lane has a larger
//    constraint set and so a kernel that contains the trained one: the network's set
//    with d_{N+1} kept inside [d_min, d_max] stays inside the wider lane's kernel, and
//    the network is never evaluated outside the lane it learnt. A lane ahead that is
//    narrower on either side (its Z_DD band does not contain [d_min, d_max]) may not
//    contain the trained kernel: Z_DD.
// evaluate() itself uses the kmax it is given, unclamped.
#include <memory>
#include <string>

#include "model/road_constraint.hpp"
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
  double d_min() const override { return network_.d_min(); }
  double d_max() const override { return network_.d_max(); }

 private:
  NnKernel network_;
};

// Reads the model file (InputError naming the file and the problem: missing, bad
// format or version, shapes, non-finite values, ReLU).
std::shared_ptr<const SmoothTerminalFunction> load_nndk_terminal(const std::string& model_path);
// The same, typed, for callers that want the trained kmax range and cut-off.
std::shared_ptr<const NndkTerminal> load_nndk_network(const std::string& model_path);

// Whether a solve may use the network's set, and with which kmax and bounds on d_{N+1}.
struct NetworkUse {
  NetworkFallback fallback = NetworkFallback::none;  // none: use the network
  double kmax = 0.0;                    // max(kmax, kmax_min), when used
  double d_lower = 0.0, d_upper = 0.0;  // d_{N+1} in the trained lane, when used
};
// kmax: the terminal set's curvature (Algorithm 1's, possibly relaxed); lane_ahead:
// the narrowest lane over its look-ahead window; relaxed: the set was relaxed (Z_DD's
// speed bound then). Reasons are checked in the order kmax, lane, relaxation.
NetworkUse nndk_network_use(const SmoothTerminalFunction& network, double kmax, const LaneWidths& lane_ahead,
                            double car_half_width, bool relaxed);

}  // namespace advroad
