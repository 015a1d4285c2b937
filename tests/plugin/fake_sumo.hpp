#pragma once
// An in-memory stand-in for SUMO: the network queries (for the lane walk and the
// lane-geometry conversion), and a simple simulation (time, the ego's insertion,
// moveToXY taken as given, moveTo with the driver moving the vehicle on through the
// next step, removal, scripted background vehicles, collisions and teleports) that
// run_scenario can be driven with.
#include <algorithm>
#include <functional>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <stdexcept>

#include "model/error.hpp"
#include "road/road.hpp"
#include "route_lanes.hpp"
#include "sumo_api.hpp"

namespace advroad::testing {

class FakeSumo final : public sumo::SumoApi {
 public:
  struct Lane {
    std::vector<sumo::Point> shape;
    double width = 3.0, speed = 13.89;
    std::vector<sumo::LaneLink> links;
    std::vector<std::string> allowed, disallowed;  // both empty: open to every class
    std::map<std::string, std::vector<std::string>> foes;  // to lane -> incoming lanes with right of way
    std::vector<std::string> internal_foes;
  };
  struct Type {
    double length = 5.0, width = 1.8;
    std::string vclass = "passenger";
  };
  struct Vehicle {
    sumo::Point front;
    double angle_deg = 0.0, speed = 0.0;
    std::string lane;
    double length = 4.52, decel = 4.5, emergency_decel = 9.0;
  };
  std::map<std::string, Lane> lanes;
  std::map<std::string, int> edges;  // edge id -> lane count
  std::map<std::string, std::vector<sumo::Point>> junctions;  // junction id -> its outline
  std::map<std::string, Type> types{{"DEFAULT_VEHTYPE", {}}};
  std::map<std::string, std::string> vehicle_types;  // vehicle id -> its type, as added (or placed with one)
  std::map<std::string, std::vector<std::string>> vehicle_routes;  // vehicle id -> its edges

  // The simulation.
  double step_length = 0.05;
  int steps = 0;
  std::vector<std::string> start_args;  // of the last start()
  bool is_running = false;
  int closes = 0;
  std::map<std::string, Vehicle> vehicles;            // in the simulation
  std::map<std::string, std::vector<std::string>> routes;
  // After step k (1-based): collisions as pairs (collider, victim, collider, ...), teleports.
  std::map<int, std::vector<std::string>> colliding_at, teleporting_at;
  int moves = 0;                                      // move_to_xy calls
  std::vector<std::pair<std::string, double>> move_tos;  // move_to calls: lane, position
  // Scripted per vehicle: the traffic lights ahead (the test keeps them current).
  std::map<std::string, std::vector<sumo::NextSignal>> next_signals;

  // Places a background vehicle with its front bumper `pos` along `lane` (now).
  void place(const std::string& id, const std::string& lane, double pos, double speed) {
    Vehicle v = at_position(lane, pos);
    v.speed = speed;
    vehicles[id] = v;
  }

  void add_lane(const std::string& edge, int index, std::vector<sumo::Point> shape, double speed = 13.89) {
    lanes[edge + "_" + std::to_string(index)] = {std::move(shape), 3.0, speed, {}, {}, {}, {}, {}};
    if (edge[0] != ':') edges[edge] = std::max(edges[edge], index + 1);
  }
  void link(const std::string& from, const std::string& to, const std::string& via = "", char state = 'M') {
    lanes.at(from).links.push_back({to, via, state});
  }

  sumo::Backend backend() const override { return sumo::Backend::libsumo; }
  void start(const std::vector<std::string>& args) override {
    start_args = args;
    is_running = true;
  }
  // A vehicle handed back to SUMO's driver (speed mode other than 0) at the end of its
  // route arrives in the next step.
  void step() override {
    ++steps;
    arrived_.clear();
    for (const std::string& id : handed_back_)
      if (vehicles.erase(id)) arrived_.push_back(id);
    handed_back_.clear();
    for (auto& [id, v] : pending_) vehicles[id] = v;
    pending_.clear();
    for (const auto& [id, pos] : driven_)
      if (auto it = vehicles.find(id); it != vehicles.end())
        put(it->second, it->second.lane, std::min(pos + it->second.speed * step_length, lane_length(it->second.lane)));
    driven_.clear();
  }
  // Writes the FCD file SUMO was asked for, as SUMO does when it closes.
  void close() override {
    if (!is_running) return;
    is_running = false;
    ++closes;
    for (std::size_t i = 0; i + 1 < start_args.size(); ++i)
      if (start_args[i] == "--fcd-output") std::ofstream(start_args[i + 1]) << "<fcd-export steps=\"" << steps << "\"/>\n";
  }
  bool running() const override { return is_running; }
  double time() override { return steps * step_length; }
  std::vector<std::string> edge_ids() override {
    std::vector<std::string> out;
    for (const auto& [id, n] : edges) out.push_back(id);
    return out;
  }
  // Internal edges are not in `edges`: their lanes are counted.
  int edge_lane_count(const std::string& edge) override {
    if (edge[0] != ':') return edges.at(edge);
    int n = 0;
    while (lanes.count(sumo::lane_id(edge, n))) ++n;
    return n;
  }
  std::vector<sumo::Point> lane_shape(const std::string& lane) override { return get(lane).shape; }
  std::vector<sumo::Point> junction_shape(const std::string& junction) override {
    auto it = junctions.find(junction);
    if (it == junctions.end()) throw sumo::SumoError("Junction '" + junction + "' is not known");
    return it->second;
  }
  double lane_width(const std::string& lane) override { return get(lane).width; }
  double lane_max_speed(const std::string& lane) override { return get(lane).speed; }
  double lane_length(const std::string& lane) override { return sumo::polyline_length(get(lane).shape); }
  std::vector<sumo::LaneLink> lane_links(const std::string& lane) override { return get(lane).links; }
  // As SUMO: an error for a connection the lane does not have.
  std::vector<std::string> lane_foes(const std::string& lane, const std::string& to_lane) override {
    const Lane& from = get(lane);
    if (std::none_of(from.links.begin(), from.links.end(), [&](const sumo::LaneLink& l) { return l.to_lane == to_lane; }))
      throw sumo::SumoError("No connection from lane '" + lane + "' to lane '" + to_lane + "'");
    auto it = from.foes.find(to_lane);
    return it == from.foes.end() ? std::vector<std::string>{} : it->second;
  }
  std::vector<std::string> lane_internal_foes(const std::string& lane) override { return get(lane).internal_foes; }
  std::vector<std::string> lane_allowed(const std::string& lane) override { return get(lane).allowed; }
  std::vector<std::string> lane_disallowed(const std::string& lane) override { return get(lane).disallowed; }
  // Fewest edges over the lanes' links, breadth first (SUMO's router weighs travel
  // time and the type's class; the tests' networks leave one way).
  std::vector<std::string> find_route(const std::string& from, const std::string& to, const std::string& type) override {
    type_of(type);
    if (!edges.count(from) || !edges.count(to)) throw sumo::SumoError("routing: unknown edge");
    std::map<std::string, std::string> came_from{{from, ""}};
    std::vector<std::string> frontier{from};
    while (!frontier.empty() && !came_from.count(to)) {
      std::vector<std::string> next;
      for (const std::string& edge : frontier)
        for (int i = 0; i < edges.at(edge); ++i)
          for (const sumo::LaneLink& l : get(sumo::lane_id(edge, i)).links) {
            const std::string target = l.to_lane.substr(0, l.to_lane.rfind('_'));
            if (came_from.emplace(target, edge).second) next.push_back(target);
          }
      frontier = next;
    }
    if (!came_from.count(to)) return {};
    std::vector<std::string> route;
    for (std::string e = to; !e.empty(); e = came_from.at(e)) route.insert(route.begin(), e);
    return route;
  }
  void add_route(const std::string& id, const std::vector<std::string>& edges) override { routes[id] = edges; }
  void copy_type(const std::string& from, const std::string& to) override { types[to] = type_of(from); }
  void set_type_size(const std::string& type, double length, double width) override {
    type_of(type).length = length;
    type_of(type).width = width;
  }
  std::vector<std::string> type_ids() override {
    std::vector<std::string> out;
    for (const auto& [id, t] : types) out.push_back(id);
    return out;
  }
  double type_length(const std::string& type) override { return type_of(type).length; }
  double type_width(const std::string& type) override { return type_of(type).width; }
  std::string type_vclass(const std::string& type) override { return type_of(type).vclass; }
  void set_type_vclass(const std::string& type, const std::string& vclass) override {
    if (vclass == "drone") throw sumo::SumoError("Unknown vehicle class '" + vclass + "'.");  // as SUMO 1.15
    type_of(type).vclass = vclass;
  }
  // Inserted in the next step with its front bumper depart_pos along the lane.
  void add_vehicle(const std::string& id, const std::string& route, const std::string& type, double depart_pos,
                   double depart_speed, int depart_lane) override {
    type_of(type);
    vehicle_types[id] = type;
    vehicle_routes[id] = routes.at(route);
    const std::string lane = sumo::lane_id(routes.at(route).front(), depart_lane);
    Vehicle v = at_position(lane, depart_pos);
    v.speed = depart_speed;
    pending_[id] = v;
  }
  std::vector<std::string> vehicle_ids() override {
    std::vector<std::string> out;
    for (const auto& [id, v] : vehicles) out.push_back(id);
    return out;
  }
  sumo::Point vehicle_front(const std::string& id) override { return vehicle(id).front; }
  double vehicle_angle_deg(const std::string& id) override { return vehicle(id).angle_deg; }
  double vehicle_speed(const std::string& id) override { return vehicle(id).speed; }
  std::string vehicle_lane(const std::string& id) override { return vehicle(id).lane; }
  int vehicle_lane_index(const std::string& id) override {
    const std::string& lane = vehicle(id).lane;
    return std::stoi(lane.substr(lane.rfind('_') + 1));
  }
  std::string vehicle_type(const std::string& id) override {
    vehicle(id);
    const auto it = vehicle_types.find(id);
    return it == vehicle_types.end() ? "DEFAULT_VEHTYPE" : it->second;
  }
  std::vector<std::string> vehicle_route(const std::string& id) override {
    vehicle(id);
    const auto it = vehicle_routes.find(id);
    return it == vehicle_routes.end() ? std::vector<std::string>{} : it->second;
  }
  void set_speed_mode(const std::string& id, int mode) override {
    vehicle(id);
    if (mode != 0) handed_back_.push_back(id);
  }
  void set_lane_change_mode(const std::string& id, int) override { vehicle(id); }
  void move_to_xy(const std::string& id, const std::string&, int, double x, double y, double angle_deg, int) override {
    Vehicle& v = vehicle(id);
    v.front = {x, y};
    v.angle_deg = angle_deg;
    ++moves;
  }
  // As SUMO: on `lane` at `pos`, heading along it; its driver moves it on by its speed
  // through the next step (along the lane, to at most its end).
  void move_to(const std::string& id, const std::string& lane, double pos) override {
    put(vehicle(id), lane, pos);
    driven_[id] = pos;
    move_tos.push_back({lane, pos});
  }
  void set_previous_speed(const std::string& id, double speed, double) override { vehicle(id).speed = speed; }
  void remove_vehicle(const std::string& id) override {
    vehicle(id);
    vehicles.erase(id);
  }
  std::vector<sumo::Collision> collisions() override {
    const std::vector<std::string> ids = scripted(colliding_at);
    std::vector<sumo::Collision> out;
    for (std::size_t i = 0; i + 1 < ids.size(); i += 2) out.push_back({ids[i], ids[i + 1]});
    return out;
  }
  std::vector<std::string> teleporting_ids() override { return scripted(teleporting_at); }
  std::vector<std::string> arrived_ids() override { return arrived_; }

  std::vector<std::string> lane_vehicle_ids(const std::string& lane) override {
    std::vector<std::string> out;
    for (const auto& [id, v] : vehicles)
      if (v.lane == lane) out.push_back(id);
    return out;
  }
  // The front bumper's foot on its lane's polyline.
  double vehicle_lane_position(const std::string& id) override {
    const Vehicle& v = vehicle(id);
    const std::vector<sumo::Point>& shape = get(v.lane).shape;
    double best = 1e300, best_pos = 0.0, along = 0.0;
    for (std::size_t i = 1; i < shape.size(); ++i) {
      const double dx = shape[i].x - shape[i - 1].x, dy = shape[i].y - shape[i - 1].y, l = std::hypot(dx, dy);
      const double t = std::clamp(((v.front.x - shape[i - 1].x) * dx + (v.front.y - shape[i - 1].y) * dy) / (l * l), 0.0, 1.0);
      const double dist = std::hypot(shape[i - 1].x + t * dx - v.front.x, shape[i - 1].y + t * dy - v.front.y);
      if (dist < best) best = dist, best_pos = along + t * l;
      along += l;
    }
    return best_pos;
  }
  double vehicle_length(const std::string& id) override { return vehicle(id).length; }
  double vehicle_decel(const std::string& id) override { return vehicle(id).decel; }
  double vehicle_emergency_decel(const std::string& id) override { return vehicle(id).emergency_decel; }
  double vehicle_min_gap(const std::string& id) override { return vehicle(id), 2.5; }
  std::vector<sumo::NextSignal> vehicle_next_signals(const std::string& id) override {
    auto it = next_signals.find(id);
    return it == next_signals.end() ? std::vector<sumo::NextSignal>{} : it->second;
  }
  std::pair<std::string, double> vehicle_leader(const std::string&, double) override { return {"", -1.0}; }

 private:
  const Lane& get(const std::string& lane) const {
    auto it = lanes.find(lane);
    if (it == lanes.end()) throw sumo::SumoError("no lane " + lane);
    return it->second;
  }
  Type& type_of(const std::string& type) {
    auto it = types.find(type);
    if (it == types.end()) throw sumo::SumoError("no vehicle type " + type);
    return it->second;
  }
  Vehicle& vehicle(const std::string& id) {
    auto it = vehicles.find(id);
    if (it == vehicles.end()) throw sumo::SumoError("no vehicle " + id);
    return it->second;
  }
  std::vector<std::string> scripted(const std::map<int, std::vector<std::string>>& at) const {
    auto it = at.find(steps);
    return it == at.end() ? std::vector<std::string>{} : it->second;
  }
  // A vehicle with its front bumper `pos` along `lane`, heading along it.
  Vehicle at_position(const std::string& lane, double pos) const {
    const std::vector<sumo::Point>& shape = get(lane).shape;
    Vehicle v{shape.front(), 0.0, 0.0, lane};
    double left = pos;
    for (std::size_t i = 1; i < shape.size(); ++i) {
      const double dx = shape[i].x - shape[i - 1].x, dy = shape[i].y - shape[i - 1].y, l = std::hypot(dx, dy);
      v.angle_deg = 90.0 - std::atan2(dy, dx) * 180.0 / std::numbers::pi;
      const double f = std::min(1.0, left / l);
      v.front = {shape[i - 1].x + f * dx, shape[i - 1].y + f * dy};
      if (left <= l) break;
      left -= l;
    }
    return v;
  }
  // Puts `v` (its speed and size kept) at `pos` along `lane`.
  void put(Vehicle& v, const std::string& lane, double pos) const {
    const Vehicle placed = at_position(lane, pos);
    v.front = placed.front;
    v.angle_deg = placed.angle_deg;
    v.lane = lane;
  }
  std::map<std::string, Vehicle> pending_;
  std::map<std::string, double> driven_;  // placed by move_to: lane position, moved on in the next step
  std::vector<std::string> handed_back_, arrived_;
};

// The road the plugin builds from a route's lanes, all of them.
inline Road road_of(sumo::RouteLanes& lanes) { return Road::from_polyline(lanes.read_until(1e9)); }

// The message of the InputError f throws; "" when it throws none.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace advroad::testing
