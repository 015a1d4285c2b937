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
// The offset the backup holds, d_b, is the measured d at the first fallback step of
// an episode, clamped into the Z_DD band of the narrowest lane within the stopping
// window ahead (BackupTracker::narrowest_ahead): any d in the band is a backup the
// envelope allows (it is computed for the band's largest |d|), and holding the car's
// own offset moves it least. (Steering to the last plan's d_{N+1} instead moved the
// car by 0.1 m across the lane during one episode on the country road, dd-envelope
// at 2 s.)
//
// After a plan of dd-envelope's moving set with the braking cap, the manoeuvre brakes,
// within the plan's horizon, at least as the plan did at the same node
// (BackupTracker::input's min_brake, where the steady state is within the planning
// margin): a plan may brake harder than the backup's profile in its first
// nodes (up to a_plan; mpc.envelope.inner_brake_from_s caps only the later ones), and
// its later nodes, on which the next step's candidate and warm start rest, assume that
// braking. (Braking only at the profile's rate, five injected failures on a bends road
// left the car faster than the plan and 4 candidates outside the envelope,
// tests/mpc/test_candidate_check.cpp.)
//
// Which fallback a step counts as (the manoeuvre is the same):
//  plan_backup: within N steps of the last accepted plan.
//  failsafe:    no accepted plan since the start, or older than N steps (the car is
//               past the end of what the plan described).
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
  // Extends the predicted plan to N+2 states and N+1 inputs with the backup manoeuvre
  // holding the offset d_b; its step i brakes at least min_brakes[i] where given.
  void extend_with_backup(MpcStepResult& result, double d_b, const RoadView& road,
                          const std::vector<double>& min_brakes = {}) const;

  const BackupTracker& tracker() const { return tracker_; }

 private:
  int N() const { return layout_.N; }

  OcpLayout layout_;
  const MpcConfig& config_;
  VehicleParams car_;
  BackupTracker tracker_;
};

}  // namespace advroad::mpc
