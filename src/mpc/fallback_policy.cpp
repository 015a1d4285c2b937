#include "mpc/fallback_policy.hpp"

#include <algorithm>
#include <cmath>

namespace advroad::mpc {

FallbackPolicy::FallbackPolicy(const OcpLayout& layout, const MpcConfig& config, const VehicleParams& car)
    : layout_(layout),
      config_(config),
      car_(car),
      // The braking profile of the envelope: U(v) at the planning a_max, at the
      // feasibility brake fraction (terminal_envelope.cpp computes V(s) for the same).
      tracker_(car, config.backup, planning_car(car, config).a_comb_max,
               config.feasibility_brake_fraction, config.ts) {}

void FallbackPolicy::apply(Plan& plan, const PathState<double>& measured, const RoadView& road,
                           MpcStepResult& result) const {
  result.status = "fallback";
  if (plan.valid && ++plan.age > N()) plan.valid = false;
  result.fallback = plan.valid ? Fallback::plan_backup : Fallback::failsafe;
  if (plan.backup_x.empty()) {
    const LaneWidths narrowest = tracker_.narrowest_ahead(measured, road, config_.adaptive_kmax.stop_distance_factor,
                                                          config_.speed_limit_sample_step);
    plan.backup_d = tracker_.held_offset(measured.d, narrowest);
  }
  const double d_b = plan.backup_d;
  result.plan_states.assign(1, measured);
  result.plan_inputs.clear();
  // Within the plan's horizon the manoeuvre brakes at least as the plan did at the same
  // node: the plan may brake harder than the backup's profile in its first nodes (up to
  // a_plan; mpc.envelope.inner_brake_from_s caps only the later ones), and its later
  // nodes, which the candidate and the next warm start rest on, assume that braking.
  // Only after a plan solved within a braking cap (dd-envelope's moving set): the
  // other plans brake at most at a_plan anywhere, and braking as they did took the
  // lane's room from the steering (dd-adaptive at 2 s on the country road: min edge
  // margin 0.456 -> 0.342 m).
  std::vector<double> min_brakes;
  if (plan.valid && plan.brake_cap.active(N()))
    for (int k = plan.age; k <= N(); ++k)
      min_brakes.push_back(std::max(0.0, -plan.point.x[layout_.var(k, kA)]));
  extend_with_backup(result, d_b, road, min_brakes);
  result.input = result.plan_inputs.front();
  plan.backup_x.assign(layout_.num_vars(), 0.0);
  for (int k = 0; k <= N() + 1; ++k) {
    const int b = layout_.var(k, 0);
    const PathState<double>& x = result.plan_states[k];
    plan.backup_x[b + kS] = x.s, plan.backup_x[b + kD] = x.d, plan.backup_x[b + kMu] = x.mu, plan.backup_x[b + kV] = x.v;
    if (k > N()) break;
    plan.backup_x[b + kDelta] = result.plan_inputs[k].delta, plan.backup_x[b + kA] = result.plan_inputs[k].a;
  }
  // A non-finite measurement rolls out a non-finite manoeuvre: no warm start.
  if (!std::all_of(plan.backup_x.begin(), plan.backup_x.end(), [](double v) { return std::isfinite(v); }))
    plan.backup_x.clear();
}

void FallbackPolicy::copy_plan(const std::vector<double>& x, int first_node, MpcStepResult& result) const {
  for (int k = first_node; k <= N() + 1; ++k) {
    const int b = layout_.var(k, 0);
    result.plan_states.push_back({x[b + kS], x[b + kD], x[b + kMu], x[b + kV]});
    if (k <= N()) result.plan_inputs.push_back({x[b + kDelta], x[b + kA]});
  }
}

void FallbackPolicy::extend_with_backup(MpcStepResult& result, double d_b, const RoadView& road,
                                        const std::vector<double>& min_brakes) const {
  if (result.plan_states.empty()) return;
  result.plan_states.resize(result.plan_inputs.size() + 1);
  for (std::size_t i = 0; static_cast<int>(result.plan_inputs.size()) < N() + 1; ++i) {
    const PathState<double> x = result.plan_states.back();
    const Input<double> u = tracker_.input(x, d_b, road, i < min_brakes.size() ? min_brakes[i] : 0.0);
    result.plan_inputs.push_back(u);
    result.plan_states.push_back(rk4_path_step(x, u, road, car_.wheelbase, config_.ts));
  }
  result.plan_states.resize(N() + 2);
}

}  // namespace advroad::mpc
