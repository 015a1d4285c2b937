#pragma once
// Lane-keeping, comfort and solver metrics of a closed-loop run (metrics.json).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/step_record.hpp"

namespace advroad {

struct RunMetrics {
  bool completed = false;
  double sim_time_s = 0.0;
  double distance_m = 0.0;
  int road_departures = 0;      // steps with a car corner outside the lane
  double min_edge_margin_m = 0.0;
  double max_abs_d_m = 0.0;
  double mean_abs_d_m = 0.0;
  double v_max_mps = 0.0;
  double comb_acc_mean = 0.0;   // sqrt(a_lat^2 + a_long^2) of the plant
  double comb_acc_max = 0.0;
  double lat_acc_max = 0.0;
  int fallback_steps = 0;       // steps whose solve was not accepted: the backup manoeuvre applied
  int failsafe_steps = 0;       // ... of which more than N steps after the last accepted plan (or without one)
  int plan_backup_steps = 0;    // ... the others (fallback_steps = plan_backup_steps + failsafe_steps)
  int full_accel_steps = 0;     // steps whose plan needed the full a_max (margin given up)
  // What the guarantee depends on (StepRecord): relaxed terminal sets, the largest
  // kmax_ahead - kmax_used, steps whose candidate violated a constraint, and fallback
  // steps whose candidate did not (the solver's failures).
  int terminal_relaxed_steps = 0;
  double max_kmax_gap = 0.0;
  int candidate_infeasible_steps = 0;
  int solver_failure_steps = 0;
  int network_fallback_steps = 0;  // nndk-adaptive: accepted solves with Z_DD instead of the network
  double solve_time_mean_s = 0.0;
  double solve_time_p95_s = 0.0;
  double solve_time_max_s = 0.0;
  double solve_cpu_mean_s = 0.0;  // the solving thread's CPU time: what the machine's load does not inflate
  double iterations_mean = 0.0;
};

RunMetrics compute_metrics(const std::vector<StepRecord>& records, bool completed);

// The closed loop's keys of the metrics schema (sim/metric_schema.hpp).
nlohmann::json to_json(const RunMetrics& metrics);

// Writes JSON (pretty, one key per line); throws InputError when it cannot.
void write_json(const std::string& path, const nlohmann::json& json);

}  // namespace advroad
