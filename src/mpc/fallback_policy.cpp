#include "mpc/fallback_policy.hpp"

namespace advroad::mpc {

FallbackPolicy::FallbackPolicy(const OcpLayout& layout, const MpcConfig& config, const VehicleParams& car)
    : layout_(layout),
      config_(config),
      car_(car),
      // The braking profile of the envelope: U(v) at the planning a_max, at the
      // feasibility brake fraction (terminal_envelope.cpp computes V(s) for the same).
      tracker_(car, config.backup, car.a_comb_max * config.planning_accel_fraction,
               config.feasibility_brake_fraction, config.ts) {}

void FallbackPolicy::apply(Plan& plan, const PathState<double>& measured, const RoadView& road,
                           MpcStepResult& result) const {
  result.status = "fallback";
  const bool had_plan = !plan.point.x.empty();  // an accepted solve since construction or reset
  if (plan.valid && ++plan.age > N()) plan.valid = false;
  result.fallback = plan.valid ? Fallback::plan_backup : Fallback::failsafe;
  const double d_b = had_plan ? plan.point.x[layout_.var(N() + 1, kD)] : 0.0;
  result.plan_states.assign(1, measured);
  result.plan_inputs.clear();
  extend_with_backup(result, d_b, road);
  result.input = result.plan_inputs.front();
}

void FallbackPolicy::copy_plan(const std::vector<double>& x, int first_node, MpcStepResult& result) const {
  for (int k = first_node; k <= N() + 1; ++k) {
    const int b = layout_.var(k, 0);
    result.plan_states.push_back({x[b + kS], x[b + kD], x[b + kMu], x[b + kV]});
    if (k <= N()) result.plan_inputs.push_back({x[b + kDelta], x[b + kA]});
  }
}

void FallbackPolicy::extend_with_failsafe(MpcStepResult& result, const RoadView& road) const {
  if (result.plan_states.empty()) return;
  extend_with_backup(result, result.plan_states.back().d, road);
}

void FallbackPolicy::extend_with_backup(MpcStepResult& result, double d_b, const RoadView& road) const {
  if (result.plan_states.empty()) return;
  result.plan_states.resize(result.plan_inputs.size() + 1);
  while (static_cast<int>(result.plan_inputs.size()) < N() + 1) {
    const PathState<double> x = result.plan_states.back();
    const Input<double> u = tracker_.input(x, d_b, road);
    result.plan_inputs.push_back(u);
    result.plan_states.push_back(rk4_path_step(x, u, road, car_.wheelbase, config_.ts));
  }
  result.plan_states.resize(N() + 2);
}

}  // namespace advroad::mpc
