#pragma once
// Stress test of the recursive-feasibility guarantee: every terminal variant on
// every random adversarial road, closed loop on the plant, no SUMO. A run ends at
// its first road departure (the guarantee is broken there; a controller that has
// lost the road would spend the rest of the run in slow failing solves), so
// road_departures is 0 or 1 per run.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mpc/mpc_config.hpp"
#include "mpc/terminal_function.hpp"
#include "sim/plant.hpp"
#include "sim/random_leader.hpp"
#include "sim/random_road.hpp"

namespace advroad {

struct StressCase {
  int road = 0;
  std::string variant;
};

struct StressOutcome {
  int road = 0;
  std::string variant;
  bool completed = false;
  std::string end;              // outcome_name
  int road_departures = 0;      // steps with a corner outside the lane (0 or 1: the run ends there)
  int fallback_steps = 0;
  int failsafe_steps = 0;       // fallback steps more than N steps after the last plan
  double min_edge_margin_m = 0.0;
  double mean_speed_mps = 0.0;
  double solve_time_mean_s = 0.0;
  // What the guarantee depends on (RunMetrics).
  int terminal_relaxed_steps = 0;
  double max_kmax_gap = 0.0;
  int candidate_infeasible_steps = 0;
  int solver_failure_steps = 0;
  // The first solve was accepted with its terminal set (false: the start lies outside
  // the controller's feasible set, where the guarantee promises nothing).
  bool start_feasible = true;
  // With a leader (StressSetup::leader): the smallest gap from the front bumper to its
  // rear bumper, and contacts (0 or 1: the run ends there).
  bool leader = false;
  double min_gap_m = 0.0;
  int collisions = 0;
};

struct StressSetup {
  RandomRoadSpec road;
  std::uint64_t seed = 1;
  MpcConfig mpc;                // terminal set per case
  VehicleParams car;
  PlantParams plant;
  double time_limit_s = 120.0;
  double start_v = 0.0;         // start speed [m/s]
  // An adversarial car ahead on every road (sim/random_leader.hpp).
  bool leader = false;
  RandomLeaderSpec leader_spec;
  // The nndk-adaptive network, loaded once (unused by the other variants).
  std::shared_ptr<const SmoothTerminalFunction> network;
  // Non-empty: each case writes its per-step log to <log_dir>/<variant>-road-<road>/log.csv
  // (the folder is created; `advroad plot run` reads it).
  std::string log_dir;
};

StressOutcome run_stress_case(const StressSetup& setup, const StressCase& c);

nlohmann::json to_json(const StressOutcome& o);
StressOutcome stress_outcome_from_json(const nlohmann::json& j);

// Per-variant totals, in the order variants first appear.
struct StressSummary {
  std::string variant;
  int roads = 0, completed = 0, roads_with_departures = 0;
  int road_departures = 0, fallback_steps = 0, failsafe_steps = 0;
  double min_edge_margin_m = 0.0, mean_speed_mps = 0.0, solve_time_mean_s = 0.0;
  int terminal_relaxed_steps = 0, candidate_infeasible_steps = 0, solver_failure_steps = 0;
  double max_kmax_gap = 0.0;
  int start_infeasible = 0;
  int leader_runs = 0, collisions = 0;
  double min_gap_m = 0.0;  // over the runs with a leader
};
std::vector<StressSummary> summarise(const std::vector<StressOutcome>& outcomes);

// The tables gain the start-infeasible, collision and gap columns when a run had a
// leader or started outside the feasible set (else they are as before).
std::string stress_table_markdown(const std::vector<StressSummary>& rows);
std::string stress_table_csv(const std::vector<StressSummary>& rows);

}  // namespace advroad
