#include "cosim.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <set>
#include <sstream>
#include <thread>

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

// SUMO reports a refused start (a malformed network, say) in several lines of its own
// on stderr, libtraci its connection attempts on stdout. While SUMO starts, both go to
// a file, so that the error can be one line with SUMO's reason; after a good start the
// text is passed on to stderr. (An external sumo writes into a pipe of libtraci,
// whose reader thread echoes the lines on our stdout and stderr.)
class OutputToFile {
 public:
  explicit OutputToFile(const fs::path& file) : path_(file) {
    flush();
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) return;
    for (int i = 0; i < 2; ++i) {
      saved_[i] = ::dup(kFds[i]);
      if (saved_[i] >= 0) ::dup2(fd, kFds[i]);
    }
    ::close(fd);
  }
  ~OutputToFile() { restore(); }
  OutputToFile(const OutputToFile&) = delete;
  OutputToFile& operator=(const OutputToFile&) = delete;

  void restore() {
    flush();
    for (int i = 0; i < 2; ++i) {
      if (saved_[i] < 0) continue;
      ::dup2(saved_[i], kFds[i]);
      ::close(saved_[i]);
      saved_[i] = -1;
    }
  }
  std::string text() const {
    std::ifstream in(path_);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
  }

 private:
  // Only these two: fflush(nullptr) would also wait for the lock of libtraci's pipe
  // from sumo, held by its reader thread (a deadlock).
  static void flush() {
    std::cout.flush();
    std::cerr.flush();
    std::fflush(stdout);
    std::fflush(stderr);
  }
  static constexpr int kFds[2] = {STDOUT_FILENO, STDERR_FILENO};
  fs::path path_;
  int saved_[2] = {-1, -1};
};

// SUMO's error as one line: "Error: x\n In file 'f'\n At line 4" -> "x In file 'f' At
// line 4" (the first "Error:" line and its indented continuation; else every line).
std::string sumo_error_line(const std::string& text) {
  std::istringstream in(text);
  std::string out, all;
  bool in_error = false, found = false;
  for (std::string line; std::getline(in, line);) {
    const bool continuation = !line.empty() && (line[0] == ' ' || line[0] == '\t');
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const std::string trimmed = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    all += (all.empty() ? "" : " ") + trimmed;
    if (!found && trimmed.rfind("Error: ", 0) == 0) {
      found = in_error = true;
      out = trimmed.substr(7);
    } else if (in_error && continuation) {
      out += " " + trimmed;
    } else {
      in_error = false;
    }
  }
  return found ? out : all;
}

MpcConfig controller_config(const Scenario& sc, const RunSettings& settings) {
  MpcConfig config = load_mpc_config(sc.controller.config_file.empty() ? default_mpc_file() : sc.controller.config_file);
  // Errors name where the value came from: the command line or the scenario file.
  try {
    config.terminal = parse_terminal(settings.terminal.value_or(sc.controller.terminal));
  } catch (const InputError& e) {
    throw InputError((settings.terminal ? std::string("--terminal") : sc.file + ": controller.terminal") + ": " + e.what());
  }
  config.horizon_s = settings.horizon_s.value_or(sc.controller.horizon_s);
  if (sc.controller.lambda) config.adaptive_kmax.lambda = *sc.controller.lambda;
  if (!sc.controller.network_file.empty()) config.nndk.network_file = sc.controller.network_file;
  validate(config, settings.horizon_s ? "--horizon-s" : sc.file);
  if (std::abs(sc.sumo.step_length - config.ts) > 1e-12)
    throw InputError(sc.file + ": sumo.step_length " + std::to_string(sc.sumo.step_length) +
                     " must equal the controller's sampling time " + std::to_string(config.ts));
  return config;
}

std::vector<std::string> sumo_command(const Scenario& sc, const RunSettings& settings, int seed, const fs::path& sumo_out_dir) {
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
  if (sc.outputs.fcd) args.insert(args.end(), {"--fcd-output", (sumo_out_dir / "fcd.xml").string()});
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

  // Bad input throws InputError before SUMO's first simulation step with the ego.
  void run(const CoSimObserver& observer, const fs::path& sumo_out_dir) {
    const MpcConfig config = controller_config(sc_, settings_);
    result_.terminal = terminal_name(config.terminal);
    result_.horizon_s = config.horizon_s;
    const VehicleParams car = load_vehicle(sc_.ego.vehicle_file);
    const PlantParams plant_params = load_plant(sc_.ego.plant_file.empty() ? default_plant_file() : sc_.ego.plant_file);
    MpcController mpc(config, car);
    const TestHooks& hooks = settings_.test_hooks;
    if (hooks.fault) mpc.set_fault_injection(*hooks.fault);

    std::unique_ptr<sumo::SumoApi> api =
        settings_.backend == sumo::Backend::traci ? sumo::make_traci_api() : sumo::make_libsumo_api();
    if (!std::getenv("SUMO_HOME")) ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
    {
      const fs::path log = sumo_out_dir / "sumo-start.log";  // removed after the start
      OutputToFile capture(log);
      try {
        api->start(sumo_command(sc_, settings_, settings_.seed.value_or(sc_.seed), sumo_out_dir));
      } catch (const sumo::SumoError& e) {
        // An external sumo's messages reach us through libtraci's reader thread, which
        // may still be echoing them: wait (at most 2 s) for SUMO's last line.
        if (api->backend() == sumo::Backend::traci) {
          for (int i = 0; i < 40 && capture.text().find("Quitting (on error)") == std::string::npos; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        capture.restore();
        const std::string reason = sumo_error_line(capture.text());
        throw InputError(sc_.file + ": SUMO refused to start: " + (reason.empty() ? e.what() : reason));
      }
      capture.restore();
      std::cerr << capture.text();
      std::error_code ec;
      fs::remove(log, ec);
    }
    SumoCloser closer{*api};
    sumo::RouteLanes lanes = route_lanes(*api, car);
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
      if (hooks.remove_ego_at_s && api->time() >= *hooks.remove_ego_at_s - 1e-9 && !ego_removed_by_hook_) {
        api->remove_vehicle(sc_.ego.id);
        ego_removed_by_hook_ = true;
      }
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
  // The route's lanes in the network, each wide enough for the car; InputError naming
  // the scenario file and the edge or lane otherwise.
  sumo::RouteLanes route_lanes(sumo::SumoApi& api, const VehicleParams& car) const {
    try {
      sumo::RouteLanes lanes(api, sc_.ego.route, sc_.ego.lane);
      for (const sumo::LaneSpan& span : lanes.lanes()) {
        const double width = api.lane_width(span.lane);
        if (!(width > car.width)) {
          char msg[256];
          std::snprintf(msg, sizeof msg, "lane '%s' is %.2f m wide, narrower than the car (%.2f m, %s)", span.lane.c_str(),
                        width, car.width, sc_.ego.vehicle_file.c_str());
          throw InputError(msg);
        }
      }
      return lanes;
    } catch (const InputError& e) {
      throw InputError(sc_.file + ": ego.route in " + sc_.sumo.net + ": " + e.what());
    }
  }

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
  bool ego_removed_by_hook_ = false;
};

void write_outputs(const Scenario& sc, CoSimResult& result, const std::string& out_dir) {
  result.run.metrics = compute_metrics(result.run.records, result.outcome == "completed");
  const double sim_time = result.run.metrics.sim_time_s;
  result.real_time_factor = result.wall_time_s > 0 ? sim_time / result.wall_time_s : 0.0;
  write_log_csv((fs::path(out_dir) / "log.csv").string(), result.run.records);
  write_json((fs::path(out_dir) / "metrics.json").string(), cosim_metrics_json(sc, result));
}

// The nearest existing folder at or above `dir`; InputError when that is not a folder.
fs::path existing_ancestor(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  while (!p.empty() && !fs::exists(p) && p.has_relative_path()) p = p.parent_path();
  if (!fs::is_directory(p))
    throw InputError(dir.string() + ": output folder cannot be created: " + p.string() + " is not a folder");
  return p;
}

// SUMO's outputs are written here while it runs: a fresh hidden folder inside the
// nearest existing folder of the output path (so that moving them in is a rename on
// the same file system). Creating it is also the check that the output folder can be
// written, before anything runs. Removed with whatever it holds when it goes out of scope.
class StagingFolder {
 public:
  explicit StagingFolder(const fs::path& out_dir) {
    const fs::path base = existing_ancestor(out_dir);
    std::string name = (base / ".advroad-run-XXXXXX").string();
    if (!::mkdtemp(name.data()))
      throw InputError(out_dir.string() + ": output folder is not writable (" + base.string() + ": " + std::strerror(errno) + ")");
    path_ = name;
  }
  ~StagingFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  const fs::path& path() const { return path_; }

  // Moves every file into `dir` (created), replacing files of the same name.
  void move_into(const fs::path& dir) const {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw InputError(dir.string() + ": output folder cannot be created: " + ec.message());
    for (const fs::directory_entry& entry : fs::directory_iterator(path_)) {
      const fs::path target = dir / entry.path().filename();
      fs::rename(entry.path(), target, ec);
      if (ec) {  // another file system after all: copy
        fs::copy_file(entry.path(), target, fs::copy_options::overwrite_existing);
        fs::remove(entry.path());
      }
    }
  }

 private:
  fs::path path_;
};

std::optional<double> number_from_environment(const char* name) {
  const char* text = std::getenv(name);
  if (!text || !*text) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (*end != '\0' || !std::isfinite(value) || value < 0)
    throw InputError(std::string("test hook ") + name + "='" + text + "' must be a number >= 0");
  return value;
}

std::optional<FaultInjection> fault_from_environment(const char* name) {
  const char* text = std::getenv(name);
  if (!text || !*text) return std::nullopt;
  std::vector<long> fields;
  const char* p = text;
  for (;;) {
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(p, &end, 10);
    if (end == p || errno != 0 || value < 0 || value > 100000000) break;
    fields.push_back(value);
    p = end;
    if (*p != ',') break;
    ++p;
  }
  if (*p != '\0' || fields.size() < 2 || fields.size() > 3 || fields[1] < fields[0])
    throw InputError(std::string("test hook ") + name + "='" + text + "' must be FIRST,LAST[,MAX_ITER] with 0 <= FIRST <= LAST");
  FaultInjection fault;
  fault.first_step = static_cast<int>(fields[0]);
  fault.last_step = static_cast<int>(fields[1]);
  fault.max_iter = fields.size() == 3 ? static_cast<int>(fields[2]) : 0;
  return fault;
}

}  // namespace

TestHooks test_hooks_from_environment() {
  TestHooks hooks;
  hooks.fault = fault_from_environment("ADVROAD_TEST_FAULT");
  hooks.remove_ego_at_s = number_from_environment("ADVROAD_TEST_REMOVE_EGO_AT");
  return hooks;
}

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
  const StagingFolder staging(out_dir);  // InputError when the output folder cannot be written
  CoSimResult result;
  result.out_dir = out_dir;
  result.terminal = settings.terminal.value_or(sc.controller.terminal);
  result.horizon_s = settings.horizon_s.value_or(sc.controller.horizon_s);
  CoSimulation sim(sc, settings, result);
  try {
    sim.run(observer, staging.path());
  } catch (const InputError&) {
    throw;  // nothing written; the staging folder goes with its partial SUMO outputs
  } catch (const std::exception& e) {
    result.outcome = "error";
    result.message = e.what();
  }
  staging.move_into(out_dir);  // SUMO is closed: its outputs are complete
  write_outputs(sc, result, out_dir);
  return result;
}

}  // namespace advroad
