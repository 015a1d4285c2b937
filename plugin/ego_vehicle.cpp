#include "ego_vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "model/config.hpp"
#include "model/error.hpp"
#include "id_list.hpp"

namespace advroad {
namespace {

constexpr const char* kEgoType = "advroad_ego";
// [m] a vType's length and width must match the car's this closely (SUMO keeps
// the values of the XML, which name centimetres at most).
constexpr double kSizeToleranceM = 1e-3;

// The scenario's vType, checked against the car: the MPC's model and the car SUMO
// sees must be the same size.
EgoVehicle scenario_type(sumo::SumoApi& api, const Scenario& sc, const VehicleParams& car) {
  const std::vector<std::string> types = api.type_ids();
  if (!contains(types, sc.ego.type))
    throw InputError(fmt::format("{}: ego.type '{}' is not a vType of the scenario's SUMO files (did you mean '{}'?)", sc.file,
                                 sc.ego.type, closest_name(sc.ego.type, types)));
  const double length = api.type_length(sc.ego.type), width = api.type_width(sc.ego.type);
  if (std::abs(length - car.length) > kSizeToleranceM || std::abs(width - car.width) > kSizeToleranceM)
    throw InputError(fmt::format("{}: ego.type '{}' is {:.3f} m long and {:.3f} m wide, the car of {} is {:.3f} m long and "
                                 "{:.3f} m wide: make them equal",
                                 sc.file, sc.ego.type, length, width, sc.ego.vehicle_file, car.length, car.width));
  return {sc.ego.type, api.type_vclass(sc.ego.type), {}};
}

EgoVehicle default_type(sumo::SumoApi& api, const Scenario& sc, const VehicleParams& car) {
  api.copy_type("DEFAULT_VEHTYPE", kEgoType);
  api.set_type_size(kEgoType, car.length, car.width);
  try {
    api.set_type_vclass(kEgoType, sc.ego.vclass);
  } catch (const sumo::SumoError& e) {
    throw InputError(sc.file + ": ego.vclass: this SUMO does not know vehicle class '" + sc.ego.vclass + "' (" + e.what() + ")");
  }
  return {kEgoType, sc.ego.vclass, {}};
}

void require_edge(const std::set<std::string>& known, const std::vector<std::string>& ids, const Scenario& sc,
                  const std::string& key, const std::string& edge) {
  if (!known.count(edge))
    throw InputError(fmt::format("{}: {}: edge '{}' is not in the network {} (did you mean '{}'?)", sc.file, key, edge,
                                 sc.sumo.net, closest_name(edge, ids)));
}

}  // namespace

std::vector<std::string> route_through(sumo::SumoApi& api, const std::string& from, const std::vector<std::string>& via,
                                       const std::string& to, const std::string& type, const std::string& vclass) {
  std::vector<std::string> stops{from};
  stops.insert(stops.end(), via.begin(), via.end());
  stops.push_back(to);
  std::vector<std::string> route{from};
  for (std::size_t i = 1; i < stops.size(); ++i) {
    const std::string no_route = fmt::format("SUMO's router finds no route for vehicle class '{}' from edge '{}' to edge '{}'",
                                             vclass, stops[i - 1], stops[i]);
    std::vector<std::string> piece;
    try {
      piece = api.find_route(stops[i - 1], stops[i], type);
    } catch (const sumo::SumoError& e) {  // e.g. no lane of the first edge allows the class
      throw InputError(no_route + " (" + e.what() + ")");
    }
    if (piece.empty()) throw InputError(no_route);
    // Each piece starts on the edge the last one ended on.
    route.insert(route.end(), piece.begin() + (piece.front() == route.back() ? 1 : 0), piece.end());
  }
  return route;
}

EgoVehicle prepare_ego_vehicle(sumo::SumoApi& api, const Scenario& sc, const VehicleParams& car) {
  EgoVehicle ego = sc.ego.type.empty() ? default_type(api, sc, car) : scenario_type(api, sc, car);
  if (!sc.ego.route.empty()) {
    ego.route = sc.ego.route;
    return ego;
  }
  const std::vector<std::string> ids = api.edge_ids();
  const std::set<std::string> known(ids.begin(), ids.end());
  require_edge(known, ids, sc, "ego.from", sc.ego.from);
  for (const std::string& edge : sc.ego.via) require_edge(known, ids, sc, "ego.via", edge);
  require_edge(known, ids, sc, "ego.to", sc.ego.to);
  try {
    ego.route = route_through(api, sc.ego.from, sc.ego.via, sc.ego.to, ego.type, ego.vclass);
  } catch (const InputError& e) {
    throw InputError(sc.file + ": ego.from/ego.to in " + sc.sumo.net + ": " + e.what());
  }
  return ego;
}

}  // namespace advroad
