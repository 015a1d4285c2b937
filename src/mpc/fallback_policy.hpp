#pragma once
// What the controller applies when no solve of a step converged: the braking
// envelope's backup manoeuvre (SPEC 8.1) tracked by feedback from the measured state
// (mpc/backup_tracker.hpp), for every terminal set; the fail-safe policy is the same
// manoeuvre. Either way a full-length predicted plan: the manoeuvre rolled out.
//
// The previous plan's stored inputs are not driven open loop: without feedback the
// plant drifts from the plan's states (the model has no slip), and the plan's safety
// is the model's. Measured, country road at the 14 s horizon with decay_quantum 0.2:
// 190 shifted-plan steps in a row, d drifting from 0.22 to 0.58 m, a road departure.
//
// Which fallback a step counts as (the manoeuvre is the same):
//  plan_backup: within N steps of the last accepted plan; the backup holds that plan's
//               terminal offset d_{N+1} (in the terminal set's band for the dd sets).
//  failsafe:    no accepted plan since the start, or older than N steps (the car is
//               past the end of what the plan described); the backup holds the last
//               plan's d_{N+1}, or the lane's centre when there was none.
#include "mpc/backup_tracker.hpp"
#include "mpc/controller.hpp"
#include "mpc/warm_start.hpp"

namespace advroad::mpc {

class FallbackPolicy {
 public:
  FallbackPolicy(const OcpLayout& layout, const MpcConfig& config, const VehicleParams& car);

  // Fills result (input, plan, fallback) and ages the plan (invalid, i.e. no warm
  // start, once older than N steps).
  void apply(Plan& plan, const PathState<double>& measured, const RoadView& road, MpcStepResult& result) const;

  // The plan's states and inputs from first_node on, into result.
  void copy_plan(const std::vector<double>& x, int first_node, MpcStepResult& result) const;
  // Extends the predicted plan to N+2 states and N+1 inputs with the fail-safe policy:
  // the backup manoeuvre holding the d of the plan's last state.
  void extend_with_failsafe(MpcStepResult& result, const RoadView& road) const;
  // The same, holding the offset d_b.
  void extend_with_backup(MpcStepResult& result, double d_b, const RoadView& road) const;

  const BackupTracker& tracker() const { return tracker_; }

 private:
  int N() const { return layout_.N; }

  OcpLayout layout_;
  const MpcConfig& config_;
  VehicleParams car_;
  BackupTracker tracker_;
};

}  // namespace advroad::mpc
