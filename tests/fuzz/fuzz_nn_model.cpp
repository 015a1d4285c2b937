// Fuzz target: the neural-network kernel loader (src/safeset/nn_kernel.hpp,
// read_nn_model, JSON "advroad-nndk").
//
// The input is the text of a model file. Bad input must be an InputError. An
// accepted model must be valid for NnKernel, evaluate without crashing (scalar,
// batch, kink distance) with h_nn in [0, 1] wherever it is a number, and write
// and read back to the same model, bit for bit.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "safeset/nn_kernel.hpp"

using namespace advroad;

namespace {

bool same_car(const VehicleParams& a, const VehicleParams& b) {
  return a.wheelbase == b.wheelbase && a.rear_to_centre == b.rear_to_centre && a.length == b.length && a.width == b.width &&
         a.a_comb_max == b.a_comb_max && a.delta_max == b.delta_max && a.accel_min == b.accel_min && a.accel_max == b.accel_max &&
         a.mu_max == b.mu_max && a.v_cap == b.v_cap;
}

bool same_model(const NnModel& a, const NnModel& b) {
  if (a.layers.size() != b.layers.size()) return false;
  for (std::size_t l = 0; l < a.layers.size(); ++l) {
    const NnLayer &x = a.layers[l], &y = b.layers[l];
    if (x.weights.rows() != y.weights.rows() || x.weights.cols() != y.weights.cols() || x.weights != y.weights || x.biases != y.biases)
      return false;
  }
  return a.activation == b.activation && a.features.speed == b.features.speed && a.features.kmax == b.features.kmax &&
         a.input_min == b.input_min && a.input_max == b.input_max && a.cutoff == b.cutoff && a.kmax_min == b.kmax_min &&
         a.kmax_max == b.kmax_max && a.d_min == b.d_min && a.d_max == b.d_max && a.lane.left == b.lane.left && a.lane.right == b.lane.right && a.game == b.game &&
         a.kernel_ts == b.kernel_ts && a.training_grid == b.training_grid && a.training_json == b.training_json && same_car(a.car, b.car);
}

void check_h(double h, const char* what) {
  if (!std::isnan(h)) fuzz::check(h >= 0.0 && h <= 1.0, std::string(what) + " outside [0, 1]");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::scratch_file("model.json");
  fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  NnModel model;
  if (!fuzz::accepts([&] { model = read_nn_model(path); })) return 0;

  std::optional<NnKernel> net;
  fuzz::check(fuzz::accepts([&] { net.emplace(model, path); }), "NnKernel refused a model read_nn_model accepted");
  const NnModel& m = net->model();
  const double kmid = 0.5 * (m.kmax_min + m.kmax_max);
  Eigen::Matrix<double, 4, Eigen::Dynamic> x(4, 3);
  x << 0.0, m.input_min[0], m.input_max[0],  //
      0.0, m.input_min[1], m.input_max[1],   //
      5.0, 0.0, 30.0,                        //
      kmid, m.kmax_min, m.kmax_max;
  const Eigen::VectorXd batch = net->forward_batch(x);
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    check_h(net->forward(x(0, c), x(1, c), x(2, c), x(3, c)), "h_nn");
    check_h(batch(c), "batch h_nn");
    (void)net->kink_distance({x(0, c), x(1, c), x(2, c), x(3, c)});
  }
  (void)net->is_safe(0.0, 0.0, 0.0, kmid);

  // Write (exact digits) and read back.
  const std::string copy = fuzz::scratch_file("copy.json");
  fuzz::check(fuzz::accepts([&] { write_nn_model(model, copy); }), "a model that was read cannot be written");
  NnModel back;
  fuzz::check(fuzz::accepts([&] { back = read_nn_model(copy); }), "a written model cannot be read back");
  fuzz::check(same_model(model, back), "round trip changed the model");
  return 0;
}
