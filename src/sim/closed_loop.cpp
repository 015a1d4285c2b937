#include "sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include "sim/scripted_leader.hpp"

namespace advroad {

ClosedLoop::ClosedLoop(MpcController& mpc, Plant& plant, const VehicleParams& car, double ts)
    : mpc_(mpc), plant_(plant), car_(car), ts_(ts) {}

FrenetPose ClosedLoop::measure(const Road& road) const {
  const Pose2 rear = plant_.rear_axle_pose();
  return road.project(rear.x, rear.y, rear.heading, s_hint_);
}

StepRecord ClosedLoop::step(const Road& road, const InputOverride& override_input) {
  const FrenetPose frenet = measure(road);
  s_hint_ = frenet.s;
  // The controller's mu is the direction the rear axle travels (its model has no
  // slip); with the yaw instead, the rear slip of a cornering plant (about 0.01 rad
  // at 1.3 m/s^2) reads as no drift and the car creeps outwards in every long bend
  // until the NLP runs out of road. The record keeps the body's mu (car corners).
  const double slip = std::remainder(plant_.rear_axle_course() - plant_.rear_axle_pose().heading, 2.0 * M_PI);
  const PathState<double> x{frenet.s, frenet.d, frenet.mu + slip, plant_.rear_axle_speed()};
  MpcStepResult result = mpc_.step(x, last_input_, road);
  if (override_input)
    if (const std::optional<Input<double>> u = override_input(x)) result.input = *u;

  StepRecord r;
  r.t = time_;
  r.s = x.s;
  r.d = x.d;
  r.mu = frenet.mu;
  r.v = x.v;
  r.delta = result.input.delta;
  r.a = result.input.a;
  r.kappa = road.curvature(x.s).kappa;
  r.kmax_used = result.kmax_used;
  r.kmax_ahead = result.kmax_ahead;
  r.speed_limit = road.speed_limit(x.s);
  const LaneWidths lane = road.widths(x.s);
  r.lane_left = lane.left;
  r.lane_right = lane.right;
  r.ref_offset = 0.5 * (lane.right - lane.left);
  r.edge_margin = edge_margin(x.d, frenet.mu, car_, lane);
  r.solve_time_s = result.solve_time_s;
  r.solve_cpu_s = result.solve_cpu_s;
  r.iterations = result.iterations;
  r.status = result.status == result.ipopt_status ? result.status : result.status + ":" + result.ipopt_status;
  r.fallback = result.fallback;
  r.network_fallback = network_fallback_name(result.terminal_fallback_reason);
  r.full_accel = result.fallback == Fallback::none && result.full_accel;
  r.terminal_relaxed = result.terminal_relaxed;
  r.kmax_gap = result.kmax_gap;
  r.candidate = !result.candidate_checked ? "none" : result.candidate_violated.empty() ? "ok" : result.candidate_violated;
  r.candidate_violation = result.candidate_violation;
  r.solver_failure = result.fallback != Fallback::none && result.candidate_violated.empty();
  const Pose2 centre = plant_.centre_pose();
  r.x = centre.x;
  r.y = centre.y;
  r.yaw = wrap_angle(centre.heading);

  plant_.advance(result.input, ts_);
  r.a_lat = plant_.lateral_acceleration();
  r.a_long = plant_.longitudinal_acceleration();
  last_input_ = result.input;
  time_ += ts_;
  return r;
}

SingleTrackState<double> plant_state_at(const Road& road, double s, double d, double mu, double v,
                                        const PlantParams& params) {
  const Pose2 rear = road.to_global(s, d, mu);
  return Plant::state_from_rear_axle_pose(rear, v, params);
}

RunResult run_closed_loop(const Road& road, MpcController& mpc, Plant& plant, const VehicleParams& car,
                          const ClosedLoopOptions& options, const StepObserver& observer) {
  plant.set_state(plant_state_at(road, options.start_s, options.start_d, options.start_mu, options.start_v, plant.params()));
  const double ts = mpc.config().ts;
  ClosedLoop loop(mpc, plant, car, ts);
  RunResult out;
  out.end = RunOutcome::time_limit;
  while (loop.time() < options.time_limit_s - 1e-9) {
    const FrenetPose now = loop.measure(road);
    if (options.leader) {
      const double gap = options.leader->rear_s() - (now.s + front_overhang_of(car));
      out.min_gap_m = std::min(out.min_gap_m.value_or(gap), gap);
      if (gap <= 0) {
        out.collisions = 1;
        out.end = RunOutcome::collision;
        break;
      }
      const LeaderLimits limits = options.leader->limits(car);
      mpc.set_path_limit(limits.limit);
      mpc.set_obstacles(limits.obstacles_s);
    }
    const bool growing = options.grow_road && options.grow_road(now);
    const double end_s = options.end_s >= 0 ? options.end_s : road.length() - options.end_margin_m;
    if (!growing && now.s >= end_s) {
      out.end = RunOutcome::completed;
      break;
    }
    // Far outside the lane the projection and the controller mean nothing.
    const LaneWidths lane = road.widths(now.s);
    if (now.d > lane.left + car.width || -now.d > lane.right + car.width) {
      out.end = RunOutcome::left_road;
      break;
    }
    const double t = loop.time();
    try {
      out.records.push_back(loop.step(road));
    } catch (const PlantDiverged&) {
      out.end = RunOutcome::plant_failed;
      break;
    }
    if (options.leader) {
      StepRecord& r = out.records.back();
      r.leader_id = "leader";
      r.leader_gap = options.leader->rear_s() - (r.s + front_overhang_of(car));
      r.leader_speed = options.leader->speed();
      options.leader->advance(t, ts);
    }
    if (observer) observer(out.records.back());
    if (options.stop_at_infeasible_start && out.records.size() == 1 && !accepted_with_terminal_set(out.records[0])) {
      out.end = RunOutcome::start_infeasible;
      break;
    }
    if (options.stop_at_departure && out.records.back().edge_margin < 0) {
      out.end = RunOutcome::road_departure;
      break;
    }
  }
  out.metrics = compute_metrics(out.records, out.end == RunOutcome::completed);
  return out;
}

}  // namespace advroad
