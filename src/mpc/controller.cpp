#include "mpc/controller.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpUtils.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <malloc.h>
#include <optional>

#include "model/error.hpp"
#include "mpc/admissible.hpp"
#include "mpc/candidate_check.hpp"
#include "mpc/fallback_policy.hpp"
#include "mpc/ipopt_session.hpp"
#include "mpc/nlp.hpp"
#include "mpc/nndk_terminal.hpp"
#include "mpc/solve_attempts.hpp"
#include "mpc/terminal_set.hpp"
#include "mpc/terminal_zdd.hpp"
#include "mpc/thread_cpu_time.hpp"
#include "mpc/warm_start.hpp"

namespace advroad {

using mpc::kS;
using mpc::kD;
using mpc::kV;
using mpc::kDelta;
using mpc::kA;
using mpc::OcpLayout;
using mpc::TerminalChoice;

std::string fallback_name(Fallback fallback) {
  switch (fallback) {
    case Fallback::none: return "none";
    case Fallback::plan_backup: return "plan-backup";
    case Fallback::failsafe: return "failsafe";
  }
  return "?";
}

namespace {

// MUMPS allocates and frees its factorisation workspace at every factorisation; glibc
// returns the top of the heap to the system in between, so every factorisation
// page-faults its workspace in again. Keeping a pad at the top of the heap removes that
// (measured N = 280: 54,600 -> 1,900 page faults per 100 solves, about 20 % less CPU).
// mallopt is process-wide, hence a configuration switch.
void tune_malloc(int top_pad_mb) {
  static const bool done = [&] { return mallopt(M_TOP_PAD, top_pad_mb * 1024 * 1024) == 1; }();
  (void)done;
}

// When a step's solve began, by the wall clock and by the solving thread's CPU time.
struct SolveClock {
  std::chrono::steady_clock::time_point wall;
  double cpu = 0.0;
};

}  // namespace

// Road screening (see PathFollowingNlp::screen_road_rows): a screened-out node must
// keep this margin [m] to the lane edge at the solution, else its rows are added and
// the solve repeated, at most kMaxScreeningRepeats times.
constexpr double kScreenedRowMargin = 0.01;
constexpr int kMaxScreeningRepeats = 3;
// hold_at_rest: [m/s] up to this measured speed the car can stop within one step
// (braking at 0.2 m/s^2), [m] the room ahead below which standing still is the plan
// (the NLP's best plan would creep at most that far).
constexpr double kHoldSpeed = 0.01;
constexpr double kHoldRoomM = 0.05;

struct MpcController::Impl {
  MpcConfig config;
  VehicleParams car;
  // The car with a_comb_max at planning_accel_fraction: what the NLP plans with.
  VehicleParams plan_car;
  std::unique_ptr<mpc::TerminalSet> terminal_set;
  Ipopt::SmartPtr<mpc::PathFollowingNlp> nlp;
  OcpLayout layout;
  std::optional<mpc::WarmStart> warm_start;
  std::optional<mpc::FallbackPolicy> fallback;
  std::optional<mpc::IpoptSession> ipopt;
  mpc::Plan plan;
  mpc::PrimalDual retry_start;  // the warm start, kept for the retries of a failed solve
  bool cold_start = false;      // this step's start is the rollout (solve_attempts' cold retry)
  mpc::PrimalDual hold_point;   // hold_at_rest's plan
  MpcCounters counters;
  FaultInjection fault;
  std::string_view last_form = "none";
  std::vector<double> obstacles_s;
  std::vector<double> candidate;  // the previous plan's candidate of this step (candidate_check.hpp)
  mpc::PathLimit path_limit;

  Impl(const MpcConfig& c, const VehicleParams& v, std::shared_ptr<const SmoothTerminalFunction> network)
      : config(c), car(v), plan_car(planning_car(v, c)) {
    validate(config, "mpc configuration");
    validate(car, "vehicle");
    const std::string terminal = terminal_name(config.terminal);
    if (mpc::terminal_set_needs_network(terminal) && !network) {
      if (config.nndk.network_file.empty())
        throw InputError("terminal " + terminal + ": no network file given (set mpc.nndk.network_file)");
      network = load_nndk_terminal(config.nndk.network_file);  // InputError naming the file
    }
    terminal_set = mpc::make_terminal_set(terminal, mpc::TerminalSetup{&config, car, plan_car, network});
    nlp = new mpc::PathFollowingNlp(config.horizon_steps(), config.ts, car, config.weights,
                                    terminal_set->constraint_pieces(), std::move(network));
    layout = nlp->layout();
    warm_start.emplace(layout, config, car);
    fallback.emplace(layout, config, car);
    if (config.malloc_top_pad_mb > 0) tune_malloc(config.malloc_top_pad_mb);
    ipopt.emplace(config.ipopt_options, config.linear_solver, config.cold_start_mu_init);
  }

  int N() const { return layout.N; }

  MpcStepResult step(const PathState<double>& measured, const Input<double>& last_applied, const RoadView& road) {
    const int step_index = counters.steps++;
    MpcStepResult result;
    // Algorithm 1 looks at the previous solution only, so the terminal set is known
    // before the warm start is built.
    const TerminalChoice terminal = choose_terminal(measured, road);
    mpc::PrimalDual& start = nlp->start();
    cold_start = warm_start->build(start, plan, measured, road, *terminal_set, terminal);
    result.kmax_ahead = terminal.kmax_ahead;
    result.kmax_used = terminal.kmax_used;
    result.v_bar = terminal.v_bar;
    result.terminal_relaxed = terminal.capped;
    if (terminal.form == mpc::ZddTerminal::kForm || terminal.network)
      result.kmax_gap = std::max(0.0, terminal.kmax_ahead - terminal.kmax_used);
    check_candidate(measured, last_applied, road, terminal, result);
    result.terminal_fallback_reason = terminal.network_fallback;
    if (hold_at_rest(measured, last_applied, road, terminal, result)) return result;

    const std::vector<mpc::SolveAttempt> attempts = solve_attempts(terminal, start, measured, road, step_index);
    SolveClock t0;
    Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
    const mpc::SolveAttempt* solved = nullptr;
    for (const mpc::SolveAttempt& attempt : attempts) {
      status = run_attempt(attempt, measured, last_applied, road, result, t0);
      solved = &attempt;
      if (mpc::converged(status)) break;
    }
    result.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0.wall).count();
    result.solve_cpu_s = mpc::thread_cpu_seconds() - t0.cpu;
    result.ipopt_status = mpc::status_name(status);
    counters.iterations += result.iterations;

    if (mpc::converged(status) && nlp->max_violation() <= config.feasibility_tol) {
      accept(nlp->solution(), solved->terminal, measured, result);
      return result;
    }
    fallback->apply(plan, measured, road, result);
    if (result.fallback == Fallback::failsafe) ++counters.failsafe;
    return result;
  }

  // At (or within a braking step of) rest, with no more than kHoldRoomM left before
  // the point the car must stop by or the traffic's limit of the first node: the plan
  // that stays put (stop within the first step, then every node there, a = 0, the
  // steering held) is this step's plan when it is feasible for the NLP, without a
  // solve. There the NLP's feasible set has shrunk to about that one plan (every
  // v_k >= 0 and s_{N+1} <= a limit within a hair of s_0): an interior point method has
  // no interior to work in, and Ipopt stalls (measured behind a standing leader: 38 to
  // 115 iterations per solve, every other one a fallback).
  bool hold_at_rest(const PathState<double>& measured, const Input<double>& last_applied, const RoadView& road,
                    const TerminalChoice& terminal, MpcStepResult& result) {
    if (!(measured.v <= kHoldSpeed)) return false;
    const Input<double> first = project_to_admissible({last_applied.delta, -measured.v / config.ts}, measured.v, car);
    PathState<double> rest = mpc::trapezoid_step(measured, first, road, car.wheelbase, config.ts);
    rest.v = 0.0;
    hold_point.x.assign(layout.num_vars(), 0.0);
    hold_point.has_duals = false;
    for (int k = 0; k <= N() + 1; ++k) {
      const PathState<double>& x = k == 0 ? measured : rest;
      const int b = layout.var(k, 0);
      hold_point.x[b + kS] = x.s, hold_point.x[b + mpc::kD] = x.d, hold_point.x[b + mpc::kMu] = x.mu;
      hold_point.x[b + kV] = x.v;
      if (k <= N()) hold_point.x[b + kDelta] = first.delta, hold_point.x[b + kA] = k == 0 ? first.a : 0.0;
    }
    fill_solve_data(measured, last_applied, road, terminal, false, &hold_point.x);
    const mpc::SolveData& data = nlp->data();
    const double limit = std::min(data.terminal_upper[kS], data.path_limit.at(config.ts));
    if (!(limit - rest.s <= kHoldRoomM) || !(nlp->violation(hold_point.x.data()) <= config.feasibility_tol)) return false;
    result.status = result.ipopt_status = "Hold_At_Rest";
    ++counters.holds;
    accept(hold_point, terminal, measured, result);
    return true;
  }

  // The previous plan's candidate against this step's NLP with the terminal set chosen
  // and the a_max that plan was solved with (it met that U(v)); the solves that follow
  // fill the NLP's data again.
  void check_candidate(const PathState<double>& measured, const Input<double>& last_applied, const RoadView& road,
                       const TerminalChoice& terminal, MpcStepResult& result) {
    if (!plan.valid) return;
    const VehicleParams& accel_car = plan.full_accel ? car : plan_car;
    // The backup's steps brake within the cap this NLP puts on the inner inputs.
    mpc::build_candidate(plan, *fallback, layout, measured, road, accel_car, config.ts, candidate,
                         terminal_set->brake_cap(terminal));
    fill_solve_data(measured, last_applied, road, terminal, plan.full_accel, &candidate);
    const mpc::CandidateVerdict verdict = mpc::check_candidate(*nlp, candidate, mpc::kCandidateTolerance);
    result.candidate_checked = true;
    if (verdict.infeasible()) {
      result.candidate_violated = verdict.group;
      if (!verdict.detail.empty() && verdict.detail != verdict.group)
        result.candidate_violated += ":" + std::string(verdict.detail);
    }
    result.candidate_violation = verdict.violation;
  }

  // The kmax policy of the terminal set reads the previous plan's terminal state.
  TerminalChoice choose_terminal(const PathState<double>& measured, const RoadView& road) {
    mpc::TerminalContext ctx;
    ctx.measured = measured;
    ctx.road = &road;
    ctx.has_plan = plan.valid;
    ctx.obstacles_s = obstacles_s;
    if (plan.valid) {
      const int t = layout.var(N() + 1, 0);
      ctx.plan_s = plan.point.x[t + kS];
      ctx.plan_v = plan.point.x[t + kV];
      ctx.plan_age = plan.age;
    }
    return terminal_set->choose(ctx);
  }

  std::vector<mpc::SolveAttempt> solve_attempts(const TerminalChoice& terminal, const mpc::PrimalDual& start,
                                                const PathState<double>& measured, const RoadView& road,
                                                int step_index) const {
    mpc::AttemptInputs in;
    in.terminal = terminal;
    in.terminal_retry = terminal_set->retry(terminal);
    in.after_full = plan.valid && plan.full_accel;
    // After a full-a_max step, no margin try while the car is too fast for the margin
    // in the curvature where it is: that try fails (15 iterations each). Measured on
    // the country road, with the recovery bounds: without this 5 fallback steps.
    in.try_margin = !in.after_full || measured.v <= margin_curve_speed(road, measured.s);
    in.plan_duals = start.has_duals && plan.valid && plan.form == terminal.form;
    in.cold_start = cold_start;
    in.injected = step_index >= fault.first_step && step_index <= fault.last_step;
    in.injected_max_iter = fault.max_iter;
    in.configured_max_iter = ipopt->configured_max_iter();
    return mpc::solve_attempts(in);
  }

  // One attempt: its data and road rows, then the screened solve. The first attempt
  // keeps its warm start for the others; the solve time counts from there.
  Ipopt::ApplicationReturnStatus run_attempt(const mpc::SolveAttempt& attempt, const PathState<double>& measured,
                                             const Input<double>& last_applied, const RoadView& road,
                                             MpcStepResult& result, SolveClock& t0) {
    mpc::PrimalDual& start = nlp->start();
    const bool first = attempt.kind == mpc::SolveAttempt::Kind::first;
    if (!first) {
      start = retry_start;
      if (attempt.primal_only) start.has_duals = false;
    }
    fill_solve_data(measured, last_applied, road, attempt.terminal, attempt.full_accel);
    // A change of terminal form changes which variables are fixed (mu_{N+1} = 0 in
    // Z_DD), a change of the screened road rows the rows: then Ipopt must rebuild its
    // structure.
    bool rows_changed = nlp->screen_road_rows(start.x.data(), config.road_screening_margin);
    if (nlp->screen_path_limit_rows()) rows_changed = true;
    if (nlp->screen_envelope_stop_rows()) rows_changed = true;
    const bool same_structure = attempt.may_reuse_structure && attempt.terminal.form == last_form && !rows_changed;
    if (first) {
      t0 = {std::chrono::steady_clock::now(), mpc::thread_cpu_seconds()};
      retry_start = start;
    }
    const Ipopt::ApplicationReturnStatus status =
        solve_screened(attempt.terminal.form, attempt.max_iter, attempt.warm_duals, same_structure, result,
                       attempt.cold_barrier);
    counters.terminal_retries += attempt.kind == mpc::SolveAttempt::Kind::terminal_retry;
    counters.full_accel_retries += attempt.kind == mpc::SolveAttempt::Kind::full_accel_retry;
    result.full_accel = attempt.reported_full_accel;
    return status;
  }

  // One solve with the current data, then, while screened-out road rows are hit at the
  // solution, those rows join the NLP and the solve is repeated from its solution.
  // cold_barrier: Ipopt's barrier starts at mpc.cold_start_mu_init (a retry from the
  // rollout, solve_attempts.cpp).
  Ipopt::ApplicationReturnStatus solve_screened(std::string_view form, int max_iter, bool warm_duals,
                                                bool same_structure, MpcStepResult& result, bool cold_barrier) {
    const Ipopt::SmartPtr<Ipopt::TNLP> tnlp(GetRawPtr(nlp));
    Ipopt::ApplicationReturnStatus status = ipopt->solve(tnlp, max_iter, warm_duals, same_structure, cold_barrier);
    last_form = form;
    result.iterations += ipopt->iteration_count();
    for (int repeat = 0; repeat < kMaxScreeningRepeats && mpc::converged(status); ++repeat) {
      if (nlp->activate_violated_road_rows(nlp->solution().x.data(), kScreenedRowMargin) == 0) break;
      nlp->start() = nlp->solution();
      status = ipopt->solve(tnlp, max_iter, true, false);
      result.iterations += ipopt->iteration_count();
      ++counters.screening_repeats;
    }
    return status;
  }

  // The accepted solution becomes the plan; its first input is applied.
  void accept(const mpc::PrimalDual& solution, const TerminalChoice& terminal, const PathState<double>& measured,
              MpcStepResult& result) {
    plan.point = solution;
    plan.form = terminal.form;
    plan.brake_cap = terminal_set->brake_cap(terminal);
    plan.full_accel = result.full_accel;
    plan.age = 0;
    plan.valid = true;
    plan.backup_x.clear();
    result.solved = true;
    result.terminal_network = terminal.network;
    result.terminal_fallback_reason = terminal.network_fallback;
    result.status = result.ipopt_status;
    ++counters.solved;
    const int b = layout.var(0, 0);
    result.input = project_to_admissible({solution.x[b + kDelta], solution.x[b + kA]}, measured.v, car);
    fallback->copy_plan(solution.x, 0, result);
  }

  double brake_decel() const { return config.feasibility_brake_fraction * plan_car.a_comb_max; }

  // The node-wise data (speed limits, lanes) at the s_k of `at` (null: the warm start).
  void fill_solve_data(const PathState<double>& measured, const Input<double>& last_applied, const RoadView& road,
                       const TerminalChoice& terminal, bool full_accel = false, const std::vector<double>* at = nullptr) {
    mpc::SolveData& data = nlp->data();
    data.accel_limit = full_accel ? car.a_comb_max : plan_car.a_comb_max;
    data.x0 = measured;
    data.u_prev = project_to_admissible(last_applied, measured.v, car);
    data.road = &road;
    data.path_limit = path_limit;
    const std::vector<double>& x = at ? *at : nlp->start().x;
    for (int k = 0; k <= N() + 1; ++k) {
      const double s = k == 0 ? measured.s : x[layout.var(k, kS)];
      // Never below what braking at b from v_0 reaches: a limit drop inside the horizon
      // or an overspeed measurement keeps the NLP feasible (and forces braking now).
      data.speed_limit[k] = std::max(road.speed_limit(s), measured.v - brake_decel() * config.ts * k);
      // The terminal set's bound on inner nodes has no such floor, like its bound on
      // x_{N+1}: the nodes before it are free to accelerate, and a floor from v_0 would
      // rise with them step after step (measured: 9 s plans 0.2 m/s above V after 14
      // steps, braking at b from the accelerated v_0). The previous plan met it, and
      // braking harder than the envelope does (up to a_plan) absorbs a small mismatch.
      // Not even at a cold start: a first plan above V there left every later solve
      // infeasible (falsifier, road space at 9 s: 42 of 288 evaluations departed, 92
      // fallback steps from the start in the worst; without the floor that start is
      // refused).
      if (k >= 1 && k <= N())
        data.speed_limit[k] = std::min(data.speed_limit[k], terminal_set->inner_speed_bound(terminal, k, s));
      if (full_accel) data.speed_limit[k] = std::min(data.speed_limit[k], recovery_speed(measured.v, road, s, k));
      data.lanes[k] = road.widths(s);
    }
    data.clear_terminal();
    terminal_set->apply(terminal, data);
  }

  // Speed the car could hold at the margin in the road's curvature at s: beyond it,
  // following the road needs more than the margin's a_max on its own.
  double margin_curve_speed(const RoadView& road, double s) const {
    const double kappa = std::abs(road.curvature(s).kappa);
    return kappa > 0.0 ? std::sqrt(plan_car.a_comb_max / kappa) : std::numeric_limits<double>::infinity();
  }

  // A full-a_max plan must bring the car back inside the margin: above the margin's
  // curve speed, node k's speed falls by at least b_r per second from v_0. Without it
  // the plan postpones its braking to the horizon's end every step and the car holds
  // the full a_max through a long bend (measured on the country road: 145 steps in
  // one bend, each a failed margin solve and a full retry).
  double recovery_speed(double v0, const RoadView& road, double s, int k) const {
    const double b_r = config.recovery_brake_fraction * car.a_comb_max;
    return std::max(margin_curve_speed(road, s), v0 - b_r * config.ts * k);
  }

  void reset() {
    plan = mpc::Plan{};
    terminal_set->reset();
    counters = MpcCounters{};
  }
};

MpcController::MpcController(const MpcConfig& config, const VehicleParams& car)
    : impl_(std::make_unique<Impl>(config, car, nullptr)) {}

MpcController::MpcController(const MpcConfig& config, const VehicleParams& car,
                             std::shared_ptr<const SmoothTerminalFunction> network)
    : impl_(std::make_unique<Impl>(config, car, std::move(network))) {}

MpcController::~MpcController() = default;
MpcController::MpcController(MpcController&&) noexcept = default;
MpcController& MpcController::operator=(MpcController&&) noexcept = default;

MpcStepResult MpcController::step(const PathState<double>& measured, const Input<double>& last_applied,
                                  const RoadView& road) {
  return impl_->step(measured, last_applied, road);
}

void MpcController::reset() { impl_->reset(); }
void MpcController::set_obstacles(std::vector<double> obstacles_s) { impl_->obstacles_s = std::move(obstacles_s); }
void MpcController::set_path_limit(const mpc::PathLimit& limit) { impl_->path_limit = limit; }
void MpcController::set_fault_injection(const FaultInjection& fault) { impl_->fault = fault; }
const MpcCounters& MpcController::counters() const { return impl_->counters; }
const MpcConfig& MpcController::config() const { return impl_->config; }
int MpcController::horizon_steps() const { return impl_->N(); }

}  // namespace advroad
