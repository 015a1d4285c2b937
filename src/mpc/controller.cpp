#include "mpc/controller.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpUtils.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <malloc.h>

#include "model/error.hpp"
#include "mpc/adaptive_kmax.hpp"
#include "mpc/ipopt_interposition.hpp"
#include "mpc/admissible.hpp"
#include "mpc/nlp.hpp"
#include "mpc/nndk_terminal.hpp"
#include "safeset/discriminating_domain.hpp"

namespace advroad {

using mpc::kA;
using mpc::kD;
using mpc::kDelta;
using mpc::kMu;
using mpc::kS;
using mpc::kV;
using mpc::OcpLayout;
using mpc::TerminalMode;

std::string fallback_name(Fallback fallback) {
  switch (fallback) {
    case Fallback::none: return "none";
    case Fallback::shifted_plan: return "shifted-plan";
    case Fallback::failsafe: return "failsafe";
  }
  return "?";
}

namespace {

std::string status_name(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}

void apply_option(Ipopt::IpoptApplication& app, const std::string& name, const std::string& value) {
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = app.RegOptions()->GetOption(name);
  bool ok = Ipopt::IsValid(option);
  if (ok) {
    switch (option->Type()) {
      case Ipopt::OT_Number: ok = app.Options()->SetNumericValue(name, std::stod(value)); break;
      case Ipopt::OT_Integer: ok = app.Options()->SetIntegerValue(name, std::stoi(value)); break;
      default: ok = app.Options()->SetStringValue(name, value); break;
    }
  }
  if (!ok) throw InputError("Ipopt option '" + name + "' = '" + value + "' was rejected");
}

// MUMPS allocates and frees its factorisation workspace at every factorisation; glibc
// returns the top of the heap to the system in between, so every factorisation
// page-faults its workspace in again. Keeping a pad at the top of the heap removes that
// (measured N = 280: 54,600 -> 1,900 page faults per 100 solves, about 20 % less CPU).
// mallopt is process-wide, hence a configuration switch.
void tune_malloc(int top_pad_mb) {
  static const bool done = [&] { return mallopt(M_TOP_PAD, top_pad_mb * 1024 * 1024) == 1; }();
  (void)done;
}

// One RK4 step of the full curvilinear model, curvature looked up at each stage.
PathState<double> rk4_path_step(const PathState<double>& x, const Input<double>& u, const RoadView& road,
                                double wheelbase, double ts) {
  auto rate = [&](const PathState<double>& y) { return path_rate(y, u, road.curvature(y.s).kappa, wheelbase); };
  auto add = [](const PathState<double>& y, const PathState<double>& r, double h) {
    return PathState<double>{y.s + h * r.s, y.d + h * r.d, y.mu + h * r.mu, y.v + h * r.v};
  };
  const PathState<double> k1 = rate(x);
  const PathState<double> k2 = rate(add(x, k1, ts / 2));
  const PathState<double> k3 = rate(add(x, k2, ts / 2));
  const PathState<double> k4 = rate(add(x, k3, ts));
  PathState<double> next{x.s + ts / 6 * (k1.s + 2 * k2.s + 2 * k3.s + k4.s),
                         x.d + ts / 6 * (k1.d + 2 * k2.d + 2 * k3.d + k4.d),
                         x.mu + ts / 6 * (k1.mu + 2 * k2.mu + 2 * k3.mu + k4.mu),
                         x.v + ts / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v)};
  next.v = std::max(0.0, next.v);  // the fail-safe brakes to a standstill, not backwards
  return next;
}

}  // namespace

// The last accepted solution, kept as a warm start and as the shifted-plan fallback.
struct Plan {
  mpc::PrimalDual point;
  TerminalMode mode = TerminalMode::none;
  int age = 0;  // steps since it was computed
  bool valid = false;
  bool full_accel = false;  // solved with the full a_max (the planning margin's retry)
};

// After a solve that needed the full a_max, the next step tries the margin again
// from that solution without its duals (the solution violates the margin's U(v): with
// its duals a margin solve crawls to the iteration limit) and at most
// kMarginTryIterations iterations, then the full a_max. Skipping margin tries for a
// fixed number of steps instead (measured on the mixed-bends road, tests/nndk: 20)
// lets the car into a bend on full-a_max plans and off the road.
constexpr int kMarginTryIterations = 15;

// Road screening (see PathFollowingNlp::screen_road_rows): a screened-out node must
// keep this margin [m] to the lane edge at the solution, else its rows are added and
// the solve repeated, at most kMaxScreeningRepeats times.
constexpr double kScreenedRowMargin = 0.01;
constexpr int kMaxScreeningRepeats = 3;

struct MpcController::Impl {
  // The terminal set of one solve.
  struct TerminalChoice {
    TerminalMode mode = TerminalMode::none;
    double kmax = 0.0, kmax_ahead = 0.0, kmax_used = 0.0, v_bar = 0.0;
    bool capped = false;  // kmax or v_bar relaxed to what the horizon can reach
  };

  MpcConfig config;
  VehicleParams car;
  // The car with a_comb_max at planning_accel_fraction: what the NLP plans with.
  VehicleParams plan_car;
  OcpLayout layout;
  Ipopt::SmartPtr<mpc::PathFollowingNlp> nlp;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  KmaxFilter kmax_filter;
  Plan plan;
  mpc::PrimalDual retry_start;  // the warm start, kept for the retries of a failed solve
  MpcCounters counters;
  FaultInjection fault;
  int configured_max_iter = 3000;
  int iteration_cap = 0;       // > 0: max_iter of the next solves (a margin try)
  bool optimized_once = false;
  TerminalMode last_mode = TerminalMode::none;

  Impl(const MpcConfig& c, const VehicleParams& v, std::shared_ptr<const SmoothTerminalFunction> network)
      : config(c), car(v), plan_car(v), kmax_filter(c.adaptive_kmax) {
    validate(config, "mpc configuration");
    validate(car, "vehicle");
    plan_car.a_comb_max = car.a_comb_max * config.planning_accel_fraction;
    if (config.terminal == TerminalVariant::nndk_adaptive && !network) {
      if (config.nndk.network_file.empty())
        throw InputError("terminal nndk-adaptive: no network file given (set mpc.nndk.network_file)");
      network = load_nndk_terminal(config.nndk.network_file);  // InputError naming the file
    }
    const int N = config.horizon_steps();
    nlp = new mpc::PathFollowingNlp(N, config.ts, config.terminal, car, config.weights, std::move(network));
    layout = nlp->layout();
    if (config.malloc_top_pad_mb > 0) tune_malloc(config.malloc_top_pad_mb);
    make_application();
  }

  void make_application() {
    app = IpoptApplicationFactory();
    for (const auto& [name, value] : config.ipopt_options) {
      apply_option(*app, name, value);
      if (name == "max_iter") configured_max_iter = std::stoi(value);
    }
    mpc::apply_linear_solver(*app, config.linear_solver);  // mumps, with a warning, if ldlt is not bound
    if (app->Initialize() != Ipopt::Solve_Succeeded) throw InputError("Ipopt could not be initialised");
    optimized_once = false;
  }

  int N() const { return layout.N; }

  // --- warm start -------------------------------------------------------------

  // dst = src shifted by `shift` nodes; nodes past the end repeat the last one. For
  // bound multipliers (`multipliers`), the terminal node's are specific to the terminal
  // set and stay there; inner nodes repeat the last inner node instead.
  void shift_nodes(const std::vector<double>& src, std::vector<double>& dst, int shift, bool multipliers) const {
    for (int k = 0; k <= N() + 1; ++k) {
      const int vars = k == N() + 1 ? 4 : OcpLayout::kNodeVars;
      for (int i = 0; i < vars; ++i) {
        const int last = (i < 4 && (!multipliers || k == N() + 1)) ? N() + 1 : N();
        const int from = std::min(k + shift, last);
        dst[layout.var(k, i)] = src[layout.var(from, i)];
      }
    }
  }

  // Constraint multipliers shifted by `shift` stages; the last stage repeats.
  // (Correcting the costates for the changed time to go was tried and cost iterations.)
  void shift_rows(const std::vector<double>& src, std::vector<double>& dst, int shift) const {
    for (int k = 0; k <= N(); ++k) {
      const int from = std::min(k + shift, N());
      std::copy_n(src.begin() + layout.stage_row(from), OcpLayout::kStageRows, dst.begin() + layout.stage_row(k));
    }
    std::copy(src.begin() + layout.terminal_row(), src.end(), dst.begin() + layout.terminal_row());
  }

  // The previous plan shifted by its age + 1. The stages that fall off the end repeat
  // the last acceleration (the optimum usually continues the same way) with
  // mu-preserving steady-state steering, integrated so that the tail is dynamically
  // consistent; the acceleration is trimmed so that v stays within the speed limit
  // and the terminal set's speed bound.
  void warm_start_from_plan(mpc::PrimalDual& start, bool with_duals, const RoadView& road,
                            const TerminalChoice& terminal) const {
    const int shift = plan.age + 1;
    shift_nodes(plan.point.x, start.x, shift, false);
    for (int k = std::max(1, N() + 2 - shift); k <= N() + 1; ++k) {
      const int prev = layout.var(k - 1, 0);
      const PathState<double> x{start.x[prev + kS], start.x[prev + kD], start.x[prev + kMu], start.x[prev + kV]};
      double v_high = road.speed_limit(x.s);
      if (k == N() + 1) v_high = std::min(v_high, terminal_speed_bound(terminal, x.d, road.widths(x.s)));
      const double a = std::clamp(start.x[prev + kA], -x.v / config.ts, (v_high - x.v) / config.ts);
      const Input<double> u = project_to_admissible(
          {steady_state_policy(x.d, road.curvature(x.s).kappa, car).delta, a}, x.v, car);
      start.x[prev + kDelta] = u.delta;
      start.x[prev + kA] = u.a;
      const PathState<double> next = rk4_path_step(x, u, road, car.wheelbase, config.ts);
      const int b = layout.var(k, 0);
      start.x[b + kS] = next.s;
      start.x[b + kD] = next.d;
      start.x[b + kMu] = next.mu;
      start.x[b + kV] = next.v;
    }
    start.has_duals = with_duals && plan.point.has_duals;
    if (start.has_duals) {
      shift_nodes(plan.point.z_lower, start.z_lower, shift, true);
      shift_nodes(plan.point.z_upper, start.z_upper, shift, true);
      shift_rows(plan.point.lambda, start.lambda, shift);
    }
  }

  // Where to insert one steady stage into the previous plan (see warm_start_inserting):
  // right before the plan's final braking phase (the longest run of stages at its end
  // with a < 0), which the terminal speed bound shapes and which therefore follows the
  // end of the horizon; at the end (N+1) when the plan does not end braking. Earlier
  // parts follow the road (bends, limits) and keep their place along s.
  int insertion_node() const {
    const std::vector<double>& x = plan.point.x;
    if (config.horizon_s > config.warm_start_insertion_max_horizon_s) return N() + 1;
    constexpr double kBraking = -0.05;  // [m/s^2]
    int m = N() + 1;
    while (m - 1 >= 1 && x[layout.var(m - 1, kA)] < kBraking) --m;
    return m;
  }

  // Warm start one step after a solve. Dropping the first stage of the previous plan
  // (time shift) is right where the car executes the plan; but a final braking phase
  // down to the terminal speed bound follows the end of the horizon (the plan keeps
  // postponing it while cruising), so appending the missing stage at the end misplaces
  // that whole tail by one step. Instead one steady stage (steady-state steering,
  // a = 0) is inserted before it, and the rest of the plan moves along s by its length;
  // without such a phase it is the usual stage appended at the end. Iterations per warm
  // solve on the benchmark road, N = 40: 3.8 appended, 3.2 inserted.
  void warm_start_inserting(mpc::PrimalDual& start, const RoadView& road, const TerminalChoice& terminal) const {
    const int m = insertion_node();
    const mpc::PrimalDual& old = plan.point;
    const int last = N() + 1;
    // New node j takes the state of old node j+1 before the insertion, of old node j after.
    auto state_source = [&](int j) { return j <= m - 1 ? j + 1 : j; };
    // New stage j takes the input/rows of old stage j+1 before the inserted stage m-1,
    // of old stage j after it; the inserted stage copies its old neighbour.
    auto stage_source = [&](int j) { return j <= m - 2 ? j + 1 : (j == m - 1 ? std::min(m, N()) : j); };

    const int om = layout.var(m, 0);
    const PathState<double> xm{old.x[om + kS], old.x[om + kD], old.x[om + kMu], old.x[om + kV]};
    double a_ins = 0.0;
    if (m == last) {  // appended at the end: continue the last acceleration within the bounds
      double v_high = std::min(road.speed_limit(xm.s), terminal_speed_bound(terminal, xm.d, road.widths(xm.s)));
      a_ins = std::clamp(old.x[layout.var(N(), kA)], -xm.v / config.ts, (v_high - xm.v) / config.ts);
    }
    const Input<double> u_ins =
        project_to_admissible({steady_state_policy(xm.d, road.curvature(xm.s).kappa, car).delta, a_ins}, xm.v, car);
    const PathState<double> xm_next = rk4_path_step(xm, u_ins, road, car.wheelbase, config.ts);
    const double ds = xm_next.s - xm.s;

    for (int j = 0; j <= last; ++j) {
      const int b = layout.var(j, 0);
      if (j == m) {
        start.x[b + kS] = xm_next.s;
        start.x[b + kD] = xm_next.d;
        start.x[b + kMu] = xm_next.mu;
        start.x[b + kV] = xm_next.v;
      } else {
        const int src = layout.var(state_source(j), 0);
        for (int i = 0; i < 4; ++i) start.x[b + i] = old.x[src + i];
        if (j > m) start.x[b + kS] += ds;
      }
      if (j <= N()) {
        if (j == m - 1) {
          start.x[b + kDelta] = u_ins.delta;
          start.x[b + kA] = u_ins.a;
        } else {
          const int src = layout.var(stage_source(j), 0);
          start.x[b + kDelta] = old.x[src + kDelta];
          start.x[b + kA] = old.x[src + kA];
        }
      }
    }
    start.has_duals = old.has_duals;
    if (!start.has_duals) return;
    for (int j = 0; j <= last; ++j) {
      const int b = layout.var(j, 0);
      // The terminal node's bound multipliers belong to the terminal set: an inner node
      // never takes them.
      const int src_state = j <= N() ? std::min(state_source(j), N()) : last;
      for (int i = 0; i < 4; ++i) {
        start.z_lower[b + i] = old.z_lower[layout.var(src_state, i)];
        start.z_upper[b + i] = old.z_upper[layout.var(src_state, i)];
      }
      if (j <= N()) {
        const int src = layout.var(stage_source(j), 0);
        for (int i : {kDelta, kA}) {
          start.z_lower[b + i] = old.z_lower[src + i];
          start.z_upper[b + i] = old.z_upper[src + i];
        }
        std::copy_n(old.lambda.begin() + layout.stage_row(stage_source(j)), OcpLayout::kStageRows,
                    start.lambda.begin() + layout.stage_row(j));
      }
    }
    std::copy(old.lambda.begin() + layout.terminal_row(), old.lambda.end(),
              start.lambda.begin() + layout.terminal_row());
  }

  void set_initial_state(mpc::PrimalDual& point, const PathState<double>& measured) const {
    const int b = layout.var(0, 0);
    point.x[b + kS] = measured.s;
    point.x[b + kD] = measured.d;
    point.x[b + kMu] = measured.mu;
    point.x[b + kV] = measured.v;
  }

  // No plan: roll the model out with steady-state steering at constant speed.
  void cold_start(mpc::PrimalDual& start, const PathState<double>& measured, const RoadView& road) const {
    PathState<double> x = measured;
    x.v = std::max(0.0, std::min(x.v, road.speed_limit(x.s)));
    for (int k = 0; k <= N() + 1; ++k) {
      const int b = layout.var(k, 0);
      start.x[b + kS] = x.s;
      start.x[b + kD] = x.d;
      start.x[b + kMu] = x.mu;
      start.x[b + kV] = x.v;
      if (k > N()) break;
      const Input<double> u =
          project_to_admissible(steady_state_policy(x.d, road.curvature(x.s).kappa, car), x.v, car);
      start.x[b + kDelta] = u.delta;
      start.x[b + kA] = 0.0;
      x = rk4_path_step(x, {u.delta, 0.0}, road, car.wheelbase, config.ts);
    }
    start.has_duals = false;
  }

  // --- terminal set -----------------------------------------------------------

  TerminalChoice choose_terminal(const PathState<double>& measured, const RoadView& road) {
    TerminalChoice c;
    c.v_bar = car.v_cap;
    const TerminalVariant variant = config.terminal;
    if (variant == TerminalVariant::none) return c;
    if (variant == TerminalVariant::zero_velocity) {
      c.mode = TerminalMode::zero_velocity;
      return c;
    }
    // Algorithm 1's window, from the previous solution's terminal state.
    LookaheadWindow window;
    if (plan.valid) {
      const int t = layout.var(N() + 1, 0);
      window = kmax_lookahead(plan.point.x[t + kS], plan.point.x[t + kV], plan_car.a_comb_max,
                              config.adaptive_kmax.stop_distance_factor);
    } else {
      window = kmax_lookahead_cold(measured.s, measured.v, config.horizon_s, plan_car.a_comb_max, car.v_cap,
                                   config.adaptive_kmax.stop_distance_factor);
    }
    if (variant == TerminalVariant::dd_fixed) {
      c.kmax_ahead = c.kmax_used = road.max_abs_curvature(0.0, road.length());
    } else {
      c.kmax_ahead = road.max_abs_curvature(window.begin, window.end);
      c.kmax_used = kmax_filter.update(c.kmax_ahead);
    }
    if (config.terminal_speed_from_limits)
      c.v_bar = std::min(car.v_cap, min_speed_limit(road, window, config.speed_limit_sample_step));
    relax_terminal_speed(c, measured.v);
    c.mode = TerminalMode::discriminating_domain;
    c.kmax = c.kmax_used;
    if (variant == TerminalVariant::nndk_adaptive && c.kmax_used <= config.nndk.kmax_max && !c.capped) {
      // Raising kmax to the network's range is conservative; above it, Z_DD. A relaxed
      // terminal set (see relax_terminal_speed) is always Z_DD: the relaxation is a
      // Z_DD speed bound.
      c.mode = TerminalMode::network;
      c.kmax = std::max(c.kmax_used, config.nndk.kmax_min);
    }
    return c;
  }

  double brake_decel() const { return config.feasibility_brake_fraction * plan_car.a_comb_max; }

  // Reachability. The terminal speed bound V_T = min(v_bar, sqrt(a_max / kmax)) may
  // drop faster than the car can follow: a bend or a lower limit enters the look-ahead
  // window at speed (one-sided kmax rises at once). Below what the previous plan, shifted
  // and braked at b in its new last stage, reaches, the NLP may be infeasible and
  // control would pass to the fallback, which keeps driving the old plan. So the
  // terminal bound falls by at most b ts per step (b = feasibility_brake_fraction *
  // a_max): max(V_T, v_T,prev - b ts). The plan cannot postpone the braking: its
  // terminal speed must fall every step. Without a plan: v_0 - b T. kmax_used / v_bar
  // report the relaxed set.
  void relax_terminal_speed(TerminalChoice& c, double v0) const {
    const double reachable =
        plan.valid ? plan.point.x[layout.var(N() + 1, kV)] - brake_decel() * config.ts * (plan.age + 1)
                   : v0 - brake_decel() * config.horizon_s;
    const double true_bound =
        c.kmax_used > 0.0 ? std::min(c.v_bar, std::sqrt(plan_car.a_comb_max / c.kmax_used)) : c.v_bar;
    if (reachable <= 0.0 || true_bound >= reachable) return;
    c.capped = true;
    c.v_bar = std::max(c.v_bar, reachable);
    if (c.kmax_used * reachable * reachable > plan_car.a_comb_max)
      c.kmax_used = plan_car.a_comb_max / (reachable * reachable);
  }

  // Upper speed bound the terminal set puts on x_{N+1} (infinite if none).
  double terminal_speed_bound(const TerminalChoice& terminal, double d, const LaneWidths& lane) const {
    switch (terminal.mode) {
      case TerminalMode::zero_velocity: return 0.0;
      case TerminalMode::discriminating_domain:
        return DiscriminatingDomain{plan_car, lane, terminal.kmax, terminal.v_bar}.speed_bound(d);
      default: return std::numeric_limits<double>::infinity();
    }
  }

  // --- solve ------------------------------------------------------------------

  void fill_solve_data(const PathState<double>& measured, const Input<double>& last_applied, const RoadView& road,
                       const TerminalChoice& terminal, bool full_accel = false) {
    mpc::SolveData& data = nlp->data();
    data.accel_limit = full_accel ? car.a_comb_max : plan_car.a_comb_max;
    data.x0 = measured;
    data.u_prev = project_to_admissible(last_applied, measured.v, car);
    data.road = &road;
    data.terminal_mode = terminal.mode;
    data.kmax = terminal.kmax;
    data.v_bar = terminal.v_bar;
    data.nn_cutoff = config.nndk.cutoff;
    const std::vector<double>& x = nlp->start().x;
    for (int k = 0; k <= N() + 1; ++k) {
      const double s = k == 0 ? measured.s : x[layout.var(k, kS)];
      // Never below what braking at b from v_0 reaches: a limit drop inside the horizon
      // or an overspeed measurement keeps the NLP feasible (and forces braking now).
      data.speed_limit[k] = std::max(road.speed_limit(s), measured.v - brake_decel() * config.ts * k);
      if (full_accel) data.speed_limit[k] = std::min(data.speed_limit[k], recovery_speed(measured.v, road, s, k));
      data.lanes[k] = road.widths(s);
    }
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

  Ipopt::ApplicationReturnStatus solve(bool injected_failure, bool warm_duals, bool same_structure) {
    Ipopt::OptionsList& options = *app->Options();
    options.SetIntegerValue("max_iter", injected_failure ? fault.max_iter
                                        : iteration_cap > 0 ? std::min(iteration_cap, configured_max_iter)
                                                            : configured_max_iter);
    options.SetStringValue("warm_start_init_point", warm_duals ? "yes" : "no");
    // Ipopt reports most failures by status, but some (e.g. INVALID_WARMSTART) escape
    // as exceptions: every one of them is a failed solve, never a crash.
    try {
      if (!optimized_once) {
        optimized_once = true;
        return app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
      }
      // Same fixed variables and sizes: Ipopt reuses its structure (the linear solver
      // still redoes its analysis: Ipopt 3.11 resets it on every re-initialisation).
      options.SetStringValue("warm_start_same_structure", same_structure ? "yes" : "no");
      return app->ReOptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    } catch (...) {
      make_application();  // its state is unknown: start afresh next time
      return Ipopt::Unrecoverable_Exception;
    }
  }

  // One solve with the current data, then, while screened-out road rows are hit at the
  // solution, those rows join the NLP and the solve is repeated from its solution.
  Ipopt::ApplicationReturnStatus solve_screened(TerminalMode mode, bool injected, bool warm_duals,
                                                bool same_structure, MpcStepResult& result) {
    Ipopt::ApplicationReturnStatus status = solve(injected, warm_duals, same_structure);
    last_mode = mode;
    result.iterations += iteration_count();
    for (int repeat = 0; repeat < kMaxScreeningRepeats && converged(status); ++repeat) {
      if (nlp->activate_violated_road_rows(nlp->solution().x.data(), kScreenedRowMargin) == 0) break;
      nlp->start() = nlp->solution();
      status = solve(injected, true, false);
      result.iterations += iteration_count();
      ++counters.screening_repeats;
    }
    return status;
  }

  static bool converged(Ipopt::ApplicationReturnStatus status) {
    return status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  }

  int iteration_count() { return Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0; }

  void copy_plan(const std::vector<double>& x, int first_node, MpcStepResult& result) const {
    for (int k = first_node; k <= N() + 1; ++k) {
      const int b = layout.var(k, 0);
      result.plan_states.push_back({x[b + kS], x[b + kD], x[b + kMu], x[b + kV]});
      if (k <= N()) result.plan_inputs.push_back({x[b + kDelta], x[b + kA]});
    }
  }

  // Extends the predicted plan to N+2 states and N+1 inputs with the fail-safe policy.
  void extend_with_failsafe(MpcStepResult& result, const RoadView& road) const {
    if (result.plan_states.empty()) return;
    while (static_cast<int>(result.plan_inputs.size()) < N() + 1) {
      const PathState<double> x = result.plan_states.back();
      const Input<double> u = failsafe_input(x, road, car, config.ts);
      result.plan_inputs.push_back(u);
      result.plan_states.push_back(rk4_path_step(x, u, road, car.wheelbase, config.ts));
    }
    result.plan_states.resize(N() + 2);
  }

  MpcStepResult step(const PathState<double>& measured, const Input<double>& last_applied, const RoadView& road) {
    const int step_index = counters.steps++;
    MpcStepResult result;

    // Algorithm 1 looks at the previous solution only, so the terminal set is known
    // before the warm start is built.
    const TerminalChoice terminal = choose_terminal(measured, road);
    mpc::PrimalDual& start = nlp->start();
    if (plan.valid && plan.age == 0)
      warm_start_inserting(start, road, terminal);
    else if (plan.valid)
      warm_start_from_plan(start, true, road, terminal);
    else
      cold_start(start, measured, road);
    set_initial_state(start, measured);

    result.kmax_ahead = terminal.kmax_ahead;
    result.kmax_used = terminal.kmax_used;
    result.v_bar = terminal.v_bar;
    result.terminal_relaxed = terminal.capped;
    const bool after_full = plan.valid && plan.full_accel;
    // After a full-a_max step, no margin try while the car is too fast for the margin
    // in the curvature where it is: that try fails (15 iterations each). Measured on
    // the country road, with the recovery bounds: without this 5 fallback steps.
    const bool try_margin = !after_full || measured.v <= margin_curve_speed(road, measured.s);
    fill_solve_data(measured, last_applied, road, terminal, !try_margin);

    // A change of terminal mode changes which variables are fixed (mu_{N+1} = 0 in
    // Z_DD), a change of the screened road rows the rows: then Ipopt must rebuild its
    // structure. Duals do not carry over a mode change.
    const bool rows_changed = nlp->screen_road_rows(start.x.data(), config.road_screening_margin);
    const bool same_structure = terminal.mode == last_mode && !rows_changed;
    const bool warm_duals = start.has_duals && plan.valid && plan.mode == terminal.mode && !(after_full && try_margin);
    const bool injected = step_index >= fault.first_step && step_index <= fault.last_step;
    const auto t0 = std::chrono::steady_clock::now();
    retry_start = start;
    TerminalMode solved_mode = terminal.mode;
    iteration_cap = after_full && try_margin ? kMarginTryIterations : 0;
    Ipopt::ApplicationReturnStatus status = solve_screened(terminal.mode, injected, warm_duals, same_structure, result);
    iteration_cap = 0;
    result.full_accel = !try_margin;
    if (!converged(status) && terminal.mode == TerminalMode::network && !injected) {
      // The network's set may be out of reach where Z_DD is not (it is no discriminating
      // domain for this lane, or the kmax rose): the same step again with Z_DD.
      TerminalChoice zdd = terminal;
      zdd.mode = TerminalMode::discriminating_domain;
      zdd.kmax = zdd.kmax_used;
      start = retry_start;
      fill_solve_data(measured, last_applied, road, zdd);
      nlp->screen_road_rows(start.x.data(), config.road_screening_margin);
      status = solve_screened(zdd.mode, false, false, false, result);
      solved_mode = zdd.mode;
      ++counters.terminal_retries;
    }
    if (!converged(status) && !injected && try_margin) {
      // The plan rode the margin's boundary and the plant's state left it: once more
      // from the same warm start (primal only) with the full a_max, still inside U(v).
      TerminalChoice full = terminal;
      full.mode = solved_mode;
      if (full.mode == TerminalMode::discriminating_domain) full.kmax = full.kmax_used;
      start = retry_start;
      start.has_duals = false;
      fill_solve_data(measured, last_applied, road, full, true);
      nlp->screen_road_rows(start.x.data(), config.road_screening_margin);
      status = solve_screened(full.mode, false, false, false, result);
      ++counters.full_accel_retries;
      result.full_accel = true;
    }
    result.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.ipopt_status = status_name(status);
    counters.iterations += result.iterations;

    const mpc::PrimalDual& solution = nlp->solution();
    if (converged(status) && nlp->max_violation() <= config.feasibility_tol) {
      plan.point = solution;
      plan.mode = solved_mode;
      plan.full_accel = result.full_accel;
      plan.age = 0;
      plan.valid = true;
      result.solved = true;
      result.terminal_network = solved_mode == TerminalMode::network;
      result.status = result.ipopt_status;
      ++counters.solved;
      const int b = layout.var(0, 0);
      result.input = project_to_admissible({solution.x[b + kDelta], solution.x[b + kA]}, measured.v, car);
      copy_plan(solution.x, 0, result);
      return result;
    }

    result.status = "fallback";
    if (plan.valid && plan.age + 1 <= N() && plan_still_describes(measured, plan.age + 1)) {
      ++plan.age;
      ++counters.shifted_plan;
      result.fallback = Fallback::shifted_plan;
      const int b = layout.var(plan.age, 0);
      result.input = project_to_admissible({plan.point.x[b + kDelta], plan.point.x[b + kA]}, measured.v, car);
      copy_plan(plan.point.x, plan.age, result);
      result.plan_states.front() = measured;
      result.plan_inputs.front() = result.input;
    } else {
      plan.valid = false;
      ++counters.failsafe;
      result.fallback = Fallback::failsafe;
      result.input = failsafe_input(measured, road, car, config.ts);
      result.plan_states.push_back(measured);
    }
    extend_with_failsafe(result, road);
    return result;
  }

  // The shifted plan's inputs are driven without feedback: over many steps the plant
  // drifts from the plan's states (the model has no slip), and the plan's safety is
  // the model's. Measured, country road at the 14 s horizon with decay_quantum 0.2:
  // 190 shifted-plan steps in a row, d drifting from 0.22 to 0.58 m, a road departure.
  bool plan_still_describes(const PathState<double>& measured, int node) const {
    const double tolerance = config.shifted_plan_max_deviation;
    return tolerance <= 0.0 || std::abs(measured.d - plan.point.x[layout.var(node, kD)]) <= tolerance;
  }

  void reset() {
    plan = Plan{};
    kmax_filter.reset();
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
void MpcController::set_fault_injection(const FaultInjection& fault) { impl_->fault = fault; }
const MpcCounters& MpcController::counters() const { return impl_->counters; }
const MpcConfig& MpcController::config() const { return impl_->config; }
int MpcController::horizon_steps() const { return impl_->N(); }

}  // namespace advroad
