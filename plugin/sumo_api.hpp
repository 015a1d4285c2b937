#pragma once
// The part of SUMO's C++ API the co-simulation uses, behind one interface so the
// same plugin code drives an embedded SUMO (libsumo, the default) or an external
// sumo / sumo-gui over TraCI (libtraci). Both libraries expose the same API in
// different namespaces; sumo_backend.cpp is compiled once for each.
//
// libsumo holds one simulation per process: never start two.
#include <memory>
#include <stdexcept>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace advroad::sumo {

struct Point {
  double x = 0.0, y = 0.0;
};

// SUMO's vehicle angle (degrees, clockwise from north) as a heading (radians,
// counter-clockwise from +x).
inline double yaw_from_sumo_angle(double angle_deg) { return (90.0 - angle_deg) * std::numbers::pi / 180.0; }

// A connection from a lane to a lane of another edge, through an internal
// junction lane (empty when the lanes meet directly), and its state now (SUMO's
// letters: M priority, m minor, s stop, w all-way stop, r/y/g/G a light's, ...).
struct LaneLink {
  std::string to_lane;
  std::string via_lane;
  char state = '?';
};

// The next traffic light ahead of a vehicle (Vehicle::getNextTLS): the state of the
// vehicle's link there (SUMO's letters: r, y, g, G, ...) and the distance from its
// front bumper to the stop line, along its lanes [m].
struct NextSignal {
  std::string tls_id;
  int link_index = -1;
  double distance = 0.0;
  char state = '?';
};

// A collision SUMO detected in the last step (Simulation::getCollisions): the two
// vehicles (the collider drove into the victim).
struct Collision {
  std::string collider, victim;
};

// An error reported by SUMO (bad id, refused start, lost connection).
class SumoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Backend { libsumo, traci };

// SUMO's defaults, restored when its driver takes a vehicle (back) from the controller.
inline constexpr int kDefaultSpeedMode = 31;
inline constexpr int kDefaultLaneChangeMode = 1621;

class SumoApi {
 public:
  virtual ~SumoApi() = default;
  virtual Backend backend() const = 0;

  // args[0] is the binary ("sumo" or "sumo-gui"; libsumo ignores it).
  virtual void start(const std::vector<std::string>& args) = 0;
  virtual void step() = 0;
  virtual void close() = 0;  // flushes SUMO's outputs; safe to call twice
  virtual bool running() const = 0;
  virtual double time() = 0;

  // Network.
  virtual std::vector<std::string> edge_ids() = 0;
  virtual int edge_lane_count(const std::string& edge) = 0;
  virtual std::vector<Point> lane_shape(const std::string& lane) = 0;
  virtual double lane_width(const std::string& lane) = 0;
  virtual double lane_max_speed(const std::string& lane) = 0;
  virtual double lane_length(const std::string& lane) = 0;
  virtual std::vector<LaneLink> lane_links(const std::string& lane) = 0;
  // The outline of junction `junction` (Junction::getShape): the area its internal
  // lanes cross, a closed polygon (SUMO may repeat the first point at the end).
  virtual std::vector<Point> junction_shape(const std::string& junction) = 0;
  // The incoming lanes whose links have right of way over the connection from `lane`
  // to `to_lane` (Lane::getFoes: the lanes before the link's foe links), and the
  // internal lanes that cross or merge with the internal lane `lane`
  // (Lane::getInternalFoes).
  virtual std::vector<std::string> lane_foes(const std::string& lane, const std::string& to_lane) = 0;
  virtual std::vector<std::string> lane_internal_foes(const std::string& lane) = 0;
  // The vehicle classes a lane allows and disallows (Lane::getAllowed /
  // getDisallowed; SUMO versions differ in what they list for a lane open to all,
  // so read both: lane_allows in route_lanes.hpp).
  virtual std::vector<std::string> lane_allowed(const std::string& lane) = 0;
  virtual std::vector<std::string> lane_disallowed(const std::string& lane) = 0;
  // SUMO's router (Simulation::findRoute) for vehicle type `type`: the edges from
  // `from` to `to`, empty when there is no route for the type's class.
  virtual std::vector<std::string> find_route(const std::string& from, const std::string& to, const std::string& type) = 0;

  // Vehicles and types.
  virtual void add_route(const std::string& id, const std::vector<std::string>& edges) = 0;
  virtual void copy_type(const std::string& from, const std::string& to) = 0;
  virtual void set_type_size(const std::string& type, double length, double width) = 0;
  virtual std::vector<std::string> type_ids() = 0;  // the vTypes loaded (route and additional files, defaults)
  virtual double type_length(const std::string& type) = 0;
  virtual double type_width(const std::string& type) = 0;
  virtual std::string type_vclass(const std::string& type) = 0;
  virtual void set_type_vclass(const std::string& type, const std::string& vclass) = 0;
  virtual void add_vehicle(const std::string& id, const std::string& route, const std::string& type, double depart_pos,
                           double depart_speed, int depart_lane) = 0;
  virtual std::vector<std::string> vehicle_ids() = 0;
  virtual Point vehicle_front(const std::string& id) = 0;   // front bumper centre
  virtual double vehicle_angle_deg(const std::string& id) = 0;  // 0 = north, clockwise
  virtual double vehicle_speed(const std::string& id) = 0;
  virtual std::string vehicle_lane(const std::string& id) = 0;
  virtual int vehicle_lane_index(const std::string& id) = 0;
  virtual std::string vehicle_type(const std::string& id) = 0;               // its vType's id
  virtual std::vector<std::string> vehicle_route(const std::string& id) = 0;  // its route's edges
  virtual void set_speed_mode(const std::string& id, int mode) = 0;
  virtual void set_lane_change_mode(const std::string& id, int mode) = 0;
  virtual void move_to_xy(const std::string& id, const std::string& edge, int lane, double x, double y, double angle_deg,
                          int keep_route) = 0;
  // Puts the vehicle at `pos` along `lane` (SUMO's lane position of the front bumper;
  // Vehicle::moveTo): a lane of its route, or an internal lane between two of its
  // edges. Not remote control: SUMO's driver moves it on in the next step.
  virtual void move_to(const std::string& id, const std::string& lane, double pos) = 0;
  virtual void set_previous_speed(const std::string& id, double speed, double acceleration) = 0;
  virtual void remove_vehicle(const std::string& id) = 0;
  virtual std::vector<Collision> collisions() = 0;

  // Traffic around the ego (traffic_view.hpp).
  virtual std::vector<std::string> lane_vehicle_ids(const std::string& lane) = 0;
  virtual double vehicle_lane_position(const std::string& id) = 0;  // front bumper along its lane [m]
  virtual double vehicle_length(const std::string& id) = 0;
  virtual double vehicle_decel(const std::string& id) = 0;            // the driver's usual braking [m/s^2]
  virtual double vehicle_emergency_decel(const std::string& id) = 0;  // the most it brakes [m/s^2]
  virtual std::vector<NextSignal> vehicle_next_signals(const std::string& id) = 0;
  // SUMO's own leader (Vehicle::getLeader within `distance`): its id and the gap from
  // the vehicle's front bumper plus its minGap to the leader's rear; id "" if none.
  virtual std::pair<std::string, double> vehicle_leader(const std::string& id, double distance) = 0;
  virtual double vehicle_min_gap(const std::string& id) = 0;
  virtual std::vector<std::string> teleporting_ids() = 0;
  virtual std::vector<std::string> arrived_ids() = 0;
};

std::unique_ptr<SumoApi> make_libsumo_api();
std::unique_ptr<SumoApi> make_traci_api();

}  // namespace advroad::sumo
