#include "mpc/warm_start.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mpc/admissible.hpp"
#include "safeset/discriminating_domain.hpp"  // steady_state_policy

namespace advroad::mpc {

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


// dst = src shifted by `shift` nodes; nodes past the end repeat the last one. For
// bound multipliers (`multipliers`), the terminal node's are specific to the terminal
// set and stay there; inner nodes repeat the last inner node instead.
void WarmStart::shift_nodes(const std::vector<double>& src, std::vector<double>& dst, int shift, bool multipliers) const {
  for (int k = 0; k <= N() + 1; ++k) {
    const int vars = k == N() + 1 ? 4 : OcpLayout::kNodeVars;
    for (int i = 0; i < vars; ++i) {
      const int last = (i < 4 && (!multipliers || k == N() + 1)) ? N() + 1 : N();
      const int from = std::min(k + shift, last);
      dst[layout_.var(k, i)] = src[layout_.var(from, i)];
    }
  }
}

// Constraint multipliers shifted by `shift` stages; the last stage repeats.
// (Correcting the costates for the changed time to go was tried and cost iterations.)
void WarmStart::shift_rows(const std::vector<double>& src, std::vector<double>& dst, int shift) const {
  for (int k = 0; k <= N(); ++k) {
    const int from = std::min(k + shift, N());
    std::copy_n(src.begin() + layout_.stage_row(from), layout_.stage_rows, dst.begin() + layout_.stage_row(k));
  }
  std::copy(src.begin() + layout_.terminal_row(), src.end(), dst.begin() + layout_.terminal_row());
}

// The previous plan shifted by its age + 1. The stages that fall off the end repeat
// the last acceleration (the optimum usually continues the same way) with
// mu-preserving steady-state steering, integrated so that the tail is dynamically
// consistent; the acceleration is trimmed so that v stays within the speed limit
// and the terminal set's speed bound.
void WarmStart::from_plan(PrimalDual& start, const Plan& plan, bool with_duals, const RoadView& road,
                        const TerminalSet& terminal_set, const TerminalChoice& terminal) const {
  const int shift = plan.age + 1;
  shift_nodes(plan.point.x, start.x, shift, false);
  for (int k = std::max(1, N() + 2 - shift); k <= N() + 1; ++k) {
    const int prev = layout_.var(k - 1, 0);
    const PathState<double> x{start.x[prev + kS], start.x[prev + kD], start.x[prev + kMu], start.x[prev + kV]};
    double v_high = road.speed_limit(x.s);
    if (k == N() + 1) v_high = std::min(v_high, terminal_set.speed_bound_at(terminal, x.s, x.d, road.widths(x.s)));
    else v_high = std::min(v_high, terminal_set.inner_speed_bound(terminal, k, x.s));
    const double a = std::clamp(start.x[prev + kA], -x.v / config_.ts, (v_high - x.v) / config_.ts);
    const Input<double> u = project_to_admissible(
        {steady_state_policy(x.d, road.curvature(x.s).kappa, car_).delta, a}, x.v, car_);
    start.x[prev + kDelta] = u.delta;
    start.x[prev + kA] = u.a;
    const PathState<double> next = rk4_path_step(x, u, road, car_.wheelbase, config_.ts);
    const int b = layout_.var(k, 0);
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
int WarmStart::insertion_node(const Plan& plan) const {
  const std::vector<double>& x = plan.point.x;
  if (config_.horizon_s > config_.warm_start_insertion_max_horizon_s) return N() + 1;
  constexpr double kBraking = -0.05;  // [m/s^2]
  int m = N() + 1;
  while (m - 1 >= 1 && x[layout_.var(m - 1, kA)] < kBraking) --m;
  return m;
}

// Warm start one step after a solve. Dropping the first stage of the previous plan
// (time shift) is right where the car_ executes the plan; but a final braking phase
// down to the terminal speed bound follows the end of the horizon (the plan keeps
// postponing it while cruising), so appending the missing stage at the end misplaces
// that whole tail by one step. Instead one steady stage (steady-state steering,
// a = 0) is inserted before it, and the rest of the plan moves along s by its length;
// without such a phase it is the usual stage appended at the end. Iterations per warm
// solve on the benchmark road, N = 40: 3.8 appended, 3.2 inserted.
void WarmStart::inserting(PrimalDual& start, const Plan& plan, const RoadView& road, const TerminalSet& terminal_set,
                        const TerminalChoice& terminal) const {
  const int m = insertion_node(plan);
  const PrimalDual& old = plan.point;
  const int last = N() + 1;
  // New node j takes the state of old node j+1 before the insertion, of old node j after.
  auto state_source = [&](int j) { return j <= m - 1 ? j + 1 : j; };
  // New stage j takes the input/rows of old stage j+1 before the inserted stage m-1,
  // of old stage j after it; the inserted stage copies its old neighbour.
  auto stage_source = [&](int j) { return j <= m - 2 ? j + 1 : (j == m - 1 ? std::min(m, N()) : j); };

  const int om = layout_.var(m, 0);
  const PathState<double> xm{old.x[om + kS], old.x[om + kD], old.x[om + kMu], old.x[om + kV]};
  double a_ins = 0.0;
  if (m == last) {  // appended at the end: continue the last acceleration within the bounds
    double v_high =
        std::min(road.speed_limit(xm.s), terminal_set.speed_bound_at(terminal, xm.s, xm.d, road.widths(xm.s)));
    a_ins = std::clamp(old.x[layout_.var(N(), kA)], -xm.v / config_.ts, (v_high - xm.v) / config_.ts);
  }
  const Input<double> u_ins =
      project_to_admissible({steady_state_policy(xm.d, road.curvature(xm.s).kappa, car_).delta, a_ins}, xm.v, car_);
  const PathState<double> xm_next = rk4_path_step(xm, u_ins, road, car_.wheelbase, config_.ts);
  const double ds = xm_next.s - xm.s;

  for (int j = 0; j <= last; ++j) {
    const int b = layout_.var(j, 0);
    if (j == m) {
      start.x[b + kS] = xm_next.s;
      start.x[b + kD] = xm_next.d;
      start.x[b + kMu] = xm_next.mu;
      start.x[b + kV] = xm_next.v;
    } else {
      const int src = layout_.var(state_source(j), 0);
      for (int i = 0; i < 4; ++i) start.x[b + i] = old.x[src + i];
      if (j > m) start.x[b + kS] += ds;
    }
    if (j <= N()) {
      if (j == m - 1) {
        start.x[b + kDelta] = u_ins.delta;
        start.x[b + kA] = u_ins.a;
      } else {
        const int src = layout_.var(stage_source(j), 0);
        start.x[b + kDelta] = old.x[src + kDelta];
        start.x[b + kA] = old.x[src + kA];
      }
    }
  }
  start.has_duals = old.has_duals;
  if (!start.has_duals) return;
  for (int j = 0; j <= last; ++j) {
    const int b = layout_.var(j, 0);
    // The terminal node's bound multipliers belong to the terminal set: an inner node
    // never takes them.
    const int src_state = j <= N() ? std::min(state_source(j), N()) : last;
    for (int i = 0; i < 4; ++i) {
      start.z_lower[b + i] = old.z_lower[layout_.var(src_state, i)];
      start.z_upper[b + i] = old.z_upper[layout_.var(src_state, i)];
    }
    if (j <= N()) {
      const int src = layout_.var(stage_source(j), 0);
      for (int i : {kDelta, kA}) {
        start.z_lower[b + i] = old.z_lower[src + i];
        start.z_upper[b + i] = old.z_upper[src + i];
      }
      std::copy_n(old.lambda.begin() + layout_.stage_row(stage_source(j)), layout_.stage_rows,
                  start.lambda.begin() + layout_.stage_row(j));
    }
  }
  std::copy(old.lambda.begin() + layout_.terminal_row(), old.lambda.end(),
            start.lambda.begin() + layout_.terminal_row());
}

void WarmStart::set_initial_state(PrimalDual& point, const PathState<double>& measured) const {
  const int b = layout_.var(0, 0);
  point.x[b + kS] = measured.s;
  point.x[b + kD] = measured.d;
  point.x[b + kMu] = measured.mu;
  point.x[b + kV] = measured.v;
}

// No plan: roll the model out with the backup's steering law (mpc/backup_tracker.hpp),
// holding the measured offset with mu -> 0, at constant speed, inside the planning
// margin's U(v), and braking at b = feasibility_brake_fraction * a_plan where the terminal set bounds inner nodes'
// speeds below it (dd-envelope's V from mpc.envelope.inner_from_s on): a first pass at
// constant speed gives each node's s_j, and node k's speed is kept at or below
// min over j >= k of (bound_j + b (t_j - t_k)), which braking at b reaches (braking
// moves the nodes back along s, where V of an approaching bend is higher). Steering
// that only held the start's heading left the start's rollout 2.1 m off the lane at
// 9 s from mu = 0.05 rad, and a start at constant speed lay far above V: Ipopt ran out
// of iterations on the first solve.
void WarmStart::cold(PrimalDual& start, const PathState<double>& measured, const RoadView& road,
                     const TerminalSet& terminal_set, const TerminalChoice& terminal) const {
  PathState<double> x0 = measured;
  x0.v = std::max(0.0, std::min(x0.v, road.speed_limit(x0.s)));
  const double d_b = steering_.held_offset(x0.d, road.widths(x0.s));
  const double brake = config_.feasibility_brake_fraction * plan_car_.a_comb_max;
  // cap[k]: the speed node k may have (infinite: no bound ahead).
  std::vector<double> cap(N() + 2, std::numeric_limits<double>::infinity());
  auto rollout = [&](bool braking) {
    PathState<double> x = x0;
    for (int k = 0; k <= N() + 1; ++k) {
      const int b = layout_.var(k, 0);
      start.x[b + kS] = x.s;
      start.x[b + kD] = x.d;
      start.x[b + kMu] = x.mu;
      start.x[b + kV] = x.v;
      if (k > N()) break;
      const double a = braking ? std::clamp((cap[k + 1] - x.v) / config_.ts, -brake, 0.0) : 0.0;
      const Input<double> u = project_to_admissible({steering_.input(x, d_b, road).delta, a}, x.v, plan_car_);
      start.x[b + kDelta] = u.delta;
      start.x[b + kA] = u.a;
      x = rk4_path_step(x, u, road, car_.wheelbase, config_.ts);
    }
  };
  rollout(false);
  bool bounded = false;
  for (int k = N(); k >= 1; --k) {
    const double here = terminal_set.inner_speed_bound(terminal, k, start.x[layout_.var(k, kS)]);
    cap[k] = std::min(here, k < N() ? cap[k + 1] + brake * config_.ts : here);
    bounded |= std::isfinite(here);
  }
  if (bounded) rollout(true);
  start.has_duals = false;
}

// After a fallback step: the backup manoeuvre it predicted, one step on (the car
// followed it by feedback, so it is close to the measurement, where the older plan is
// not). No multipliers: they belong to the plan's optimum, not to the manoeuvre.
// Measured, country road at 2 s with dd-adaptive: 3 fallback steps, 22 with the older
// plan shifted instead (a single failed solve became a run of several). Only up to
// kBackupWarmStartMaxHorizonS: over a long horizon the backup brakes towards a
// standstill where the optimum cruises, so the start is far from it (country road at
// 14 s, dd-adaptive: from the backup, failing episodes of hundreds of steps, 330
// fallback steps; from the older plan shifted, 22 in 14 episodes of at most 4 steps).
constexpr double kBackupWarmStartMaxHorizonS = 4.0;

void WarmStart::from_backup(PrimalDual& start, const Plan& plan) const {
  shift_nodes(plan.backup_x, start.x, 1, false);
  start.has_duals = false;
}

bool WarmStart::build(PrimalDual& start, const Plan& plan, const PathState<double>& measured, const RoadView& road,
                      const TerminalSet& terminal_set, const TerminalChoice& terminal) const {
  const bool after_fallback = !plan.backup_x.empty() && config_.horizon_s <= kBackupWarmStartMaxHorizonS;
  if (plan.valid && plan.age == 0)
    inserting(start, plan, road, terminal_set, terminal);
  else if (after_fallback)
    from_backup(start, plan);
  else if (plan.valid)
    from_plan(start, plan, true, road, terminal_set, terminal);
  else
    cold(start, measured, road, terminal_set, terminal);
  const bool rolled_out = !plan.valid && !after_fallback;
  set_initial_state(start, measured);
  return rolled_out;
}

}  // namespace advroad::mpc
