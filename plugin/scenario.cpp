#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "model/config.hpp"
#include "model/data_dir.hpp"
#include "model/error.hpp"
#include "model/vehicle.hpp"

namespace advroad {
namespace {

namespace fs = std::filesystem;

std::string resolve(const fs::path& base, const std::string& path) {
  if (path.empty()) return path;
  const fs::path p(path);
  return (p.is_absolute() ? p : (base / p)).lexically_normal().string();
}

// outputs.dir. A scenario in the data folder (a bundled one, or installed in
// <prefix>/share/advroad where users may not write) writes where its relative dir
// points when the data folder's layout is laid over the current folder: city.yaml's
// ../out/city is ./out/city. Any other scenario's dir is relative to its file.
std::string resolve_output_dir(const fs::path& base, const std::string& dir) {
  const std::string beside = resolve(base, dir);
  if (dir.empty() || fs::path(dir).is_absolute()) return beside;
  std::error_code ec;
  const fs::path data = fs::weakly_canonical(fs::absolute(data_dir()), ec);
  if (ec) return beside;
  const fs::path scenario_in_data = fs::weakly_canonical(base, ec).lexically_relative(data);
  if (ec || scenario_in_data.empty() || *scenario_in_data.begin() == "..") return beside;
  const fs::path in_data = fs::weakly_canonical(beside, ec).lexically_relative(data);
  const fs::path cwd = fs::current_path();
  // A dir that leaves the data folder: relative to the current folder as written.
  if (ec || in_data.empty() || *in_data.begin() == "..") return (cwd / dir).lexically_normal().string();
  return (cwd / in_data).lexically_normal().string();
}

std::vector<std::string> string_list(const YAML::Node& node, const std::string& origin, const std::string& key) {
  std::vector<std::string> out;
  if (!node.IsDefined() || node.IsNull()) return out;
  if (node.IsScalar()) return {node.Scalar()};
  if (!node.IsSequence()) throw InputError(origin + ": key '" + key + "' must be a string or a list of strings");
  for (const auto& item : node) {
    if (!item.IsScalar()) throw InputError(origin + ": key '" + key + "' must list strings");
    out.push_back(item.Scalar());
  }
  return out;
}

// node[key] that is safe on a missing section (yaml-cpp throws on invalid nodes).
YAML::Node child(const YAML::Node& node, const char* key) {
  if (!node.IsDefined() || !node.IsMap()) return YAML::Node();
  return node[key];
}

void require_file(const std::string& origin, const std::string& key, const std::string& path) {
  // The error_code overload: a name the file system refuses (too long, say) is bad
  // input too, not a filesystem_error.
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw InputError(origin + ": " + key + " file not found: " + path + (ec ? " (" + ec.message() + ")" : ""));
  }
}

void read_traffic(const YAML::Node& node, const std::string& path, Scenario::Traffic& traffic) {
  using LeaderDecel = Scenario::Traffic::LeaderDecel;
  std::string leader_decel;
  FieldReader(node, path + ": traffic")
      .text("leader_decel", leader_decel)
      .number("comfort_decel", traffic.comfort_decel)
      .number("standstill_gap_m", traffic.standstill_gap_m)
      .number("yield_gap_s", traffic.yield_gap_s)
      .reject_unknown();
  if (leader_decel.empty() || leader_decel == "emergency") {
    traffic.leader_decel = LeaderDecel::emergency;
  } else if (leader_decel == "decel") {
    traffic.leader_decel = LeaderDecel::decel;
  } else {
    char* end = nullptr;
    const double value = std::strtod(leader_decel.c_str(), &end);
    if (end == leader_decel.c_str() || *end != '\0' || !(value > 0) || !std::isfinite(value))
      throw InputError(path + ": traffic.leader_decel must be 'emergency', 'decel' or a deceleration > 0 [m/s^2], not '" +
                       leader_decel + "'");
    traffic.leader_decel = LeaderDecel::fixed;
    traffic.leader_decel_mps2 = value;
  }
  if (!(traffic.comfort_decel > 0) || !std::isfinite(traffic.comfort_decel))
    throw InputError(path + ": traffic.comfort_decel must be a deceleration > 0 [m/s^2]");
  if (!(traffic.standstill_gap_m >= 0) || !std::isfinite(traffic.standstill_gap_m))
    throw InputError(path + ": traffic.standstill_gap_m must be a gap >= 0 [m]");
  if (!(traffic.yield_gap_s >= 0) || !std::isfinite(traffic.yield_gap_s))
    throw InputError(path + ": traffic.yield_gap_s must be a time gap >= 0 [s]");
}

// The ego's route (given, or origin and destination for SUMO's router) and vehicle
// (a class, or a vType): each pair of alternatives exclusive.
void read_ego_route_and_vehicle(const YAML::Node& ego, const std::string& path, Scenario::Ego& out) {
  out.route = string_list(child(ego, "route"), path, "ego.route");
  out.via = string_list(child(ego, "via"), path, "ego.via");
  const bool routed = !out.from.empty() || !out.to.empty() || !out.via.empty();
  if (!out.route.empty() && routed)
    throw InputError(path + ": ego.route and ego.from/ego.to/ego.via exclude each other: give the edges (ego.route) or "
                     "the origin and destination for SUMO's router (ego.from, ego.to)");
  if (out.route.empty() && !routed)
    throw InputError(path + ": key 'ego.route' is required (a list of edge ids), or ego.from and ego.to");
  if (routed && out.from.empty()) throw InputError(path + ": ego.from is required with ego.to and ego.via (the edge the ego starts on)");
  if (routed && out.to.empty()) throw InputError(path + ": ego.to is required with ego.from (the edge the ego drives to)");
  const bool has_vclass = child(ego, "vclass").IsDefined();
  if (has_vclass && !out.type.empty())
    throw InputError(path + ": ego.vclass and ego.type exclude each other: the vType's own vClass applies");
  const std::vector<std::string>& classes = sumo_vehicle_classes();
  if (std::find(classes.begin(), classes.end(), out.vclass) == classes.end())
    throw InputError(path + ": ego.vclass: unknown SUMO vehicle class '" + out.vclass + "' (did you mean '" +
                     closest_name(out.vclass, classes) + "'?)");
}

void read_fleet(const YAML::Node& node, const std::string& path, Scenario::Fleet& fleet) {
  if (!node.IsDefined() || node.IsNull()) return;
  FieldReader(node, path + ": fleet").text("type", fleet.type).number("share", fleet.share).reject_unknown();
  if (!(fleet.share >= 0.0 && fleet.share <= 1.0))
    throw InputError(path + ": fleet.share must be a fraction in [0, 1], not " + std::to_string(fleet.share));
  if (fleet.type.empty() && !child(node, "share").IsDefined())
    throw InputError(path + ": fleet needs a vType (fleet.type) or a share (fleet.share)");
  fleet.enabled = true;
}

}  // namespace

const std::vector<std::string>& sumo_vehicle_classes() {
  static const std::vector<std::string> names{
      "ignoring",  "private",   "emergency", "authority",  "army",       "vip",      "pedestrian", "passenger", "hov",
      "taxi",      "bus",       "coach",     "delivery",   "truck",      "trailer",  "motorcycle", "moped",     "bicycle",
      "evehicle",  "tram",      "rail_urban", "rail",      "rail_electric", "rail_fast", "ship",    "container", "cable_car",
      "subway",    "aircraft",  "wheelchair", "scooter",   "drone",      "custom1",  "custom2"};
  return names;
}

Scenario load_scenario(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  Scenario sc;
  sc.file = path;
  const fs::path base = fs::absolute(path).parent_path();
  FieldReader top(root, path);
  top.text("name", sc.name).section("sumo").section("ego").section("controller").section("end").section("traffic").section("fleet").section("road").section("outputs").integer("seed", sc.seed);
  top.reject_unknown();
  if (sc.name.empty()) throw InputError(path + ": key 'name' is required");

  const YAML::Node sumo = child(root, "sumo");
  FieldReader(sumo, path + ": sumo")
      .text("net", sc.sumo.net)
      .section("routes")
      .section("additional")
      .number("step_length", sc.sumo.step_length)
      .section("args")
      .reject_unknown();
  if (sc.sumo.net.empty()) throw InputError(path + ": key 'sumo.net' is required");
  sc.sumo.net = locate_generated_file(resolve(base, sc.sumo.net));  // the bundled nets are built in the build tree
  require_file(path, "sumo.net", sc.sumo.net);
  for (const std::string& r : string_list(child(sumo, "routes"), path, "sumo.routes")) sc.sumo.routes.push_back(resolve(base, r));
  for (const std::string& r : string_list(child(sumo, "additional"), path, "sumo.additional")) sc.sumo.additional.push_back(resolve(base, r));
  for (const std::string& r : sc.sumo.routes) require_file(path, "sumo.routes", r);
  for (const std::string& r : sc.sumo.additional) require_file(path, "sumo.additional", r);
  sc.sumo.args = string_list(child(sumo, "args"), path, "sumo.args");
  if (!(sc.sumo.step_length > 0)) throw InputError(path + ": sumo.step_length must be > 0");

  const YAML::Node ego = child(root, "ego");
  FieldReader(ego, path + ": ego")
      .text("id", sc.ego.id)
      .section("route")
      .text("from", sc.ego.from)
      .text("to", sc.ego.to)
      .section("via")
      .text("vclass", sc.ego.vclass)
      .text("type", sc.ego.type)
      .integer("lane", sc.ego.lane)
      .number("depart_pos", sc.ego.depart_pos)
      .number("depart_speed", sc.ego.depart_speed)
      .text("vehicle", sc.ego.vehicle_file)
      .text("plant", sc.ego.plant_file)
      .reject_unknown();
  read_ego_route_and_vehicle(ego, path, sc.ego);
  if (sc.ego.depart_pos < 0) throw InputError(path + ": ego.depart_pos must be >= 0");
  if (sc.ego.depart_speed < 0) throw InputError(path + ": ego.depart_speed must be >= 0");
  sc.ego.vehicle_file = sc.ego.vehicle_file.empty() ? default_vehicle_file() : resolve(base, sc.ego.vehicle_file);
  require_file(path, "ego.vehicle", sc.ego.vehicle_file);
  sc.ego.plant_file = resolve(base, sc.ego.plant_file);
  if (!sc.ego.plant_file.empty()) require_file(path, "ego.plant", sc.ego.plant_file);

  double lambda = NAN;
  FieldReader(child(root, "controller"), path + ": controller")
      .text("terminal", sc.controller.terminal)
      .number("horizon_s", sc.controller.horizon_s)
      .number("long_horizon_s", sc.controller.long_horizon_s)
      .text("config", sc.controller.config_file)
      .number("lambda", lambda)
      .text("network", sc.controller.network_file)
      .reject_unknown();
  if (!std::isnan(lambda)) sc.controller.lambda = lambda;
  if (!(sc.controller.long_horizon_s > 0) || !std::isfinite(sc.controller.long_horizon_s))
    throw InputError(path + ": controller.long_horizon_s must be a positive number of seconds");
  sc.controller.config_file = resolve(base, sc.controller.config_file);
  if (!sc.controller.config_file.empty()) require_file(path, "controller.config", sc.controller.config_file);
  sc.controller.network_file = resolve(base, sc.controller.network_file);
  if (!sc.controller.network_file.empty()) require_file(path, "controller.network", sc.controller.network_file);

  FieldReader(child(root, "end"), path + ": end")
      .text("edge", sc.end.edge)
      .number("pos", sc.end.pos)
      .number("time_limit_s", sc.end.time_limit_s)
      .reject_unknown();
  if (!(sc.end.time_limit_s > 0)) throw InputError(path + ": end.time_limit_s must be > 0");

  read_traffic(child(root, "traffic"), path, sc.traffic);

  read_fleet(child(root, "fleet"), path, sc.fleet);

  FieldReader(child(root, "road"), path + ": road")
      .number("e_max_m", sc.road.e_max_m)
      .number("junction_e_max_m", sc.road.junction_e_max_m)
      .number("lane_change_s", sc.road.lane_change_s)
      .number("lane_change_min_m", sc.road.lane_change_min_m)
      .reject_unknown();
  if (!(std::isfinite(sc.road.lane_change_s) && sc.road.lane_change_s >= 2))
    throw InputError(path + ": road.lane_change_s must be a number of seconds >= 2");
  if (!(std::isfinite(sc.road.lane_change_min_m) && sc.road.lane_change_min_m > 0))
    throw InputError(path + ": road.lane_change_min_m must be a number of metres > 0");
  if (!(std::isfinite(sc.road.e_max_m) && sc.road.e_max_m >= 0))
    throw InputError(path + ": road.e_max_m must be a number of metres >= 0");
  if (!(std::isfinite(sc.road.junction_e_max_m) && sc.road.junction_e_max_m >= 0))
    throw InputError(path + ": road.junction_e_max_m must be a number of metres >= 0");

  FieldReader(child(root, "outputs"), path + ": outputs").text("dir", sc.outputs.dir).boolean("fcd", sc.outputs.fcd).reject_unknown();
  sc.outputs.dir = resolve_output_dir(base, sc.outputs.dir);
  return sc;
}

}  // namespace advroad
