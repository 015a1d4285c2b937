#pragma once
// One control period of a closed-loop run, as logged (log.csv) and summarised
// (metrics.json).
#include <limits>
#include <string>
#include <vector>

#include "mpc/controller.hpp"

namespace advroad {

struct StepRecord {
  double t = 0.0;
  // Measured state (the plant's rear axle projected onto the road).
  double s = 0.0, d = 0.0, mu = 0.0, v = 0.0;
  // Applied input and the plant's accelerations over the period.
  double delta = 0.0, a = 0.0;
  double a_lat = 0.0, a_long = 0.0;
  // Road at s and the controller's view of it.
  double kappa = 0.0, kmax_used = 0.0, kmax_ahead = 0.0, speed_limit = 0.0;
  double lane_left = 0.0, lane_right = 0.0;
  double edge_margin = 0.0;  // nearest car corner to the lane edge, > 0 inside
  // Solver.
  double solve_time_s = 0.0;  // wall clock
  double solve_cpu_s = 0.0;   // the solving thread's CPU time
  int iterations = 0;
  std::string status;
  Fallback fallback = Fallback::none;
  // What the guarantee depends on (MpcStepResult): the terminal set was relaxed (1/0);
  // kmax_ahead - kmax_used of the sets with a kmax (>= 0); the previous plan's
  // candidate for this step: "none" (no plan), "ok" (feasible) or what it violates
  // (MpcStepResult::candidate_violated), with its largest violation; a solver failure
  // (1/0): a fallback step whose candidate was not found infeasible (the NLP had a
  // feasible point, or there was no plan to tell).
  int terminal_relaxed = 0;
  double kmax_gap = 0.0;
  std::string candidate = "none";
  double candidate_violation = 0.0;
  int solver_failure = 0;
  // nndk-adaptive: why the terminal set was Z_DD, not the network (network_fallback_name).
  std::string network_fallback = network_fallback_name(NetworkFallback::none);
  // The plan applied was solved with the full a_max: the planning margin was given up
  // (MpcConfig::planning_accel_fraction). Not in log.csv.
  bool full_accel = false;
  // Global pose of the car's centre, and (in SUMO) the lane it is on.
  double x = 0.0, y = 0.0, yaw = 0.0;
  std::string lane_id;
  // The traffic ahead (SUMO runs, SPEC 8.2): the leader on the path (id "" and NaN
  // gap and speed when none), the gap from the ego's front bumper to its rear; the
  // next signal's state letter for the ego's link ("" when none) and the distance of
  // its stop line from the front bumper; a cut-in (1/0): this step braked at the
  // most U(v) allows for a vehicle that entered the path ahead too close.
  std::string leader_id;
  double leader_gap = std::numeric_limits<double>::quiet_NaN();
  double leader_speed = std::numeric_limits<double>::quiet_NaN();
  std::string signal;
  double signal_dist = std::numeric_limits<double>::quiet_NaN();
  int cut_in = 0;
  // [m] the reference path's offset from the middle of the lane, left positive:
  // (lane_right - lane_left) / 2. Non-zero where the reference leaves a kinked
  // centre line (SPEC 8.4); kappa is that reference's curvature.
  double ref_offset = 0.0;
};

// The step's plan was solved and accepted with its terminal set: no fallback and no
// relaxed terminal set. At a run's first step this is the guarantee's premise.
inline bool accepted_with_terminal_set(const StepRecord& r) {
  return r.fallback == Fallback::none && r.terminal_relaxed == 0;
}

// Writes the per-step log; throws InputError when the file cannot be written.
void write_log_csv(const std::string& path, const std::vector<StepRecord>& records);

// Reads a log written by write_log_csv (for plots and comparisons); InputError
// naming the file and line when it is not one. A log written before the guarantee's
// columns (terminal_relaxed .. solver_failure) or the traffic's (leader_id ..
// cut_in, ref_offset) reads with their defaults.
std::vector<StepRecord> read_log_csv(const std::string& path);

}  // namespace advroad
