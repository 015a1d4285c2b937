#include "mpc/fallback_policy.hpp"

#include <cmath>

#include "mpc/admissible.hpp"

namespace advroad::mpc {

void FallbackPolicy::apply(Plan& plan, const PathState<double>& measured, const RoadView& road,
                           MpcStepResult& result) const {
  result.status = "fallback";
  if (plan.valid && plan.age + 1 <= N() && plan_still_describes(plan, measured, plan.age + 1)) {
    ++plan.age;
    result.fallback = Fallback::shifted_plan;
    const int b = layout_.var(plan.age, 0);
    result.input = project_to_admissible({plan.point.x[b + kDelta], plan.point.x[b + kA]}, measured.v, car_);
    copy_plan(plan.point.x, plan.age, result);
    result.plan_states.front() = measured;
    result.plan_inputs.front() = result.input;
  } else {
    plan.valid = false;
    result.fallback = Fallback::failsafe;
    result.input = failsafe_input(measured, road, car_, config_.ts);
    result.plan_states.push_back(measured);
  }
  extend_with_failsafe(result, road);
}

bool FallbackPolicy::plan_still_describes(const Plan& plan, const PathState<double>& measured, int node) const {
  const double tolerance = config_.shifted_plan_max_deviation;
  return tolerance <= 0.0 || std::abs(measured.d - plan.point.x[layout_.var(node, kD)]) <= tolerance;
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
  while (static_cast<int>(result.plan_inputs.size()) < N() + 1) {
    const PathState<double> x = result.plan_states.back();
    const Input<double> u = failsafe_input(x, road, car_, config_.ts);
    result.plan_inputs.push_back(u);
    result.plan_states.push_back(rk4_path_step(x, u, road, car_.wheelbase, config_.ts));
  }
  result.plan_states.resize(N() + 2);
}

}  // namespace advroad::mpc
