#pragma once
// Closed loop on any Road: MPC -> plant -> measurement (the plant's rear axle
// projected onto the road) -> MPC. The SUMO plugin runs the same step with SUMO
// in between; the stress test runs it on random roads.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mpc/controller.hpp"
#include "road/road.hpp"
#include "sim/metrics.hpp"
#include "sim/plant.hpp"
#include "sim/run_outcome.hpp"
#include "sim/step_record.hpp"

namespace advroad {

class ScriptedLeader;

struct ClosedLoopOptions {
  double time_limit_s = 600.0;
  double end_s = -1.0;             // stop at this s; < 0: the road's length less end_margin_m
  double end_margin_m = 1.0;
  // End the run at the first step with a car corner outside the lane. The stress test
  // does: past a departure the guarantee is already broken, and a controller that has
  // lost the road spends its remaining steps in failing (slow) solves.
  bool stop_at_departure = false;
  // End the run after its first step when that step's solve was not accepted with
  // its terminal set (a fallback, or a relaxed terminal set): the start lies outside
  // the controller's feasible set, where the guarantee promises nothing. The
  // falsifier does: such a start is never a finding, and its failing solves would
  // cost more than the valid runs.
  bool stop_at_infeasible_start = false;
  // Start: Frenet pose of the rear axle and speed.
  double start_s = 0.0, start_d = 0.0, start_mu = 0.0, start_v = 0.0;
  // A road that grows as the car drives (the falsifier reveals it as the look-ahead
  // reaches its end): called with the measured pose before each step's end checks,
  // it may extend the road and returns whether it may still grow. While it may, the
  // run does not end at the road's end; the end s follows the road's length.
  std::function<bool(const FrenetPose&)> grow_road;
  // A car ahead (sim/scripted_leader.hpp), fed to the controller before each step as
  // the plugin feeds a SUMO leader, moved one period after it. The run ends at
  // contact: its rear bumper at or behind the ego's front bumper.
  ScriptedLeader* leader = nullptr;
};

// An input applied instead of the controller's for one period (the SUMO plugin's
// braking for a cut-in, SPEC 8.2); called after the controller's step with the
// measured state; nullopt keeps the controller's input.
using InputOverride = std::function<std::optional<Input<double>>(const PathState<double>& measured)>;

// One control period at a time, for callers that interleave other work (SUMO).
class ClosedLoop {
 public:
  ClosedLoop(MpcController& mpc, Plant& plant, const VehicleParams& car, double ts);

  // Measures the plant against the road, solves, applies the input for one
  // period (the override's, when it gives one). Returns the record of this period
  // (state measured at its start).
  StepRecord step(const Road& road, const InputOverride& override_input = {});

  double time() const { return time_; }
  double progress() const { return s_hint_; }
  const Input<double>& last_input() const { return last_input_; }
  // The plant's rear axle projected onto the road.
  FrenetPose measure(const Road& road) const;

 private:
  MpcController& mpc_;
  Plant& plant_;
  VehicleParams car_;
  double ts_;
  double time_ = 0.0;
  double s_hint_ = 0.0;
  Input<double> last_input_{0.0, 0.0};
};

struct RunResult {
  std::vector<StepRecord> records;
  RunMetrics metrics;
  // completed, time_limit, left_road, plant_failed, collision (leader), (stop_at_departure) road_departure
  // or (stop_at_infeasible_start) start_infeasible
  RunOutcome end = RunOutcome::time_limit;
  // With a leader: the smallest gap from the ego's front bumper to its rear bumper
  // (measured before each step, as the plugin does), and contacts (0 or 1: the run ends).
  std::optional<double> min_gap_m;
  int collisions = 0;
};

// Called after every step (progress lines).
using StepObserver = std::function<void(const StepRecord&)>;

// Places the plant at the start pose and runs until an end condition.
RunResult run_closed_loop(const Road& road, MpcController& mpc, Plant& plant, const VehicleParams& car,
                          const ClosedLoopOptions& options, const StepObserver& observer = {});

// The plant state whose rear axle sits at Frenet pose (s, d, mu) with speed v.
SingleTrackState<double> plant_state_at(const Road& road, double s, double d, double mu, double v,
                                        const PlantParams& params);

}  // namespace advroad
