// Writes the inputs of the `advroad plot` command-line tests into a folder: two
// runs (one with metrics.json), a malformed log, a small synthetic kernel, a
// truncated kernel and a tiny network model.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "safeset/kernel_grid.hpp"
#include "safeset/kernel_io.hpp"
#include "safeset/nn_kernel.hpp"
#include "sim/step_record.hpp"

namespace fs = std::filesystem;
using namespace advroad;

static std::vector<StepRecord> run(double scale) {
  std::vector<StepRecord> rs;
  for (int i = 0; i < 200; ++i) {
    StepRecord r;
    r.t = 0.05 * i;
    r.s = 0.4 * i;
    r.v = scale * (6 + std::sin(0.03 * i));
    r.d = 0.2 * std::sin(r.s / 10);
    r.mu = 0.05 * std::cos(r.s / 10);
    r.kappa = 0.01 * std::sin(r.s / 20);
    r.kmax_used = 0.012;
    r.kmax_ahead = 0.011;
    r.speed_limit = 13.9;
    r.lane_left = r.lane_right = 1.6;
    r.edge_margin = 0.3;
    r.solve_time_s = 0.02;
    r.status = "Solve_Succeeded";
    r.lane_id = "e0_0";
    rs.push_back(r);
  }
  return rs;
}

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const fs::path dir = argv[1];
  fs::create_directories(dir / "run_a");
  fs::create_directories(dir / "run_b");
  fs::create_directories(dir / "bad_log");
  write_log_csv((dir / "run_a" / "log.csv").string(), run(1.0));
  std::ofstream(dir / "run_a" / "metrics.json") << R"({"completed": true, "terminal": "dd-adaptive", "horizon_s": 2.0})" << "\n";
  write_log_csv((dir / "run_b" / "log.csv").string(), run(0.6));
  write_log_csv((dir / "bad_log" / "log.csv").string(), run(1.0));
  std::ofstream(dir / "bad_log" / "log.csv", std::ios::app) << "1.0,2.0,oops\n";

  Kernel k;
  k.spec = paper_spec(VehicleParams{}, {1.25, 1.25}, 0.05, 21, 17, 15);
  const KernelSpec& s = k.spec;
  k.safe.assign(static_cast<std::size_t>(s.cell_count()), 0);
  for (std::int64_t c = 0; c < s.cell_count(); ++c) {
    const ReducedState<double> z = s.cell_state(c);
    k.safe[static_cast<std::size_t>(c)] = s.in_constraint_set(z.d, z.mu) && z.v < 4.0 - 5 * std::abs(z.d) - 10 * std::abs(z.mu);
  }
  write_kernel(k, (dir / "k.bin").string());
  write_kernel(k, (dir / "bad.bin").string());
  fs::resize_file(dir / "bad.bin", 100);

  NnModel m;
  m.activation = NnActivation::tanh;
  NnLayer hidden, out;
  hidden.weights = Eigen::MatrixXd::Zero(2, 4);
  hidden.weights(0, 2) = 2.0;  // speed
  hidden.weights(1, 0) = 1.5;  // |d|-ish via two neurons would need more; one is enough here
  hidden.biases = Eigen::VectorXd::Zero(2);
  out.weights = Eigen::MatrixXd(1, 2);
  out.weights << -3.0, 0.3;
  out.biases = Eigen::VectorXd::Constant(1, -1.0);
  m.layers = {hidden, out};
  m.input_min = {s.d.start, s.mu.start, s.v.start, 0.001};
  m.input_max = {s.d.end, s.mu.end, s.v.end, 0.1};
  m.kmax_min = 0.001;
  m.kmax_max = 0.1;
  m.d_min = -0.3415;
  m.d_max = 0.3415;
  m.training_grid = {21, 17, 15};
  write_nn_model(m, (dir / "net.json").string());
  std::printf("fixtures in %s\n", dir.c_str());
  return 0;
}
