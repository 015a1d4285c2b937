#include "controlled_vehicle.hpp"

#include <algorithm>
#include <cstdio>

#include <fmt/format.h>

#include "traffic_rules.hpp"

namespace advroad {
namespace {

// [m] vehicles this far ahead are looked for even where less road is loaded.
constexpr double kMinTrafficRangeM = 50.0;
// [m/s] the time headway gap / v is measured above this speed (creeping up to a
// stopped car, it means nothing).
constexpr double kMinHeadwaySpeed = 1.0;

// log.csv's traffic columns.
void record_traffic(StepRecord& record, const TrafficSnapshot& seen, double front, bool cut_in) {
  if (seen.leader) {
    record.leader_id = seen.leader->id;
    record.leader_gap = seen.leader->rear_s - front;
    record.leader_speed = seen.leader->speed;
  }
  if (seen.signal) {
    record.signal = std::string(1, seen.signal->state);
    record.signal_dist = seen.signal->stop_line_s - front;
  }
  record.cut_in = cut_in ? 1 : 0;
}

}  // namespace

ControlledVehicle::ControlledVehicle(sumo::SumoApi& api, Scenario view, EgoVehicle vehicle, const MpcConfig& config,
                                     const VehicleParams& car, const PlantParams& plant, bool is_ego)
    : api_(api),
      view_(std::move(view)),
      vehicle_(std::move(vehicle)),
      car_(car),
      plant_params_(plant),
      ts_(config.ts),
      is_ego_(is_ego),
      mpc_(config, car),
      feed_(api, view_, vehicle_, car, config),
      bridge_(api, view_.ego, vehicle_, car),
      yield_(view_.traffic),
      cut_ins_(std::min(-car.accel_min, car.a_comb_max * config.planning_accel_fraction)) {}

void ControlledVehicle::start(double speed, double route_s, bool switch_off_driver) {
  plant_.emplace(plant_params_, Plant::state_from_centre_pose(bridge_.centre_pose(), speed, plant_params_));
  road_.emplace(feed_.first_road());
  if (route_s > 0) feed_.grow(*road_, route_s, speed);
  loop_.emplace(mpc_, *plant_, car_, ts_);
  traffic_.emplace(api_, feed_.lanes(), view_.ego.id);
  gate_.emplace(api_, feed_.lanes(), *traffic_, view_.ego.id);
  if (switch_off_driver) {
    api_.set_speed_mode(id(), 0);  // the controller decides, not SUMO's driver
    api_.set_lane_change_mode(id(), 0);
  }
}

bool ControlledVehicle::sense() {
  feed_.grow(*road_, loop_->progress(), plant_->speed());
  const double s = loop_->measure(*road_).s;
  if (s >= feed_.end_s()) return false;
  seen_ = follow_traffic(s, plant_->speed());
  front_ = s + front_overhang(car_);
  lane_ = bridge_.lane();
  error_ = nullptr;
  return true;
}

void ControlledVehicle::solve() noexcept {
  try {
    // A cut-in's steps brake as hard as U(v) allows, whatever the controller planned.
    const InputOverride brake_for_cut_in = [&](const PathState<double>& x) -> std::optional<Input<double>> {
      if (!cut_ins_.braking()) return std::nullopt;
      return cut_in_input(x, *road_, car_, ts_);
    };
    record_ = loop_->step(*road_, brake_for_cut_in);
  } catch (...) {
    error_ = std::current_exception();
  }
}

const StepRecord& ControlledVehicle::finish() {
  record_.lane_id = lane_;
  record_traffic(record_, seen_, front_, cut_ins_.braking());
  sink_->push_back(record_);
  return sink_->back();
}

// The traffic ahead as constraints of the next solve (SPEC 8.2), a cut-in, and the
// counts and gaps of the tally.
TrafficSnapshot ControlledVehicle::follow_traffic(double s, double speed) {
  const Road& road = *road_;
  const double front = s + front_overhang(car_);
  const TrafficSnapshot seen = traffic_->observe(road, front, std::max(road.length() - front, kMinTrafficRangeM));
  TrafficLimits limits = traffic_limits(seen, view_.traffic, car_, s, speed, yield_.must_stop(seen, car_, s, speed));
  if (const std::optional<double> hold = gate_->hold_s(view_.traffic, car_, s, speed)) {  // a lane change waits for its gaps
    limits.limit.stop_s = std::min(limits.limit.stop_s, *hold);
    limits.obstacles_s.insert(std::upper_bound(limits.obstacles_s.begin(), limits.obstacles_s.end(), *hold), *hold);
  }
  mpc_.set_path_limit(limits.limit);
  mpc_.set_obstacles(limits.obstacles_s);
  if (const std::optional<CutInEvent> cut_in = cut_ins_.update(seen, limits.limit, s, front, speed, api_.time())) {
    ++tally_.cut_ins;
    fmt::print(stderr, "{}cut-in at t = {:.2f} s: {} entered the path {:.1f} m ahead at {:.1f} m/s ({} {:.1f} m/s); "
               "braking as hard as U(v) allows\n", is_ego() ? "" : id() + ": ", cut_in->t, cut_in->leader_id,
               cut_in->gap_m, cut_in->leader_speed, is_ego() ? "ego" : id(), cut_in->ego_speed);
  }
  if (seen.leader) measure_leader(seen.leader->rear_s - front, speed, seen.leader->speed);
  // SUMO lists a light until the front bumper passes its stop line: the crossing is
  // seen against the previous step's light.
  if (last_signal_ && last_front_ < last_signal_->stop_line_s && front >= last_signal_->stop_line_s) {
    if (last_signal_->red()) ++tally_.red_light_entries;
    if (last_signal_->yellow()) ++tally_.yellow_entries;
  }
  last_signal_ = seen.signal;
  last_front_ = front;
  return seen;
}

void ControlledVehicle::measure_leader(double gap, double speed, double leader_speed) {
  const auto lower = [](std::optional<double>& into, double v) { into = std::min(into.value_or(v), v); };
  lower(tally_.min_gap_m, gap);
  if (speed > kMinHeadwaySpeed) lower(tally_.min_time_headway_s, std::max(0.0, gap) / speed);
  if (speed > leader_speed) lower(tally_.min_ttc_s, std::max(0.0, gap) / (speed - leader_speed));
}

}  // namespace advroad
