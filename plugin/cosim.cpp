#include "cosim.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <set>

#include <fmt/format.h>

#include "controlled_vehicle.hpp"
#include "fleet.hpp"
#include "id_list.hpp"
#include "model/error.hpp"
#include "mpc/ipopt_interposition.hpp"
#include "run_config.hpp"
#include "solve_pool.hpp"
#include "sumo_session.hpp"

namespace advroad {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The solves run in parallel only where each controller's Ipopt keeps all its state
// to itself: with advroad's LDL^T (per-solver handles, ipopt_interposition.cpp). Ipopt
// 3.11's MUMPS interface counts its MPI initialisations in a static and sequential MUMPS
// is not documented as safe for concurrent instances: with it the solves stay serial.
int solve_threads(const RunSettings& settings, const MpcConfig& config) {
  if (config.linear_solver == LinearSolver::ldlt && mpc::ldlt_binding_in_effect()) return settings.threads;
  if (settings.threads != 1) fmt::print(stderr, "advroad: the solves run on one thread (linear solver MUMPS)\n");
  return 1;
}

class CoSimulation {
 public:
  CoSimulation(const Scenario& sc, const RunSettings& settings, sumo::SumoApi& api, CoSimResult& result)
      : sc_(sc), settings_(settings), api_(api), result_(result) {}

  // Bad input throws InputError before SUMO's first simulation step with the ego (a
  // fleet vehicle of another size than the car: when it departs).
  void run(const CoSimObserver& observer, const fs::path& sumo_out_dir) {
    const MpcConfig config = controller_config(sc_, settings_.terminal, settings_.horizon_s);
    result_.terminal = terminal_name(config.terminal);
    result_.horizon_s = config.horizon_s;
    const VehicleParams car = load_vehicle(sc_.ego.vehicle_file);
    const PlantParams plant_params = load_plant(sc_.ego.plant_file.empty() ? default_plant_file() : sc_.ego.plant_file);
    const FaultPolicy& faults = settings_.faults;
    const int seed = settings_.seed.value_or(sc_.seed);

    SumoSession session(api_, sumo_command(sc_, settings_.gui, seed, sumo_out_dir), sc_.file, sumo_out_dir);
    ControlledVehicle ego(api_, sc_, prepare_ego_vehicle(api_, sc_, car), config, car, plant_params, true);
    if (faults.solver_fault) ego.controller().set_fault_injection(*faults.solver_fault);
    ego.keep_records_in(result_.run.records);
    std::optional<Fleet> fleet;
    std::optional<SolvePool> pool;
    if (sc_.fleet.active()) {
      fleet.emplace(api_, sc_, seed, config, car, plant_params);
      fleet->check_type();
      pool.emplace(solve_threads(settings_, config));
    }
    result_.sumo_steps += ego.insert();
    ego.start(sc_.ego.depart_speed);
    const bool by_sumo = settings_.ego_by_sumo;
    result_.ego_by_sumo = by_sumo;
    if (by_sumo) {
      api_.set_speed_mode(sc_.ego.id, sumo::kDefaultSpeedMode);
      api_.set_lane_change_mode(sc_.ego.id, sumo::kDefaultLaneChangeMode);
    }

    const auto wall_start = Clock::now();
    std::set<std::string> others_seen;
    bool removed_by_fault = false;
    result_.outcome = RunOutcome::time_limit;
    std::vector<ControlledVehicle*> stepping;
    double sumo_ego_time = 0.0;  // the ego's time when SUMO drives it (no closed loop counts it)
    while ((by_sumo ? sumo_ego_time : ego.time()) < sc_.end.time_limit_s - 1e-9) {
      stepping.clear();
      if (!by_sumo) {
        if (!ego.sense()) {
          result_.outcome = RunOutcome::completed;
          break;
        }
        stepping.push_back(&ego);
      } else if (sumo_ego_at_end()) {
        result_.outcome = RunOutcome::completed;
        break;
      }
      if (fleet) {
        const std::vector<ControlledVehicle*> more = fleet->sense();
        stepping.insert(stepping.end(), more.begin(), more.end());
        pool->solve(stepping);
      } else if (!by_sumo) {
        ego.solve();
      }
      if (!by_sumo) {
        if (ego.error()) std::rethrow_exception(ego.error());
        const StepRecord& record = ego.finish();
        if (record.edge_margin < 0) {
          result_.outcome = RunOutcome::road_departure;
          result_.message = "the ego left its lane at s = " + std::to_string(record.s) + " m";
          break;
        }
      }
      if (fleet) fleet->finish({stepping.begin() + (by_sumo ? 0 : 1), stepping.end()});
      if (!by_sumo) ego.push();
      if (faults.remove_ego_at_s && api_.time() >= *faults.remove_ego_at_s - 1e-9 && !removed_by_fault) {
        ego.bridge().remove();
        removed_by_fault = true;
      }
      api_.step();
      ++result_.sumo_steps;
      sumo_ego_time += sc_.sumo.step_length;
      if (!check_traffic(others_seen, fleet ? &*fleet : nullptr)) break;
      result_.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
      if (observer && !result_.run.records.empty()) observer(result_.run.records.back(), result_);
    }
    result_.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    result_.background_vehicles = static_cast<int>(others_seen.size());
    const TrafficTally& tally = ego.tally();
    result_.red_light_entries = tally.red_light_entries;
    result_.yellow_entries = tally.yellow_entries;
    result_.cut_ins = tally.cut_ins;
    result_.min_gap_m = tally.min_gap_m;
    result_.min_time_headway_s = tally.min_time_headway_s;
    result_.min_ttc_s = tally.min_ttc_s;
    if (fleet) {
      result_.fleet = FleetSummary{fleet->rows(), fleet->skipped(), pool->threads(), std::nullopt};
      for (const FleetRow& row : result_.fleet->rows) result_.fleet_logs[row.id] = fleet->records(row.id);
      fleet_ids_ = fleet->ids();
    }
    session.close();
  }

  const std::set<std::string>& fleet_ids() const { return fleet_ids_; }

 private:
  // Collisions, teleports, the ego's fate, the fleet and the background traffic after
  // a step; false when the run must end (outcome and message set).
  bool check_traffic(std::set<std::string>& others_seen, Fleet* fleet) {
    const std::string& ego = sc_.ego.id;
    bool ego_hit = false;
    const std::vector<sumo::Collision> collisions = api_.collisions();
    for (const sumo::Collision& c : collisions) {
      const bool with_ego = c.collider == ego || c.victim == ego;
      ++(with_ego ? result_.collisions : result_.other_collisions);
      ego_hit = ego_hit || with_ego;
    }
    const auto teleporting = api_.teleporting_ids();
    result_.teleports += static_cast<int>(teleporting.size());
    if (ego_hit) return end(RunOutcome::collision, "SUMO reports a collision of the ego");
    if (contains(teleporting, ego)) return end(RunOutcome::teleport, "SUMO teleported the ego");
    const auto ids = api_.vehicle_ids();
    if (!contains(ids, ego)) {
      if (result_.ego_by_sumo && contains(api_.arrived_ids(), ego)) {  // its driver took it to its route's end
        result_.outcome = RunOutcome::completed;
        return false;
      }
      return end(RunOutcome::ego_removed, "SUMO removed the ego");
    }
    for (const std::string& id : ids) {
      if (id == ego) continue;
      others_seen.insert(id);
    }
    // Sampled once a second: enough to tell the traffic moves.
    if (result_.sumo_steps % 20 == 0)
      for (const std::string& id : ids)
        if (id != ego) result_.background_max_speed = std::max(result_.background_max_speed, api_.vehicle_speed(id));
    if (fleet) {
      fleet->after_step(collisions, teleporting, api_.arrived_ids(), ids);
      fleet->adopt(ids);
    }
    return true;
  }

  // With SUMO's driver on the ego: whether it has reached the scenario's end (end.edge
  // at end.pos by its front bumper, or beyond that edge); without end.edge its arrival
  // ends the run (check_traffic).
  bool sumo_ego_at_end() {
    if (sc_.end.edge.empty()) return false;
    const std::string lane = api_.vehicle_lane(sc_.ego.id);
    const std::string edge = lane.substr(0, lane.rfind('_'));
    if (edge == sc_.end.edge) {
      on_end_edge_ = true;
      return sc_.end.pos >= 0 && api_.vehicle_lane_position(sc_.ego.id) >= sc_.end.pos;
    }
    return on_end_edge_;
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
  std::set<std::string> fleet_ids_;
  bool on_end_edge_ = false;  // SUMO's driver has had the ego on end.edge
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
  if (result.fleet) result.fleet->network = read_network_figures(out_dir, sc.ego.id, sim.fleet_ids());
  write_run_outputs(sc, result, out_dir);
  return result;
}

CoSimResult run_scenario(const Scenario& sc, const RunSettings& settings, const CoSimObserver& observer) {
  const std::unique_ptr<sumo::SumoApi> api =
      settings.backend == sumo::Backend::traci ? sumo::make_traci_api() : sumo::make_libsumo_api();
  return run_scenario(sc, settings, *api, observer);
}

}  // namespace advroad
