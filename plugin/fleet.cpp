#include "fleet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "model/config.hpp"
#include "model/error.hpp"

namespace advroad {
namespace {

// [m] a vType's length and width must match the car's this closely (as the ego's).
constexpr double kSizeToleranceM = 1e-3;

bool same_size(sumo::SumoApi& api, const std::string& type, const VehicleParams& car) {
  return std::abs(api.type_length(type) - car.length) <= kSizeToleranceM &&
         std::abs(api.type_width(type) - car.width) <= kSizeToleranceM;
}

// "<what> is 6.000 m long and 2.200 m wide, the car of <vehicle file> is ...".
std::string size_mismatch(sumo::SumoApi& api, const Scenario& sc, const std::string& what, const std::string& type,
                          const VehicleParams& car) {
  return fmt::format("{}: {} is {:.3f} m long and {:.3f} m wide, the car of {} is {:.3f} m long and {:.3f} m wide: make "
                     "them equal",
                     sc.file, what, api.type_length(type), api.type_width(type), sc.ego.vehicle_file, car.length, car.width);
}

}  // namespace

double fleet_hash(const std::string& id, int seed) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the id, then the seed
  const auto mix_byte = [&](unsigned char c) { h = (h ^ c) * 1099511628211ull; };
  for (const char c : id) mix_byte(static_cast<unsigned char>(c));
  for (int i = 0; i < 4; ++i) mix_byte(static_cast<unsigned char>(static_cast<std::uint32_t>(seed) >> (8 * i)));
  h ^= h >> 33;  // splitmix64's finaliser: FNV's low bits alone are poorly spread
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

Fleet::Fleet(sumo::SumoApi& api, const Scenario& sc, int seed, const MpcConfig& config, const VehicleParams& car,
             const PlantParams& plant)
    : api_(api), sc_(sc), seed_(seed), config_(config), car_(car), plant_(plant) {
  seen_.insert(sc.ego.id);
}

Fleet::~Fleet() = default;

void Fleet::check_type() {
  const std::string& type = sc_.fleet.type;
  if (type.empty()) return;
  const std::vector<std::string> types = api_.type_ids();
  if (std::find(types.begin(), types.end(), type) == types.end())
    throw InputError(fmt::format("{}: fleet.type '{}' is not a vType of the scenario's SUMO files (did you mean '{}'?)",
                                 sc_.file, type, closest_name(type, types)));
  if (!same_size(api_, type, car_)) throw InputError(size_mismatch(api_, sc_, "fleet.type '" + type + "'", type, car_));
}

bool Fleet::selects(const std::string& id) {
  const std::string type = api_.vehicle_type(id);
  if (!sc_.fleet.type.empty() && type == sc_.fleet.type) return true;
  if (!(sc_.fleet.share > 0.0) || api_.type_vclass(type) != "passenger") return false;
  if (!(fleet_hash(id, seed_) < sc_.fleet.share)) return false;
  if (!same_size(api_, type, car_))
    throw InputError(size_mismatch(api_, sc_, "fleet.share: vehicle '" + id + "' of vType '" + type + "'", type, car_));
  return true;
}

void Fleet::adopt(const std::vector<std::string>& ids) {
  for (const std::string& id : ids)
    if (seen_.insert(id).second && selects(id)) take_over(id);
}

void Fleet::take_over(const std::string& id) {
  const std::string lane = api_.vehicle_lane(id);
  std::vector<std::string> route = api_.vehicle_route(id);
  const std::string edge = lane.substr(0, lane.rfind('_'));
  const auto on = std::find(route.begin(), route.end(), edge);
  if (lane.empty() || lane.front() == ':' || on == route.end()) {  // inside a junction: not where a road starts
    ++skipped_;
    fmt::print(stderr, "fleet: {} is on lane '{}', not at the start of a route edge: SUMO keeps driving it\n", id, lane);
    return;
  }
  route.erase(route.begin(), on);
  Scenario view = sc_;
  view.ego.id = id;
  view.ego.route = route;
  view.ego.from.clear();
  view.ego.to.clear();
  view.ego.via.clear();
  view.ego.type = api_.vehicle_type(id);
  view.ego.lane = api_.vehicle_lane_index(id);
  view.end = Scenario::End{};
  view.end.time_limit_s = sc_.end.time_limit_s;
  EgoVehicle vehicle{view.ego.type, api_.type_vclass(view.ego.type), route};
  std::unique_ptr<ControlledVehicle> driven;
  try {
    driven = std::make_unique<ControlledVehicle>(api_, view, vehicle, config_, car_, plant_, false);
  } catch (const InputError& e) {  // a route the controller cannot drive (a lane change on a short edge, a narrow lane)
    ++skipped_;
    fmt::print(stderr, "fleet: SUMO keeps driving {}: {}\n", id, e.what());
    return;
  }
  driven->start(api_.vehicle_speed(id), api_.vehicle_lane_position(id), true);
  FleetRow row;
  row.id = id;
  row.depart_s = api_.time();
  rows_[id] = row;
  order_.push_back(id);
  driving_[id] = std::move(driven);
}

std::vector<ControlledVehicle*> Fleet::sense() {
  std::vector<ControlledVehicle*> stepping;
  std::vector<std::string> at_end;
  for (auto& [id, v] : driving_) (v->sense() ? stepping.push_back(v.get()) : at_end.push_back(id));
  for (const std::string& id : at_end) release(id, "route-end", true);
  return stepping;
}

void Fleet::finish(const std::vector<ControlledVehicle*>& stepped) {
  std::vector<std::pair<std::string, std::string>> failed;  // id, message
  for (ControlledVehicle* v : stepped) {
    try {
      if (v->error()) std::rethrow_exception(v->error());
      v->finish();
      v->push();
    } catch (const std::exception& e) {
      failed.emplace_back(v->id(), e.what());
    }
  }
  for (const auto& [id, message] : failed) {
    fmt::print(stderr, "fleet: {} handed back to SUMO: {}\n", id, message);
    rows_[id].message = message;
    release(id, "error", true);
  }
}

void Fleet::after_step(const std::vector<sumo::Collision>& collisions, const std::vector<std::string>& teleporting,
                       const std::vector<std::string>& arrived, const std::vector<std::string>& ids) {
  std::set<std::string> collided;
  for (const sumo::Collision& c : collisions)
    for (const std::string& id : {c.collider, c.victim})
      if (driving_.count(id)) {
        ++rows_[id].collisions;
        collided.insert(id);
      }
  for (const std::string& id : collided) release(id, "collision", true);
  for (const std::string& id : teleporting)
    if (driving_.count(id)) release(id, "teleport", true);
  for (const std::string& id : arrived)
    if (const auto row = rows_.find(id); row != rows_.end()) row->second.arrive_s = api_.time();
  const std::set<std::string> present(ids.begin(), ids.end());
  std::vector<std::string> gone;
  for (const auto& [id, v] : driving_)
    if (!present.count(id)) gone.push_back(id);
  for (const std::string& id : gone) release(id, rows_[id].arrive_s ? "route-end" : "removed", false);
}

void Fleet::release(const std::string& id, const std::string& end, bool hand_to_sumo) {
  const auto it = driving_.find(id);
  if (it == driving_.end()) return;
  ControlledVehicle& v = *it->second;
  if (hand_to_sumo) {
    try {
      api_.set_speed_mode(id, sumo::kDefaultSpeedMode);
      api_.set_lane_change_mode(id, sumo::kDefaultLaneChangeMode);
    } catch (const sumo::SumoError&) {  // already out of the network (a collision's teleport)
    }
  }
  FleetRow& row = rows_[id];
  row.end = end;
  row.tally = v.tally();
  logs_[id] = std::move(v.records());
  driving_.erase(it);
}

std::vector<FleetRow> Fleet::rows() {
  std::vector<FleetRow> out;
  for (const std::string& id : order_) {
    FleetRow row = rows_.at(id);
    const auto driving = driving_.find(id);
    if (driving != driving_.end()) row.tally = driving->second->tally();
    const std::vector<StepRecord>& steps = records(id);
    row.steps = static_cast<int>(steps.size());
    if (!steps.empty()) row.metrics = compute_metrics(steps, row.end == "route-end");
    out.push_back(row);
  }
  return out;
}

const std::vector<StepRecord>& Fleet::records(const std::string& id) {
  const auto driving = driving_.find(id);
  return driving != driving_.end() ? driving->second->records() : logs_.at(id);
}

}  // namespace advroad
