// One adapter for both SUMO client libraries: compiled with ADVROAD_SUMO_TRACI for
// libtraci (an external sumo over TraCI), without it for libsumo (embedded).
#ifdef ADVROAD_SUMO_TRACI
#include <libsumo/libtraci.h>
namespace api = libtraci;
#define ADVROAD_BACKEND_CLASS TraciApi
#define ADVROAD_BACKEND_FACTORY make_traci_api
#define ADVROAD_BACKEND_KIND Backend::traci
#else
#include <libsumo/libsumo.h>
namespace api = libsumo;
#define ADVROAD_BACKEND_CLASS LibsumoApi
#define ADVROAD_BACKEND_FACTORY make_libsumo_api
#define ADVROAD_BACKEND_KIND Backend::libsumo
#endif

#include "sumo_api.hpp"

namespace advroad::sumo {
namespace {

// SUMO reports errors as libsumo::TraCIException / FatalTraCIError (both
// std::runtime_error); calls go through here so callers see one error type.
template <typename F>
auto guarded(const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {
    throw SumoError(std::string(what) + ": " + e.what());
  }
}

class ADVROAD_BACKEND_CLASS final : public SumoApi {
 public:
  ~ADVROAD_BACKEND_CLASS() override {
    try {
      close();
    } catch (...) {
    }
  }
  Backend backend() const override { return ADVROAD_BACKEND_KIND; }

  void start(const std::vector<std::string>& args) override {
    guarded("starting SUMO", [&] { api::Simulation::start(args); });
    running_ = true;
  }
  void step() override { guarded("SUMO step", [] { api::Simulation::step(); }); }
  void close() override {
    if (!running_) return;
    running_ = false;
    guarded("closing SUMO", [] { api::Simulation::close(); });
  }
  bool running() const override { return running_; }
  double time() override { return guarded("time", [] { return api::Simulation::getTime(); }); }

  std::vector<std::string> edge_ids() override { return guarded("edges", [] { return api::Edge::getIDList(); }); }
  int edge_lane_count(const std::string& edge) override {
    return guarded(("lanes of edge " + edge).c_str(), [&] { return api::Edge::getLaneNumber(edge); });
  }
  std::vector<Point> lane_shape(const std::string& lane) override {
    return guarded(("shape of lane " + lane).c_str(), [&] {
      std::vector<Point> out;
      for (const auto& p : api::Lane::getShape(lane).value) out.push_back({p.x, p.y});
      return out;
    });
  }
  std::vector<Point> junction_shape(const std::string& junction) override {
    return guarded(("shape of junction " + junction).c_str(), [&] {
      std::vector<Point> out;
      for (const auto& p : api::Junction::getShape(junction).value) out.push_back({p.x, p.y});
      return out;
    });
  }
  double lane_width(const std::string& lane) override {
    return guarded(("width of lane " + lane).c_str(), [&] { return api::Lane::getWidth(lane); });
  }
  double lane_max_speed(const std::string& lane) override {
    return guarded(("speed of lane " + lane).c_str(), [&] { return api::Lane::getMaxSpeed(lane); });
  }
  double lane_length(const std::string& lane) override {
    return guarded(("length of lane " + lane).c_str(), [&] { return api::Lane::getLength(lane); });
  }
  std::vector<LaneLink> lane_links(const std::string& lane) override {
    return guarded(("links of lane " + lane).c_str(), [&] {
      std::vector<LaneLink> out;
      for (const auto& c : api::Lane::getLinks(lane)) out.push_back({c.approachedLane, c.approachedInternal, c.state.empty() ? '?' : c.state[0]});
      return out;
    });
  }
  std::vector<std::string> lane_foes(const std::string& lane, const std::string& to_lane) override {
    return guarded(("foes of the link from lane " + lane + " to " + to_lane).c_str(),
                   [&] { return api::Lane::getFoes(lane, to_lane); });
  }
  std::vector<std::string> lane_internal_foes(const std::string& lane) override {
    return guarded(("internal foes of lane " + lane).c_str(), [&] { return api::Lane::getInternalFoes(lane); });
  }

  std::vector<std::string> lane_allowed(const std::string& lane) override {
    return guarded(("allowed classes of lane " + lane).c_str(), [&] { return api::Lane::getAllowed(lane); });
  }
  std::vector<std::string> lane_disallowed(const std::string& lane) override {
    return guarded(("disallowed classes of lane " + lane).c_str(), [&] { return api::Lane::getDisallowed(lane); });
  }
  std::vector<std::string> find_route(const std::string& from, const std::string& to, const std::string& type) override {
    return guarded(("routing from " + from + " to " + to).c_str(), [&] { return api::Simulation::findRoute(from, to, type).edges; });
  }

  void add_route(const std::string& id, const std::vector<std::string>& edges) override {
    guarded(("adding route " + id).c_str(), [&] { api::Route::add(id, edges); });
  }
  void copy_type(const std::string& from, const std::string& to) override {
    guarded(("copying vehicle type " + from).c_str(), [&] { api::VehicleType::copy(from, to); });
  }
  void set_type_size(const std::string& type, double length, double width) override {
    guarded(("sizing vehicle type " + type).c_str(), [&] {
      api::VehicleType::setLength(type, length);
      api::VehicleType::setWidth(type, width);
    });
  }
  std::vector<std::string> type_ids() override { return guarded("vehicle types", [] { return api::VehicleType::getIDList(); }); }
  double type_length(const std::string& type) override {
    return guarded(("length of vehicle type " + type).c_str(), [&] { return api::VehicleType::getLength(type); });
  }
  double type_width(const std::string& type) override {
    return guarded(("width of vehicle type " + type).c_str(), [&] { return api::VehicleType::getWidth(type); });
  }
  std::string type_vclass(const std::string& type) override {
    return guarded(("class of vehicle type " + type).c_str(), [&] { return api::VehicleType::getVehicleClass(type); });
  }
  void set_type_vclass(const std::string& type, const std::string& vclass) override {
    guarded(("class of vehicle type " + type).c_str(), [&] { api::VehicleType::setVehicleClass(type, vclass); });
  }
  void add_vehicle(const std::string& id, const std::string& route, const std::string& type, double depart_pos,
                   double depart_speed, int depart_lane) override {
    guarded(("adding vehicle " + id).c_str(), [&] {
      api::Vehicle::add(id, route, type, "now", std::to_string(depart_lane), std::to_string(depart_pos),
                        std::to_string(depart_speed));
    });
  }
  std::vector<std::string> vehicle_ids() override { return guarded("vehicles", [] { return api::Vehicle::getIDList(); }); }
  Point vehicle_front(const std::string& id) override {
    return guarded(("position of " + id).c_str(), [&] {
      const auto p = api::Vehicle::getPosition(id);
      return Point{p.x, p.y};
    });
  }
  double vehicle_angle_deg(const std::string& id) override {
    return guarded(("angle of " + id).c_str(), [&] { return api::Vehicle::getAngle(id); });
  }
  double vehicle_speed(const std::string& id) override {
    return guarded(("speed of " + id).c_str(), [&] { return api::Vehicle::getSpeed(id); });
  }
  std::string vehicle_lane(const std::string& id) override {
    return guarded(("lane of " + id).c_str(), [&] { return api::Vehicle::getLaneID(id); });
  }
  int vehicle_lane_index(const std::string& id) override {
    return guarded(("lane index of " + id).c_str(), [&] { return api::Vehicle::getLaneIndex(id); });
  }
  std::string vehicle_type(const std::string& id) override {
    return guarded(("type of " + id).c_str(), [&] { return api::Vehicle::getTypeID(id); });
  }
  std::vector<std::string> vehicle_route(const std::string& id) override {
    return guarded(("route of " + id).c_str(), [&] { return api::Vehicle::getRoute(id); });
  }
  void set_speed_mode(const std::string& id, int mode) override {
    guarded(("speed mode of " + id).c_str(), [&] { api::Vehicle::setSpeedMode(id, mode); });
  }
  void set_lane_change_mode(const std::string& id, int mode) override {
    guarded(("lane change mode of " + id).c_str(), [&] { api::Vehicle::setLaneChangeMode(id, mode); });
  }
  void move_to_xy(const std::string& id, const std::string& edge, int lane, double x, double y, double angle_deg,
                  int keep_route) override {
    guarded(("moving " + id).c_str(), [&] { api::Vehicle::moveToXY(id, edge, lane, x, y, angle_deg, keep_route); });
  }
  void move_to(const std::string& id, const std::string& lane, double pos) override {
    guarded(("moving " + id + " to lane " + lane).c_str(), [&] { api::Vehicle::moveTo(id, lane, pos); });
  }
  void set_previous_speed(const std::string& id, double speed, double acceleration) override {
    guarded(("previous speed of " + id).c_str(), [&] { api::Vehicle::setPreviousSpeed(id, speed, acceleration); });
  }
  void remove_vehicle(const std::string& id) override {
    guarded(("removing " + id).c_str(), [&] { api::Vehicle::remove(id); });
  }
  std::vector<Collision> collisions() override {
    return guarded("collisions", [] {
      std::vector<Collision> out;
      for (const auto& c : api::Simulation::getCollisions()) out.push_back({c.collider, c.victim});
      return out;
    });
  }
  std::vector<std::string> lane_vehicle_ids(const std::string& lane) override {
    return guarded(("vehicles on lane " + lane).c_str(), [&] { return api::Lane::getLastStepVehicleIDs(lane); });
  }
  double vehicle_lane_position(const std::string& id) override {
    return guarded(("lane position of " + id).c_str(), [&] { return api::Vehicle::getLanePosition(id); });
  }
  double vehicle_length(const std::string& id) override {
    return guarded(("length of " + id).c_str(), [&] { return api::Vehicle::getLength(id); });
  }
  double vehicle_decel(const std::string& id) override {
    return guarded(("decel of " + id).c_str(), [&] { return api::Vehicle::getDecel(id); });
  }
  double vehicle_emergency_decel(const std::string& id) override {
    return guarded(("emergency decel of " + id).c_str(), [&] { return api::Vehicle::getEmergencyDecel(id); });
  }
  double vehicle_min_gap(const std::string& id) override {
    return guarded(("min gap of " + id).c_str(), [&] { return api::Vehicle::getMinGap(id); });
  }
  std::vector<NextSignal> vehicle_next_signals(const std::string& id) override {
    return guarded(("next traffic lights of " + id).c_str(), [&] {
      std::vector<NextSignal> out;
      for (const auto& t : api::Vehicle::getNextTLS(id)) out.push_back({t.id, t.tlIndex, t.dist, t.state});
      return out;
    });
  }
  std::pair<std::string, double> vehicle_leader(const std::string& id, double distance) override {
    return guarded(("leader of " + id).c_str(), [&] { return api::Vehicle::getLeader(id, distance); });
  }
  std::vector<std::string> teleporting_ids() override {
    return guarded("teleports", [] { return api::Simulation::getStartingTeleportIDList(); });
  }
  std::vector<std::string> arrived_ids() override { return guarded("arrivals", [] { return api::Simulation::getArrivedIDList(); }); }

 private:
  bool running_ = false;
};

}  // namespace

std::unique_ptr<SumoApi> ADVROAD_BACKEND_FACTORY() { return std::make_unique<ADVROAD_BACKEND_CLASS>(); }

}  // namespace advroad::sumo
