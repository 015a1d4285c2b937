#pragma once
// The neural-network discriminating kernel (NNDK, SPEC section 6): the model file
// and its inference in plain Eigen, templated on the scalar so that the NLP gets
// exact first and second derivatives with AutoDiff.
//
// The network is a fully connected classifier
//     h_nn(d, mu, v, kmax) = sigmoid(W_L a(... a(W_1 n(x) + b_1) ...) + b_L)
// with one activation a for every hidden layer and the inputs (optionally transformed,
// NnFeatures) normalised to [-1, 1] by the training set's min/max:
// n_i(x) = (x_i - mid_i) / half_i, mid = (min + max) / 2, half = (max - min) / 2.
// The safe set is h_nn >= cutoff.
//
// Smoothness. Tanh and Softplus are C-infinity. ELU (alpha = 1) is C1 but not C2:
// its second derivative jumps from 1 to 0 where a pre-activation crosses 0, so the
// Hessian is exact everywhere except on the measure-zero union of the surfaces
// {pre-activation_j(x) = 0}; exactly on one, the branch e^x - 1 is taken (second
// derivative 1), as torch's x > 0 ? x : e^x - 1 does. The first derivative is
// continuous everywhere, which is what the NLP's convergence needs; the paper uses
// ELU. ReLU is not even C1 and is refused for the NLP (require_smooth()).
//
// File format: JSON, described in docs/nndk.md ("advroad-nndk", version 1).
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "model/road_constraint.hpp"
#include "model/vehicle.hpp"

namespace advroad {

enum class NnActivation { elu, relu, softplus, tanh };

// "ELU", "ReLU", "Softplus", "Tanh" (the names used in files, configs and tables).
const char* activation_name(NnActivation a);
// Case-sensitive names above; throws InputError naming `origin` otherwise.
NnActivation parse_activation(const std::string& name, const std::string& origin);
// Whether the activation is twice differentiable enough for the NLP (not ReLU).
bool activation_is_smooth(NnActivation a);

// Input features. The paper feeds (d, mu, v, kmax) as they are ("absolute", "linear").
// "relative": v / v_top(kmax), v_top(kmax) = min(sqrt(a_comb_max / kmax), v_cap) the
// top speed of the kernel grid for kmax (with the model's vehicle), so that every
// kernel's speed axis maps to [0, 1]; "log": log(kmax), which spreads the training
// curvatures (0.001 ... 0.1, most of them below 0.005) evenly. Both are linear in v
// for a given kmax (kmax is a parameter of the NLP, not a variable); "relative" has a
// kink in kmax where v_top reaches v_cap (kmax = a_comb_max / v_cap^2).
enum class SpeedFeature { absolute, relative };
enum class KmaxFeature { linear, log };
struct NnFeatures {
  SpeedFeature speed = SpeedFeature::absolute;
  KmaxFeature kmax = KmaxFeature::linear;
};
const char* speed_feature_name(SpeedFeature f);  // "absolute", "relative"
const char* kmax_feature_name(KmaxFeature f);    // "linear", "log"
SpeedFeature parse_speed_feature(const std::string& name, const std::string& origin);
KmaxFeature parse_kmax_feature(const std::string& name, const std::string& origin);

struct NnLayer {
  Eigen::MatrixXd weights;  // out x in (the torch convention)
  Eigen::VectorXd biases;   // out
};

// Everything in the model file.
struct NnModel {
  static constexpr const char* kFormat = "advroad-nndk";
  static constexpr int kVersion = 1;

  NnActivation activation = NnActivation::elu;
  std::vector<NnLayer> layers;  // hidden layers, then the output layer (1 x width)
  NnFeatures features;
  // Normalisation of the features (d, mu, v or v / v_top, kmax or log kmax): the
  // training data's min and max per input.
  std::array<double, 4> input_min{};
  std::array<double, 4> input_max{};
  double cutoff = 0.25;   // safe iff h_nn >= cutoff
  double kmax_min = 0.0;  // kmax range of the training kernels [1/m]
  double kmax_max = 0.0;
  // The trained lane: the range of d over the training kernels' grid [m] (the lane
  // half-width less the car's, +-0.3415 m for the paper set). Outside it the network
  // extrapolates; the MPC keeps the network's terminal d inside it (mpc/nndk_terminal).
  double d_min = 0.0;
  double d_max = 0.0;
  // What the training kernels were computed for.
  LaneWidths lane;  // half-widths (1.25 m each side for the paper set)
  VehicleParams car;
  std::string game = "disc";
  double kernel_ts = 0.2;
  std::array<int, 3> training_grid{};  // nd, nmu, nv of the training kernels
  // Free-form provenance (config, seed, metrics) as a JSON object text; "{}" if none.
  std::string training_json = "{}";

  int hidden_layers() const { return static_cast<int>(layers.size()) - 1; }
  int width() const { return layers.empty() ? 0 : static_cast<int>(layers.front().weights.rows()); }
  int parameter_count() const;
};

// Checks shapes (4 inputs, chained layers, 1 output, at least one hidden layer),
// finite values, min < max, cutoff in (0, 1), 0 < kmax_min < kmax_max,
// d_min < 0 < d_max. Throws
// InputError "origin: what is wrong".
void validate(const NnModel& model, const std::string& origin);

// Reads and validates a model file; any problem is an InputError naming the file and
// the key (wrong format or version, missing key, layer shapes, non-finite value...).
NnModel read_nn_model(const std::string& path);
// Writes the model (validated first). Weights and biases are printed with
// `significant_digits` digits (17: exact for any double; 9: exact for float32
// values, which is what a libtorch-trained network holds).
void write_nn_model(const NnModel& model, const std::string& path, int significant_digits = 17);

namespace nn_detail {

template <typename T>
T sqrt_of(const T& x) {
  using std::sqrt;
  return sqrt(x);
}

template <typename T>
T exp_of(const T& x) {
  using std::exp;
  return exp(x);
}
template <typename T>
T log_of(const T& x) {
  using std::log;
  return log(x);
}
template <typename T>
T tanh_of(const T& x) {
  using std::tanh;
  return tanh(x);
}

// The scalar value, for branching (works for nested AutoDiff too).
inline double value_of(double x) { return x; }
template <typename T>
double value_of(const T& x) {
  return value_of(x.value());
}

template <typename T>
T activate(NnActivation a, const T& x) {
  switch (a) {
    case NnActivation::elu:
      // exp(x) - 1 rather than expm1 for every T, so that values with and without
      // derivatives agree to the last bit (the difference to expm1 is ~1e-16).
      if (value_of(x) > 0) return x;
      return T(exp_of(x) - 1.0);
    case NnActivation::relu:
      if (value_of(x) > 0) return x;
      return T(0.0 * x);
    case NnActivation::softplus:
      // log(1 + e^x), evaluated without overflow; smooth everywhere (torch switches
      // to the identity above x = 20, a jump of 2e-9 this avoids).
      if (value_of(x) > 0) return T(x + log_of(T(1.0 + exp_of(T(-x)))));
      return T(log_of(T(1.0 + exp_of(x))));
    case NnActivation::tanh:
      return T(tanh_of(x));
  }
  return x;
}

template <typename T>
T sigmoid(const T& x) {
  if (value_of(x) >= 0) return T(1.0 / (1.0 + exp_of(T(-x))));
  const T e = exp_of(x);
  return T(e / (1.0 + e));
}

}  // namespace nn_detail

// The network's speed and curvature features for (v, kmax); T, K double or AutoDiff.
template <typename T, typename K>
void nn_features(const NnFeatures& f, const VehicleParams& car, const T& v, const K& kmax, T& v_feature, K& kmax_feature) {
  if (f.speed == SpeedFeature::relative) {
    const K top = K(nn_detail::sqrt_of(K(car.a_comb_max / kmax)));
    v_feature = nn_detail::value_of(top) < car.v_cap ? T(v / top) : T(v * (1.0 / car.v_cap));
  } else {
    v_feature = v;
  }
  kmax_feature = f.kmax == KmaxFeature::log ? K(nn_detail::log_of(kmax)) : kmax;
}

// Inference. Immutable after construction; evaluate from any thread.
class NnKernel {
 public:
  // Validates the model (InputError naming `origin`).
  explicit NnKernel(NnModel model, const std::string& origin = "network");
  // read_nn_model + constructor.
  static NnKernel load(const std::string& path);

  const NnModel& model() const { return model_; }
  double cutoff() const { return model_.cutoff; }
  double kmax_min() const { return model_.kmax_min; }
  double kmax_max() const { return model_.kmax_max; }
  double d_min() const { return model_.d_min; }
  double d_max() const { return model_.d_max; }
  // Throws InputError naming `origin` when the activation is not smooth enough for
  // the NLP (ReLU).
  void require_smooth(const std::string& origin) const;

  // The logit (pre-sigmoid output) and h_nn = sigmoid(logit) at (d, mu, v) for a
  // constant kmax; T is double or an Eigen AutoDiffScalar (nested for Hessians).
  template <typename T>
  T logit(const std::array<T, 3>& z, double kmax) const {
    return evaluate_logit<T>(z[0], z[1], z[2], kmax);
  }
  template <typename T>
  T forward(const std::array<T, 3>& z, double kmax) const {
    return nn_detail::sigmoid(logit(z, kmax));
  }
  // All four inputs (d, mu, v, kmax) as T, for derivatives in kmax as well.
  template <typename T>
  T forward(const std::array<T, 4>& x) const {
    return nn_detail::sigmoid(evaluate_logit<T>(x[0], x[1], x[2], x[3]));
  }
  double forward(double d, double mu, double v, double kmax) const { return forward(std::array<double, 3>{d, mu, v}, kmax); }
  bool is_safe(double d, double mu, double v, double kmax) const { return forward(d, mu, v, kmax) >= model_.cutoff; }

  // h_nn for many points at once (columns of a 4 x n matrix of (d, mu, v, kmax)),
  // with Eigen matrix products.
  Eigen::VectorXd forward_batch(const Eigen::Matrix<double, 4, Eigen::Dynamic>& x) const;

  // The normalised network inputs at x = (d, mu, v, kmax).
  std::array<double, 4> normalised_inputs(const std::array<double, 4>& x) const;

  // Distance, in normalised input units, from x to the nearest kink of a hidden
  // neuron to first order: min over neurons j of |a_j(x)| / |grad a_j(x)|, with a_j the
  // pre-activation (where a_j = 0 ELU's second derivative jumps). Infinite for a
  // network without hidden neurons that depend on the inputs. Diagnostics and tests.
  double kink_distance(const std::array<double, 4>& x) const;

 private:
  template <typename T, typename K>
  T evaluate_logit(const T& d, const T& mu, const T& v, const K& kmax) const {
    // Features, normalised.
    T vf;
    K kf;
    nn_features(model_.features, model_.car, v, kmax, vf, kf);
    std::array<T, 3> zn{T((d - mid_[0]) * inv_half_[0]), T((mu - mid_[1]) * inv_half_[1]), T((vf - mid_[2]) * inv_half_[2])};
    const K kn = K((kf - mid_[3]) * inv_half_[3]);
    const NnLayer& first = model_.layers.front();
    std::vector<T> h(static_cast<std::size_t>(first.weights.rows()));
    for (Eigen::Index j = 0; j < first.weights.rows(); ++j) {
      T acc = T(first.weights(j, 0) * zn[0]);
      acc += first.weights(j, 1) * zn[1];
      acc += first.weights(j, 2) * zn[2];
      acc += first.weights(j, 3) * kn;
      acc += first.biases(j);
      h[static_cast<std::size_t>(j)] = nn_detail::activate(model_.activation, acc);
    }
    std::vector<T> next;
    for (std::size_t l = 1; l < model_.layers.size(); ++l) {
      const NnLayer& layer = model_.layers[l];
      const bool hidden = l + 1 < model_.layers.size();
      next.resize(static_cast<std::size_t>(layer.weights.rows()));
      for (Eigen::Index j = 0; j < layer.weights.rows(); ++j) {
        T acc = T(layer.weights(j, 0) * h[0]);
        for (Eigen::Index i = 1; i < layer.weights.cols(); ++i) acc += layer.weights(j, i) * h[static_cast<std::size_t>(i)];
        acc += layer.biases(j);
        next[static_cast<std::size_t>(j)] = hidden ? nn_detail::activate(model_.activation, acc) : acc;
      }
      h.swap(next);
    }
    return h[0];
  }

  NnModel model_;
  std::array<double, 4> mid_{};
  std::array<double, 4> inv_half_{};
};

}  // namespace advroad
