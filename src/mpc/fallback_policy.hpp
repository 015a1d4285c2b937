#pragma once
// What the controller applies when no solve of a step converged (SPEC section 4): the
// previous plan shifted by one more step while it still describes the car (the drift
// guard), else the fail-safe policy; either way a full-length predicted plan.
#include "mpc/controller.hpp"
#include "mpc/warm_start.hpp"

namespace advroad::mpc {

class FallbackPolicy {
 public:
  FallbackPolicy(const OcpLayout& layout, const MpcConfig& config, const VehicleParams& car)
      : layout_(layout), config_(config), car_(car) {}

  // Fills result (input, plan, fallback) and ages or invalidates the plan.
  void apply(Plan& plan, const PathState<double>& measured, const RoadView& road, MpcStepResult& result) const;

  // The shifted plan's inputs are driven without feedback: over many steps the plant
  // drifts from the plan's states (the model has no slip), and the plan's safety is
  // the model's. Measured, country road at the 14 s horizon with decay_quantum 0.2:
  // 190 shifted-plan steps in a row, d drifting from 0.22 to 0.58 m, a road departure.
  bool plan_still_describes(const Plan& plan, const PathState<double>& measured, int node) const;

  // The plan's states and inputs from first_node on, into result.
  void copy_plan(const std::vector<double>& x, int first_node, MpcStepResult& result) const;
  // Extends the predicted plan to N+2 states and N+1 inputs with the fail-safe policy.
  void extend_with_failsafe(MpcStepResult& result, const RoadView& road) const;

 private:
  int N() const { return layout_.N; }

  OcpLayout layout_;
  const MpcConfig& config_;
  VehicleParams car_;
};

}  // namespace advroad::mpc
