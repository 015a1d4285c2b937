#pragma once
// Path-following MPC facade (SPEC section 3): one call per control period. The
// closed loop and the SUMO plugin are written against this header only; Ipopt stays
// behind the implementation.
#include <memory>
#include <string>
#include <vector>

#include "model/curvilinear.hpp"
#include "model/vehicle.hpp"
#include "mpc/mpc_config.hpp"
#include "mpc/path_limit.hpp"
#include "mpc/terminal_function.hpp"
#include "road/road_view.hpp"

namespace advroad {

// The fallback of a step without an accepted solve: the backup manoeuvre tracked by
// feedback (mpc/fallback_policy.hpp), counted as plan_backup within N steps of the last
// accepted plan and as failsafe beyond them or without any plan.
enum class Fallback { none, plan_backup, failsafe };
std::string fallback_name(Fallback fallback);  // "none", "plan-backup", "failsafe"

struct MpcStepResult {
  Input<double> input{0.0, 0.0};  // always finite and inside its limits and U(v)
  bool solved = false;            // Ipopt converged to an acceptable point
  int iterations = 0;
  double solve_time_s = 0.0;      // wall clock, from the first attempt to the last
  double solve_cpu_s = 0.0;       // the solving thread's CPU time over the same span
  std::string status;             // Ipopt status name or "fallback"
  double kmax_used = 0.0, kmax_ahead = 0.0;
  Fallback fallback = Fallback::none;
  std::vector<PathState<double>> plan_states;  // N+2 predicted states
  std::vector<Input<double>> plan_inputs;      // N+1 inputs
  // Additions beyond the agreed shape (for logs):
  std::string ipopt_status;       // Ipopt's status name, also when status == "fallback"
  double v_bar = 0.0;             // Z_DD speed cap used (dd variants)
  // kmax_used or v_bar was relaxed to what braking within the horizon can reach
  // (then kmax_used < max(kmax_ahead, smoothed kmax) or v_bar > the limit ahead).
  bool terminal_relaxed = false;
  // The accepted solve's terminal set was the network (nndk-adaptive; false when it
  // fell back to Z_DD), and it needed the full a_max (the planning margin's retry).
  bool terminal_network = false;
  bool full_accel = false;
  // kmax_ahead - kmax_used, at least 0, for the sets whose kmax bounds the adversary's
  // curvature (Z_DD, the network); 0 for the others (their kmax_used is 0).
  double kmax_gap = 0.0;
  // Recursive feasibility (mpc/candidate_check.hpp): the previous plan's candidate for
  // this step (checked: a plan existed), what it violates most ("" when feasible):
  // its group, then ":" and the row's piece or the bounded variable where that says
  // more, e.g. "road", "terminal:envelope-row", "terminal:mu", "speed:v"
  // (CandidateVerdict), and its largest violation of a bound or row.
  bool candidate_checked = false;
  std::string candidate_violated;
  double candidate_violation = 0.0;
  // nndk-adaptive: why the step's terminal set was Z_DD instead of the network (that of
  // the accepted solve; of the terminal set's first choice when no solve was accepted).
  NetworkFallback terminal_fallback_reason = NetworkFallback::none;
};

// Running totals since construction or reset().
struct MpcCounters {
  int steps = 0;
  int solved = 0;
  int failsafe = 0;  // fallback steps beyond N steps of the last accepted plan or without a plan
  long iterations = 0;
  int screening_repeats = 0;  // solves repeated because a screened-out road row was hit
  int terminal_retries = 0;   // nndk solves that failed and were repeated with Z_DD
  int full_accel_retries = 0; // failed solves repeated with the full a_max (recovered or not)
  int holds = 0;              // solved steps whose plan was to stay at rest, without a solve
  // Fallback steps within N steps of the last accepted plan: every step that is not
  // solved is a fallback, counted as failsafe or as this.
  int plan_backup() const { return steps - solved - failsafe; }
};

// Test hook: the step() calls with index in [first_step, last_step] (0-based, counted
// since construction or reset()) run Ipopt with max_iter = max_iter, which makes them
// fail and exercises the fallback path.
struct FaultInjection {
  int first_step = -1;
  int last_step = -1;
  int max_iter = 0;
};

class MpcController {
 public:
  // nndk-adaptive needs a network: with this constructor it is read from
  // config.nndk.network_file (mpc/nndk_terminal.hpp); InputError "no network file
  // given" when that is empty, or naming the file when it cannot be used.
  MpcController(const MpcConfig& config, const VehicleParams& car);
  // For nndk-adaptive with an already loaded network (ignored by other variants).
  MpcController(const MpcConfig& config, const VehicleParams& car,
                std::shared_ptr<const SmoothTerminalFunction> network);
  ~MpcController();
  MpcController(MpcController&&) noexcept;
  MpcController& operator=(MpcController&&) noexcept;

  MpcStepResult step(const PathState<double>& measured, const Input<double>& last_applied, const RoadView& road);
  // Points on the road (arc length s) the car must be able to stop before, kept until
  // changed (SPEC 8.2; dd-envelope sets V = 0 there, the other sets ignore them).
  void set_obstacles(std::vector<double> obstacles_s);
  // The traffic's limit on s at every node (SPEC 8.2: the worst-case leader, a stop
  // line), for every terminal set; kept until changed. Default: none.
  void set_path_limit(const mpc::PathLimit& limit);
  // Forgets the plan, the kmax history and the counters.
  void reset();

  void set_fault_injection(const FaultInjection& fault);
  const MpcCounters& counters() const;
  const MpcConfig& config() const;
  int horizon_steps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace advroad
