#include "cosim.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <set>

#include "model/error.hpp"
#include "mpc/mpc_config.hpp"
#include "route_lanes.hpp"

namespace advroad {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kEgoType = "advroad_ego";
constexpr const char* kEgoRoute = "advroad_ego_route";

// Closes SUMO however the run ends, so FCD and other outputs are flushed.
struct SumoCloser {
  sumo::SumoApi& api;
  ~SumoCloser() {
    try {
      api.close();
    } catch (...) {
    }
  }
};

MpcConfig controller_config(const Scenario& sc, const RunSettings& settings) {
  MpcConfig config = load_mpc_config(sc.controller.config_file.empty() ? default_mpc_file() : sc.controller.config_file);
  config.terminal = parse_terminal(settings.terminal.value_or(sc.controller.terminal));
  config.horizon_s = settings.horizon_s.value_or(sc.controller.horizon_s);
  if (sc.controller.lambda) config.adaptive_kmax.lambda = *sc.controller.lambda;
  if (!sc.controller.network_file.empty()) config.nndk.network_file = sc.controller.network_file;
  validate(config, sc.file);
  if (std::abs(sc.sumo.step_length - config.ts) > 1e-12)
    throw InputError(sc.file + ": sumo.step_length " + std::to_string(sc.sumo.step_length) +
                     " must equal the controller's sampling time " + std::to_string(config.ts));
  return config;
}

std::vector<std::string> sumo_command(const Scenario& sc, const RunSettings& settings, int seed, const std::string& out_dir) {
  std::vector<std::string> args{settings.gui ? "sumo-gui" : "sumo", "-n", sc.sumo.net};
  auto joined = [](const std::vector<std::string>& files) {
    std::string out;
    for (const std::string& f : files) out += (out.empty() ? "" : ",") + f;
    return out;
  };
  if (!sc.sumo.routes.empty()) args.insert(args.end(), {"-r", joined(sc.sumo.routes)});
  if (!sc.sumo.additional.empty()) args.insert(args.end(), {"-a", joined(sc.sumo.additional)});
  args.insert(args.end(), {"--step-length", std::to_string(sc.sumo.step_length), "--seed", std::to_string(seed),
                           "--collision.action", "warn", "--collision.check-junctions", "true", "--no-step-log", "true",
                           "--duration-log.disable", "true", "--no-warnings", "true"});
  // The sublane model keeps the ego's lateral offset; without it SUMO snaps the
  // ego to the lane centre and d is lost.
  bool has_lateral = false;
  for (const std::string& a : sc.sumo.args) has_lateral = has_lateral || a == "--lateral-resolution";
  if (!has_lateral) args.insert(args.end(), {"--lateral-resolution", "0.8"});
  if (sc.outputs.fcd) args.insert(args.end(), {"--fcd-output", (fs::path(out_dir) / "fcd.xml").string()});
  if (settings.gui) args.insert(args.end(), {"--start", "true", "--quit-on-end", "true"});
  args.insert(args.end(), sc.sumo.args.begin(), sc.sumo.args.end());
  return args;
}

// How far ahead the road must be known: the horizon at the top speed plus the
// adaptive-kmax look-ahead (1.5 stopping distances from the horizon's end).
double needed_lookahead(double top_speed, const MpcConfig& config, const VehicleParams& car) {
  const double v = std::max(top_speed, 5.0);
  const double stop = 1.5 * v * v / car.a_comb_max;
  return v * config.horizon_s + config.adaptive_kmax.stop_distance_factor * stop + 50.0;
}

// SUMO: position of the front bumper, angle in degrees from north, clockwise.
Pose2 centre_from_sumo(const sumo::Point& front, double angle_deg, double length) {
  const double yaw = (90.0 - angle_deg) * std::numbers::pi / 180.0;
  return {front.x - 0.5 * length * std::cos(yaw), front.y - 0.5 * length * std::sin(yaw), yaw};
}

bool contains(const std::vector<std::string>& ids, const std::string& id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

class CoSimulation {
 public:
  CoSimulation(const Scenario& sc, const RunSettings& settings, CoSimResult& result)
      : sc_(sc), settings_(settings), result_(result) {}

  void run(const CoSimObserver& observer, const std::string& out_dir) {
    const MpcConfig config = controller_config(sc_, settings_);
    result_.terminal = terminal_name(config.terminal);
    result_.horizon_s = config.horizon_s;
    const VehicleParams car = load_vehicle(sc_.ego.vehicle_file);
    const PlantParams plant_params = load_plant(sc_.ego.plant_file.empty() ? default_plant_file() : sc_.ego.plant_file);
    MpcController mpc(config, car);

    std::unique_ptr<sumo::SumoApi> api =
        settings_.backend == sumo::Backend::traci ? sumo::make_traci_api() : sumo::make_libsumo_api();
    if (!std::getenv("SUMO_HOME")) ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
    try {
      api->start(sumo_command(sc_, settings_, settings_.seed.value_or(sc_.seed), out_dir));
    } catch (const sumo::SumoError& e) {
      throw InputError(sc_.file + ": SUMO refused to start: " + e.what());
    }
    SumoCloser closer{*api};
    sumo::RouteLanes lanes(*api, sc_.ego.route, sc_.ego.lane);
    const double end_s = end_position(lanes, car);

    insert_ego(*api, car);
    const Pose2 start = centre_from_sumo(api->vehicle_front(sc_.ego.id), api->vehicle_angle_deg(sc_.ego.id), car.length);
    Plant plant(plant_params, Plant::state_from_centre_pose(start, sc_.ego.depart_speed, plant_params));

    std::vector<PathPoint> points = lanes.read_until(needed_lookahead(0.0, config, car));
    while (!lanes.finished() && points.size() < 2) {
      auto more = lanes.read_until(lanes.length_read() + 50.0);
      points.insert(points.end(), more.begin(), more.end());
    }
    Road road = Road::from_polyline(points);
    ClosedLoop loop(mpc, plant, car, config.ts);

    const auto wall_start = Clock::now();
    std::set<std::string> others_seen;
    result_.outcome = "time_limit";
    while (loop.time() < sc_.end.time_limit_s - 1e-9) {
      // Grow the road ahead as it comes into view; forget what is far behind.
      const double ahead = needed_lookahead(std::max(lanes.max_speed(), plant.speed()), config, car);
      if (!lanes.finished() && road.length() - loop.progress() < ahead) {
        const auto more = lanes.read_until(loop.progress() + ahead + 200.0);
        road.extend(more);
        road.trim_before(loop.progress() - 200.0);
      }
      if (loop.measure(road).s >= end_s) {
        result_.outcome = "completed";
        break;
      }
      StepRecord record = loop.step(road);
      record.lane_id = api->vehicle_lane(sc_.ego.id);
      result_.run.records.push_back(record);
      if (record.edge_margin < 0) {
        result_.outcome = "road_departure";
        result_.message = "the ego left its lane at s = " + std::to_string(record.s) + " m";
        break;
      }
      push_pose(*api, plant, car);
      api->step();
      ++result_.sumo_steps;
      if (!check_traffic(*api, others_seen)) break;
      result_.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
      if (observer) observer(record, result_);
    }
    result_.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    result_.background_vehicles = static_cast<int>(others_seen.size());
    api->close();
  }

 private:
  double end_position(const sumo::RouteLanes& lanes, const VehicleParams& car) const {
    const double route_end = lanes.total_length() - car.length - 2.0;
    if (sc_.end.edge.empty()) return route_end;
    const double edge_start = lanes.distance_to_edge(sc_.end.edge);
    if (edge_start < 0) throw InputError(sc_.file + ": end.edge '" + sc_.end.edge + "' is not on the ego's route");
    return std::min(route_end, edge_start + std::max(0.0, sc_.end.pos));
  }

  void insert_ego(sumo::SumoApi& api, const VehicleParams& car) {
    api.copy_type("DEFAULT_VEHTYPE", kEgoType);
    api.set_type_size(kEgoType, car.length, car.width);
    api.add_route(kEgoRoute, sc_.ego.route);
    api.add_vehicle(sc_.ego.id, kEgoRoute, kEgoType, sc_.ego.depart_pos, sc_.ego.depart_speed, sc_.ego.lane);
    // Insertion happens in the next step, later if the spot is occupied.
    for (int i = 0; i < 200; ++i) {
      api.step();
      ++result_.sumo_steps;
      if (contains(api.vehicle_ids(), sc_.ego.id)) {
        api.set_speed_mode(sc_.ego.id, 0);        // the controller decides, not SUMO's driver
        api.set_lane_change_mode(sc_.ego.id, 0);
        return;
      }
    }
    throw InputError(sc_.file + ": SUMO did not insert the ego within 10 s (is the start of edge '" + sc_.ego.route.front() +
                     "' blocked?)");
  }

  void push_pose(sumo::SumoApi& api, const Plant& plant, const VehicleParams& car) {
    const Pose2 c = plant.centre_pose();
    const double x = c.x + 0.5 * car.length * std::cos(c.heading), y = c.y + 0.5 * car.length * std::sin(c.heading);
    double angle = 90.0 - c.heading * 180.0 / std::numbers::pi;
    angle = std::fmod(std::fmod(angle, 360.0) + 360.0, 360.0);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(angle)) throw PlantDiverged("non-finite ego pose, not sent to SUMO");
    api.move_to_xy(sc_.ego.id, "", 0, x, y, angle, 1);
    api.set_previous_speed(sc_.ego.id, plant.speed(), plant.longitudinal_acceleration());
  }

  // Collisions, teleports, the ego's fate and the background traffic after a step.
  bool check_traffic(sumo::SumoApi& api, std::set<std::string>& others_seen) {
    const auto colliding = api.colliding_ids();
    result_.collisions += static_cast<int>(colliding.size()) / 2 + static_cast<int>(colliding.size()) % 2;
    const auto teleporting = api.teleporting_ids();
    result_.teleports += static_cast<int>(teleporting.size());
    const std::string& ego = sc_.ego.id;
    if (contains(colliding, ego)) {
      result_.outcome = "collision";
      result_.message = "SUMO reports a collision of the ego at t = " + std::to_string(api.time()) + " s";
      return false;
    }
    if (contains(teleporting, ego)) {
      result_.outcome = "teleport";
      result_.message = "SUMO teleported the ego at t = " + std::to_string(api.time()) + " s";
      return false;
    }
    const auto ids = api.vehicle_ids();
    if (!contains(ids, ego)) {
      result_.outcome = "ego_removed";
      result_.message = "SUMO removed the ego at t = " + std::to_string(api.time()) + " s";
      return false;
    }
    for (const std::string& id : ids) {
      if (id == ego) continue;
      others_seen.insert(id);
    }
    // Sampled once a second: enough to tell the traffic moves.
    if (result_.sumo_steps % 20 == 0)
      for (const std::string& id : ids)
        if (id != ego) result_.background_max_speed = std::max(result_.background_max_speed, api.vehicle_speed(id));
    return true;
  }

  const Scenario& sc_;
  const RunSettings& settings_;
  CoSimResult& result_;
};

void write_outputs(const Scenario& sc, CoSimResult& result, const std::string& out_dir) {
  result.run.metrics = compute_metrics(result.run.records, result.outcome == "completed");
  const double sim_time = result.run.metrics.sim_time_s;
  result.real_time_factor = result.wall_time_s > 0 ? sim_time / result.wall_time_s : 0.0;
  write_log_csv((fs::path(out_dir) / "log.csv").string(), result.run.records);
  write_json((fs::path(out_dir) / "metrics.json").string(), cosim_metrics_json(sc, result));
}

}  // namespace

nlohmann::json cosim_metrics_json(const Scenario& sc, const CoSimResult& r) {
  nlohmann::json j = to_json(r.run.metrics);
  j["collisions"] = r.collisions;
  j["teleports"] = r.teleports;
  j["background_vehicles"] = r.background_vehicles;
  j["background_max_speed_mps"] = r.background_max_speed;
  j["sumo_steps"] = r.sumo_steps;
  j["real_time_factor"] = r.real_time_factor;
  j["wall_time_s"] = r.wall_time_s;
  j["scenario"] = sc.name;
  j["terminal"] = r.terminal;
  j["horizon_s"] = r.horizon_s;
  j["outcome"] = r.outcome;
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

CoSimResult run_scenario(const Scenario& sc, const RunSettings& settings, const CoSimObserver& observer) {
  const std::string out_dir = settings.out_dir.empty() ? (sc.outputs.dir.empty() ? "out/" + sc.name : sc.outputs.dir) : settings.out_dir;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) throw InputError(out_dir + ": output folder cannot be created: " + ec.message());
  {
    const fs::path probe = fs::path(out_dir) / ".advroad-write-test";
    std::FILE* f = std::fopen(probe.c_str(), "w");
    if (!f) throw InputError(out_dir + ": output folder is not writable");
    std::fclose(f);
    fs::remove(probe, ec);
  }
  CoSimResult result;
  result.out_dir = out_dir;
  result.terminal = settings.terminal.value_or(sc.controller.terminal);
  result.horizon_s = settings.horizon_s.value_or(sc.controller.horizon_s);
  CoSimulation sim(sc, settings, result);
  try {
    sim.run(observer, out_dir);
  } catch (const InputError& e) {
    result.outcome = "error";
    result.message = e.what();
    write_outputs(sc, result, out_dir);
    throw;
  } catch (const std::exception& e) {
    result.outcome = "error";
    result.message = e.what();
  }
  write_outputs(sc, result, out_dir);
  return result;
}

}  // namespace advroad
