// Strict configuration loading.
#include <gtest/gtest.h>

#include <fstream>

#include "model/error.hpp"
#include "mpc/mpc_config.hpp"

namespace advroad {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    load_mpc_config(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MpcConfig, BundledFileMatchesTheDocumentedDefaults) {
  const MpcConfig file = load_mpc_config(default_mpc_file());
  const MpcConfig defaults;
  EXPECT_EQ(file.horizon_s, defaults.horizon_s);
  EXPECT_EQ(file.ts, defaults.ts);
  EXPECT_EQ(file.terminal, defaults.terminal);
  EXPECT_EQ(file.linear_solver, defaults.linear_solver);
  EXPECT_EQ(defaults.linear_solver, LinearSolver::ldlt);
  EXPECT_EQ(file.weights.q_d, defaults.weights.q_d);
  EXPECT_EQ(file.weights.q_mu, defaults.weights.q_mu);
  EXPECT_EQ(file.weights.q_lat, defaults.weights.q_lat);
  EXPECT_EQ(file.weights.q_long, defaults.weights.q_long);
  EXPECT_EQ(file.weights.q_ddelta, defaults.weights.q_ddelta);
  EXPECT_EQ(file.weights.q_da, defaults.weights.q_da);
  EXPECT_EQ(file.weights.q_progress, defaults.weights.q_progress);
  EXPECT_EQ(file.weights.q_d_terminal, defaults.weights.q_d_terminal);
  EXPECT_EQ(file.weights.q_mu_terminal, defaults.weights.q_mu_terminal);
  EXPECT_EQ(file.adaptive_kmax.lambda, defaults.adaptive_kmax.lambda);
  EXPECT_EQ(file.adaptive_kmax.stop_distance_factor, defaults.adaptive_kmax.stop_distance_factor);
  EXPECT_EQ(file.adaptive_kmax.smoothing, defaults.adaptive_kmax.smoothing);
  EXPECT_EQ(file.terminal_speed_from_limits, defaults.terminal_speed_from_limits);
  EXPECT_EQ(file.feasibility_tol, defaults.feasibility_tol);
  EXPECT_EQ(file.feasibility_brake_fraction, defaults.feasibility_brake_fraction);
  EXPECT_EQ(file.planning_accel_fraction, defaults.planning_accel_fraction);
  EXPECT_EQ(file.recovery_brake_fraction, defaults.recovery_brake_fraction);
  EXPECT_EQ(file.warm_start_insertion_max_horizon_s, defaults.warm_start_insertion_max_horizon_s);
  EXPECT_EQ(file.malloc_top_pad_mb, defaults.malloc_top_pad_mb);
  EXPECT_EQ(file.road_screening_margin, defaults.road_screening_margin);
  EXPECT_EQ(file.speed_limit_sample_step, defaults.speed_limit_sample_step);
  EXPECT_EQ(file.adaptive_kmax.decay_quantum, defaults.adaptive_kmax.decay_quantum);
  EXPECT_EQ(file.nndk.network_file, defaults.nndk.network_file);
  EXPECT_EQ(file.envelope.beyond_known, defaults.envelope.beyond_known);
  EXPECT_EQ(file.envelope.kmax_unknown, defaults.envelope.kmax_unknown);
  EXPECT_EQ(file.envelope.grid_spacing_m, defaults.envelope.grid_spacing_m);
  EXPECT_EQ(file.envelope.rest_progress_penalty, defaults.envelope.rest_progress_penalty);
  EXPECT_EQ(file.envelope.inner_stop_line, defaults.envelope.inner_stop_line);
  EXPECT_EQ(file.envelope.inner_from_s, defaults.envelope.inner_from_s);
  EXPECT_EQ(file.envelope.inner_brake_from_s, defaults.envelope.inner_brake_from_s);
  EXPECT_EQ(file.backup.natural_frequency, defaults.backup.natural_frequency);
  EXPECT_EQ(file.backup.damping, defaults.backup.damping);
  EXPECT_EQ(file.backup.min_speed, defaults.backup.min_speed);
  EXPECT_EQ(file.ipopt_options, defaults.ipopt_options);
  EXPECT_EQ(file.horizon_steps(), 40);
}

TEST(MpcConfig, UnknownKeysAreRejectedWithAHint) {
  EXPECT_NE(error_of(write_temp("mpc_bad1.yaml", "mpc:\n  weights:\n    q_dd: 3\n")).find("did you mean 'q_d"),
            std::string::npos);
  EXPECT_NE(error_of(write_temp("mpc_bad2.yaml", "mpc:\n  horizon: 3\n")).find("horizon_s"), std::string::npos);
  EXPECT_NE(error_of(write_temp("mpc_bad3.yaml", "mpc:\n  ipopt:\n    tole: 1e-3\n")).find("'tol'"),
            std::string::npos);
  EXPECT_NE(error_of(write_temp("mpc_bad4.yaml", "mpc:\n  ipopt:\n    max_iter: lots\n")).find("max_iter"),
            std::string::npos);
  EXPECT_NE(error_of(write_temp("mpc_bad5.yaml", "mpc:\n  horizon_s: 2.01\n")).find("whole number"),
            std::string::npos);
  EXPECT_NE(error_of(write_temp("mpc_bad6.yaml", "mpc:\n  recovery_brake_fraction: 1.5\n"))
                .find("recovery_brake_fraction"),
            std::string::npos);
}

// The backup tracker's gains: each bad value names its key.
// Ipopt may only stop at points the controller's feasibility check accepts.
TEST(MpcConfig, IpoptConstraintTolerancesAreWithinTheFeasibilityCheck) {
  const std::string acceptable =
      error_of(write_temp("mpc_acc.yaml", "mpc:\n  ipopt:\n    acceptable_constr_viol_tol: 1e-2\n"));
  EXPECT_NE(acceptable.find("mpc.ipopt.acceptable_constr_viol_tol = 0.01 must be <= mpc.feasibility_tol"),
            std::string::npos)
      << acceptable;
  const std::string tight = error_of(write_temp("mpc_cv.yaml", "mpc:\n  feasibility_tol: 1e-9\n"));
  EXPECT_NE(tight.find("mpc.ipopt.constr_viol_tol = 1e-08 must be <= mpc.feasibility_tol"), std::string::npos)
      << tight;
  EXPECT_EQ(error_of(write_temp("mpc_acc_ok.yaml", "mpc:\n  ipopt:\n    acceptable_constr_viol_tol: 1e-5\n")), "");
  // Left out, Ipopt's own default (1e-2) applies, and is refused.
  MpcConfig without;
  std::erase_if(without.ipopt_options, [](const auto& o) { return o.first == "acceptable_constr_viol_tol"; });
  EXPECT_THROW(validate(without, "test"), InputError);
}

// Ipopt's relaxation of the bounds on s (path coordinates, up to 100 km) must stay
// within the feasibility check: its default 1e-8 is refused.
TEST(MpcConfig, BoundRelaxationOfThePathCoordinateIsWithinTheFeasibilityCheck) {
  const std::string loose = error_of(write_temp("mpc_relax.yaml", "mpc:\n  ipopt:\n    bound_relax_factor: 1e-8\n"));
  EXPECT_NE(loose.find("mpc.ipopt.bound_relax_factor = 1e-08 must be <= mpc.feasibility_tol"), std::string::npos)
      << loose;
  EXPECT_EQ(error_of(write_temp("mpc_relax_ok.yaml", "mpc:\n  ipopt:\n    bound_relax_factor: 0\n")), "");
  MpcConfig without;
  std::erase_if(without.ipopt_options, [](const auto& o) { return o.first == "bound_relax_factor"; });
  EXPECT_THROW(validate(without, "test"), InputError);
}

TEST(MpcConfig, BadBackupGainsNameTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"natural_frequency: 0", "natural_frequency"},
      {"natural_frequency: 5", "natural_frequency"},  // above 0.2 / ts = 4
      {"natural_frequency: .nan", "natural_frequency"},
      {"damping: 0.1", "damping"},
      {"damping: -1", "damping"},
      {"min_speed: 0", "min_speed"},
      {"gain: 1", "gain"},
  };
  int i = 0;
  for (const auto& [line, key] : cases) {
    const std::string message =
        error_of(write_temp("mpc_backup" + std::to_string(i++) + ".yaml", std::string("mpc:\n  backup:\n    ") + line + "\n"));
    EXPECT_NE(message.find(key), std::string::npos) << line << ": " << message;
    EXPECT_NE(message.find("backup"), std::string::npos) << line << ": " << message;
  }
}

TEST(MpcConfig, OverridesAndHorizon) {
  const MpcConfig c = load_mpc_config(
      write_temp("mpc_ok.yaml", "mpc:\n  horizon_s: 14\n  terminal: dd-fixed\n  ipopt:\n    tol: 1e-7\n"));
  EXPECT_EQ(c.horizon_steps(), 280);
  EXPECT_EQ(c.terminal, TerminalVariant::dd_fixed);
  bool found = false;
  for (const auto& [name, value] : c.ipopt_options)
    if (name == "tol") found = value == "1e-7";
  EXPECT_TRUE(found);
}

TEST(MpcConfig, LinearSolverIsLdltOrMumps) {
  EXPECT_EQ(load_mpc_config(write_temp("mpc_ls1.yaml", "mpc:\n  linear_solver: mumps\n")).linear_solver,
            LinearSolver::mumps);
  EXPECT_EQ(load_mpc_config(write_temp("mpc_ls2.yaml", "mpc:\n  linear_solver: ldlt\n")).linear_solver,
            LinearSolver::ldlt);
  for (const char* name : {"ldlt", "mumps"}) EXPECT_EQ(linear_solver_name(parse_linear_solver(name)), name);
  // Ipopt's name for what ldlt does is not accepted, nor anything else.
  for (const std::string bad : {"pardiso", "ma27", "LDLT"}) {
    const std::string error = error_of(write_temp("mpc_ls_bad.yaml", "mpc:\n  linear_solver: " + bad + "\n"));
    EXPECT_NE(error.find("mpc.linear_solver"), std::string::npos) << error;
    EXPECT_NE(error.find("'" + bad + "'"), std::string::npos) << error;
    EXPECT_NE(error.find("(valid: ldlt, mumps)"), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  // Ipopt's own option would bypass the choice (and the check): refused, pointing to the key.
  const std::string error =
      error_of(write_temp("mpc_ls_ipopt.yaml", "mpc:\n  ipopt:\n    linear_solver: pardiso\n"));
  EXPECT_NE(error.find("mpc.ipopt.linear_solver"), std::string::npos) << error;
  EXPECT_NE(error.find("mpc.linear_solver (valid: ldlt, mumps)"), std::string::npos) << error;
  MpcConfig programmatic;
  programmatic.ipopt_options.emplace_back("linear_solver", "mumps");
  EXPECT_THROW(validate(programmatic, "test"), InputError);
}

// dd-envelope's section: one-line errors naming the key.
TEST(MpcConfig, EnvelopeSectionIsCheckedKeyByKey) {
  const MpcConfig c = load_mpc_config(write_temp(
      "mpc_env.yaml", "mpc:\n  envelope:\n    beyond_known: adversarial-road\n    kmax_unknown: 0.1\n"
                      "    grid_spacing_m: 0.5\n"));
  EXPECT_EQ(c.envelope.beyond_known, BeyondKnown::adversarial_road);
  EXPECT_EQ(c.envelope.kmax_unknown, 0.1);
  EXPECT_EQ(c.envelope.grid_spacing_m, 0.5);
  const std::pair<std::string, std::string> bad[] = {
      {"kmax_unknown: 0", "mpc.envelope.kmax_unknown"},     {"kmax_unknown: -0.1", "mpc.envelope.kmax_unknown"},
      {"kmax_unknown: 0.3", "mpc.envelope.kmax_unknown"},   {"grid_spacing_m: 0", "mpc.envelope.grid_spacing_m"},
      {"grid_spacing_m: -1", "mpc.envelope.grid_spacing_m"}, {"grid_spacing_m: 1.5", "mpc.envelope.grid_spacing_m"},
      {"beyond_known: maybe", "mpc.envelope.beyond_known"}, {"kmax: 0.1", "kmax"}};
  for (const auto& [line, key] : bad) {
    const std::string error = error_of(write_temp("mpc_env_bad.yaml", "mpc:\n  envelope:\n    " + line + "\n"));
    EXPECT_NE(error.find(key), std::string::npos) << line << ": " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

TEST(MpcConfig, TerminalNames) {
  for (const std::string& name : terminal_names()) EXPECT_EQ(terminal_name(parse_terminal(name)), name);
  try {
    parse_terminal("dd");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none, zero-velocity, dd-fixed, dd-adaptive, nndk-adaptive"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace advroad
