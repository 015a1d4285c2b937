#include "cosim.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <set>

#include <fmt/format.h>

#include "cut_in.hpp"
#include "ego_bridge.hpp"
#include "lane_change_gate.hpp"
#include "model/error.hpp"
#include "road_feed.hpp"
#include "run_config.hpp"
#include "sumo_session.hpp"
#include "traffic_rules.hpp"
#include "yield_rule.hpp"
#include "traffic_view.hpp"

namespace advroad {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// [m] vehicles this far ahead are looked for even where less road is loaded.
constexpr double kMinTrafficRangeM = 50.0;
// [m/s] the time headway gap / v is measured above this speed (creeping up to a
// stopped car, it means nothing).
constexpr double kMinHeadwaySpeed = 1.0;

bool contains(const std::vector<std::string>& ids, const std::string& id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

class CoSimulation {
 public:
  CoSimulation(const Scenario& sc, const RunSettings& settings, sumo::SumoApi& api, CoSimResult& result)
      : sc_(sc), settings_(settings), api_(api), result_(result) {}

  // Bad input throws InputError before SUMO's first simulation step with the ego.
  void run(const CoSimObserver& observer, const fs::path& sumo_out_dir) {
    const MpcConfig config = controller_config(sc_, settings_.terminal, settings_.horizon_s);
    result_.terminal = terminal_name(config.terminal);
    result_.horizon_s = config.horizon_s;
    const VehicleParams car = load_vehicle(sc_.ego.vehicle_file);
    const PlantParams plant_params = load_plant(sc_.ego.plant_file.empty() ? default_plant_file() : sc_.ego.plant_file);
    MpcController mpc(config, car);
    const FaultPolicy& faults = settings_.faults;
    if (faults.solver_fault) mpc.set_fault_injection(*faults.solver_fault);

    SumoSession session(api_, sumo_command(sc_, settings_.gui, settings_.seed.value_or(sc_.seed), sumo_out_dir), sc_.file,
                        sumo_out_dir);
    const EgoVehicle vehicle = prepare_ego_vehicle(api_, sc_, car);
    RoadFeed feed(api_, sc_, vehicle, car, config);
    EgoBridge ego(api_, sc_.ego, vehicle, car);
    result_.sumo_steps += ego.insert(sc_.file);
    Plant plant(plant_params, Plant::state_from_centre_pose(ego.centre_pose(), sc_.ego.depart_speed, plant_params));
    Road road = feed.first_road();
    ClosedLoop loop(mpc, plant, car, config.ts);
    TrafficView traffic(api_, feed.lanes(), sc_.ego.id);
    YieldRule yield(sc_.traffic);
    LaneChangeGate gate(api_, feed.lanes(), traffic, sc_.ego.id);
    CutInGuard cut_ins(std::min(-car.accel_min, car.a_comb_max * config.planning_accel_fraction));
    // A cut-in's steps brake as hard as U(v) allows, whatever the controller planned.
    const InputOverride brake_for_cut_in = [&](const PathState<double>& x) -> std::optional<Input<double>> {
      if (!cut_ins.braking()) return std::nullopt;
      return cut_in_input(x, road, car, config.ts);
    };

    const auto wall_start = Clock::now();
    std::set<std::string> others_seen;
    bool removed_by_fault = false;
    result_.outcome = RunOutcome::time_limit;
    while (loop.time() < sc_.end.time_limit_s - 1e-9) {
      feed.grow(road, loop.progress(), plant.speed());
      const double s = loop.measure(road).s;
      if (s >= feed.end_s()) {
        result_.outcome = RunOutcome::completed;
        break;
      }
      const TrafficSnapshot seen = follow_traffic(traffic, yield, gate, cut_ins, road, mpc, car, s, plant.speed());
      StepRecord record = loop.step(road, brake_for_cut_in);
      record.lane_id = ego.lane();
      record_traffic(record, seen, s + front_overhang(car), cut_ins.braking());
      result_.run.records.push_back(record);
      if (record.edge_margin < 0) {
        result_.outcome = RunOutcome::road_departure;
        result_.message = "the ego left its lane at s = " + std::to_string(record.s) + " m";
        break;
      }
      ego.push(plant);
      if (faults.remove_ego_at_s && api_.time() >= *faults.remove_ego_at_s - 1e-9 && !removed_by_fault) {
        ego.remove();
        removed_by_fault = true;
      }
      api_.step();
      ++result_.sumo_steps;
      if (!check_traffic(others_seen)) break;
      result_.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
      if (observer) observer(record, result_);
    }
    result_.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    result_.background_vehicles = static_cast<int>(others_seen.size());
    session.close();
  }

 private:
  // Collisions, teleports, the ego's fate and the background traffic after a step;
  // false when the run must end (outcome and message set).
  bool check_traffic(std::set<std::string>& others_seen) {
    const std::string& ego = sc_.ego.id;
    bool ego_hit = false;
    for (const sumo::Collision& c : api_.collisions()) {
      const bool with_ego = c.collider == ego || c.victim == ego;
      ++(with_ego ? result_.collisions : result_.other_collisions);
      ego_hit = ego_hit || with_ego;
    }
    const auto teleporting = api_.teleporting_ids();
    result_.teleports += static_cast<int>(teleporting.size());
    if (ego_hit) return end(RunOutcome::collision, "SUMO reports a collision of the ego");
    if (contains(teleporting, ego)) return end(RunOutcome::teleport, "SUMO teleported the ego");
    const auto ids = api_.vehicle_ids();
    if (!contains(ids, ego)) return end(RunOutcome::ego_removed, "SUMO removed the ego");
    for (const std::string& id : ids) {
      if (id == ego) continue;
      others_seen.insert(id);
    }
    // Sampled once a second: enough to tell the traffic moves.
    if (result_.sumo_steps % 20 == 0)
      for (const std::string& id : ids)
        if (id != ego) result_.background_max_speed = std::max(result_.background_max_speed, api_.vehicle_speed(id));
    return true;
  }

  // The traffic ahead as constraints of the next solve (SPEC 8.2), a cut-in, and the
  // counts and gaps of metrics.json.
  TrafficSnapshot follow_traffic(TrafficView& traffic, YieldRule& yield, LaneChangeGate& gate, CutInGuard& cut_ins,
                                 const Road& road, MpcController& mpc, const VehicleParams& car, double s, double speed) {
    const double front = s + front_overhang(car);
    const TrafficSnapshot seen = traffic.observe(road, front, std::max(road.length() - front, kMinTrafficRangeM));
    TrafficLimits limits = traffic_limits(seen, sc_.traffic, car, s, speed, yield.must_stop(seen, car, s, speed));
    if (const std::optional<double> hold = gate.hold_s(sc_.traffic, car, s, speed)) {  // a lane change waits for its gaps
      limits.limit.stop_s = std::min(limits.limit.stop_s, *hold);
      limits.obstacles_s.insert(std::upper_bound(limits.obstacles_s.begin(), limits.obstacles_s.end(), *hold), *hold);
    }
    mpc.set_path_limit(limits.limit);
    mpc.set_obstacles(limits.obstacles_s);
    if (const std::optional<CutInEvent> cut_in = cut_ins.update(seen, limits.limit, s, front, speed, api_.time())) {
      ++result_.cut_ins;
      fmt::print(stderr, "cut-in at t = {:.2f} s: {} entered the path {:.1f} m ahead at {:.1f} m/s (ego {:.1f} m/s); "
                 "braking as hard as U(v) allows\n", cut_in->t, cut_in->leader_id, cut_in->gap_m, cut_in->leader_speed,
                 cut_in->ego_speed);
    }
    if (seen.leader) measure_leader(seen.leader->rear_s - front, speed, seen.leader->speed);
    // SUMO lists a light until the front bumper passes its stop line: the crossing is
    // seen against the previous step's light.
    if (last_signal_ && last_front_ < last_signal_->stop_line_s && front >= last_signal_->stop_line_s) {
      if (last_signal_->red()) ++result_.red_light_entries;
      if (last_signal_->yellow()) ++result_.yellow_entries;
    }
    last_signal_ = seen.signal;
    last_front_ = front;
    return seen;
  }

  void measure_leader(double gap, double speed, double leader_speed) {
    const auto lower = [](std::optional<double>& into, double v) { into = std::min(into.value_or(v), v); };
    lower(result_.min_gap_m, gap);
    if (speed > kMinHeadwaySpeed) lower(result_.min_time_headway_s, std::max(0.0, gap) / speed);
    if (speed > leader_speed) lower(result_.min_ttc_s, std::max(0.0, gap) / (speed - leader_speed));
  }

  // log.csv's traffic columns.
  static void record_traffic(StepRecord& record, const TrafficSnapshot& seen, double front, bool cut_in) {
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

  bool end(RunOutcome outcome, const std::string& what) {
    result_.outcome = outcome;
    result_.message = what + " at t = " + std::to_string(api_.time()) + " s";
    return false;
  }

  const Scenario& sc_;
  const RunSettings& settings_;
  sumo::SumoApi& api_;
  CoSimResult& result_;
  std::optional<SignalView> last_signal_;
  double last_front_ = 0.0;
};

}  // namespace

CoSimResult run_scenario(const Scenario& sc, const RunSettings& settings, sumo::SumoApi& api, const CoSimObserver& observer) {
  const std::string out_dir = settings.out_dir.empty() ? (sc.outputs.dir.empty() ? "out/" + sc.name : sc.outputs.dir) : settings.out_dir;
  const StagingFolder staging(out_dir);  // InputError when the output folder cannot be written
  CoSimResult result;
  result.out_dir = out_dir;
  result.terminal = settings.terminal.value_or(sc.controller.terminal);
  result.horizon_s = settings.horizon_s.value_or(sc.controller.horizon_s);
  CoSimulation sim(sc, settings, api, result);
  try {
    sim.run(observer, staging.path());
  } catch (const InputError&) {
    throw;  // nothing written; the staging folder goes with its partial SUMO outputs
  } catch (const std::exception& e) {
    result.outcome = RunOutcome::error;
    result.message = e.what();
  }
  staging.move_into(out_dir);  // SUMO is closed: its outputs are complete
  result.ssm = read_ssm_summary(fs::path(out_dir) / "ssm.xml");
  write_run_outputs(sc, result, out_dir);
  return result;
}

CoSimResult run_scenario(const Scenario& sc, const RunSettings& settings, const CoSimObserver& observer) {
  const std::unique_ptr<sumo::SumoApi> api =
      settings.backend == sumo::Backend::traci ? sumo::make_traci_api() : sumo::make_libsumo_api();
  return run_scenario(sc, settings, *api, observer);
}

}  // namespace advroad
