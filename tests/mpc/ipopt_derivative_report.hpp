#pragma once
// One controller step with Ipopt's second-order derivative checker, for the
// derivative tests of every terminal set (built-in, registered from a test, or new).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "mpc/controller.hpp"
#include "mpc_test_support.hpp"

namespace advroad::mpc_test {

// Runs one step of the `variant` controller from a fixed state on `road` with Ipopt's
// derivative checker and returns its report (the checker's output file).
inline std::string ipopt_derivative_report(TerminalVariant variant, const RoadView& road,
                                           std::shared_ptr<const SmoothTerminalFunction> network = nullptr) {
  const std::string file = ::testing::TempDir() + "mpc_derivative_test_" + terminal_name(variant) + ".txt";
  std::remove(file.c_str());
  MpcConfig config;
  config.terminal = variant;
  config.horizon_s = 0.5;  // N = 10: the checker's cost grows with n^2
  config.ipopt_options.push_back({"derivative_test", "second-order"});
  // Ipopt's checker uses forward differences of step 1e-8: at its default random point
  // (every variable moved by up to 10) the objective is ~1e4 and round-off alone
  // exceeds its 1e-4 tolerance on the gradient. A radius of 0.1 still gives a generic
  // point with every variable perturbed.
  config.ipopt_options.push_back({"point_perturbation_radius", "0.1"});
  config.ipopt_options.push_back({"max_cpu_time", "100"});
  config.ipopt_options.push_back({"output_file", file});
  config.ipopt_options.push_back({"file_print_level", "5"});
  MpcController controller(config, VehicleParams{}, std::move(network));
  controller.step({5.0, 0.2, 0.05, 6.0}, {0.0, 0.0}, road);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace advroad::mpc_test
