#include "scenario.hpp"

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
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  Scenario sc;
  sc.file = path;
  const fs::path base = fs::absolute(path).parent_path();
  FieldReader top(root, path);
  top.text("name", sc.name).section("sumo").section("ego").section("controller").section("end").section("traffic").section("outputs").integer("seed", sc.seed);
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
      .integer("lane", sc.ego.lane)
      .number("depart_pos", sc.ego.depart_pos)
      .number("depart_speed", sc.ego.depart_speed)
      .text("vehicle", sc.ego.vehicle_file)
      .text("plant", sc.ego.plant_file)
      .reject_unknown();
  sc.ego.route = string_list(child(ego, "route"), path, "ego.route");
  if (sc.ego.route.empty()) throw InputError(path + ": key 'ego.route' is required (a list of edge ids)");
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

  FieldReader(child(root, "outputs"), path + ": outputs").text("dir", sc.outputs.dir).boolean("fcd", sc.outputs.fcd).reject_unknown();
  sc.outputs.dir = resolve(base, sc.outputs.dir);
  return sc;
}

}  // namespace advroad
