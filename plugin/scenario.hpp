#pragma once
// Scenario files (YAML): which SUMO network and traffic, which ego route, which
// controller, when to stop and where to write. Paths are relative to the scenario
// file. Schema, with defaults:
//
//   name: city                        # required
//   sumo:
//     net: ../sumo_nets/city.net.xml  # required
//     routes: [../sumo_nets/city.rou.xml]   # optional, a path or a list
//     additional: []                  # optional, a path or a list
//     step_length: 0.05               # must equal the controller's Ts
//     args: []                        # extra sumo arguments
//   ego:
//     id: ego
//     route: [k0, k1, k2]             # edge ids in order; or:
//     from: k0                        # ... routed by SUMO for the ego's class,
//     to: k7                          #     from `from` to `to` ...
//     via: [k3]                       #     ... through these edges in order (optional)
//     vclass: passenger               # SUMO vehicle class; or:
//     type: my_car                    # a vType of the route/additional files (its size = vehicle)
//     lane: 0                         # lane index on the first edge
//     depart_pos: 5.0                 # [m] on the first edge (rear-bumper offset)
//     depart_speed: 0.0               # [m/s]
//     vehicle: ../config/vehicle.yaml # vehicle (and plant) parameters
//     plant: ../config/plant.yaml
//   controller:
//     terminal: dd-adaptive           # none | zero-velocity | dd-fixed | dd-adaptive | nndk-adaptive
//     horizon_s: 2.0
//     long_horizon_s: 9.0             # the paper's long horizon for this road (advroad compare)
//     config: ../config/mpc.yaml      # weights and solver options
//     lambda: 0.1                     # adaptive-kmax smoothing (overrides the config)
//     network: ../models/nndk_elu_3x16.json   # NN kernel for nndk-adaptive
//   end:
//     edge: k7                        # stop when the ego reaches this edge ...
//     pos: 100.0                      # ... this far along it; default: route end
//     time_limit_s: 300.0
//   traffic:                          # the ego among other vehicles (SPEC 8.2)
//     leader_decel: emergency         # the leader's worst-case braking b_L: emergency |
//                                     #   decel (its SUMO emergencyDecel / decel) | a number [m/s^2]
//     comfort_decel: 3.0              # [m/s^2] a yellow light is a stop while the ego can stop at this
//     standstill_gap_m: 3.0           # g_0: the gap kept to a stopped leader [m]
//     yield_gap_s: 5.0                # [s] a minor link is clear when no foe comes this soon after the ego
//   fleet:                            # more vehicles the controller drives (penetration studies)
//     type: car                       # every vehicle of this vType of the route files, from its
//                                     #   departure to its arrival; and/or:
//     share: 0.3                      # this fraction of the departing passenger vehicles, chosen
//                                     #   by a hash of the vehicle's id and the seed (0: none, the
//                                     #   study's baseline: SUMO's trip outputs are still written)
//                                     # Each is driven along its own route (lanes as the ego's) with
//                                     # its own controller (the ego's settings) and plant; every
//                                     # other vehicle is its traffic. Their size must be the
//                                     # vehicle file's. The run still ends with the ego.
//   road:                             # reference path (SPEC 8.4)
//     e_max_m: 0.5                    # [m] cap of the band round a kinked centre line the
//                                     #   reference may use (per lane at most (width - car width) / 4); 0: off
//     junction_e_max_m: 1.5           # [m] cap, each side, of the band inside a junction whose internal
//                                     #   lane bends tighter than the car steers: there the band is the
//                                     #   room the junction's outline leaves the car (its half width +
//                                     #   0.2 m kept from it); 0: off (such a route is refused)
//     lane_change_s: 4.0              # [s] a lane change takes this long at the lane's speed limit (>= 2; SPEC 8.3)
//     lane_change_min_m: 40.0         # [m] and is never shorter (per lane crossed)
//   outputs:
//     dir: ../out/city                # run folder (--out overrides); in the data folder: under the current one
//     fcd: true                       # SUMO FCD output fcd.xml for replay
//   seed: 42
#include <optional>
#include <string>
#include <vector>

namespace advroad {

struct Scenario {
  std::string file;  // the scenario file itself
  std::string name;
  struct Sumo {
    std::string net;
    std::vector<std::string> routes, additional;
    double step_length = 0.05;
    std::vector<std::string> args;
  } sumo;
  struct Ego {
    std::string id = "ego";
    std::vector<std::string> route;  // empty when routed: from, via, to
    std::string from, to;
    std::vector<std::string> via;
    std::string vclass = "passenger";  // of the copy of DEFAULT_VEHTYPE; unused with `type`
    std::string type;                  // a vType SUMO has loaded; "": that copy
    int lane = 0;
    double depart_pos = 5.0;
    double depart_speed = 0.0;
    std::string vehicle_file, plant_file;
  } ego;
  struct Controller {
    std::string terminal = "dd-adaptive";
    double horizon_s = 2.0;
    double long_horizon_s = 9.0;
    std::string config_file;
    std::optional<double> lambda;
    std::string network_file;
  } controller;
  struct End {
    std::string edge;
    double pos = -1.0;  // < 0: end of the edge / route
    double time_limit_s = 300.0;
  } end;
  struct Traffic {
    enum class LeaderDecel { emergency, decel, fixed } leader_decel = LeaderDecel::emergency;
    double leader_decel_mps2 = 0.0;  // LeaderDecel::fixed
    double comfort_decel = 3.0;
    double standstill_gap_m = 3.0;
    double yield_gap_s = 5.0;
  } traffic;
  struct Fleet {
    std::string type;   // "": no vType is driven as a whole
    double share = 0.0; // in [0, 1]
    bool enabled = false;  // the section is given (also with share 0: the study's baseline)
    bool active() const { return enabled; }
  } fleet;
  struct Road {
    double e_max_m = 0.5;
    double junction_e_max_m = 1.5;
    double lane_change_s = 4.0;
    double lane_change_min_m = 40.0;
  } road;
  struct Outputs {
    std::string dir;
    bool fcd = true;
  } outputs;
  int seed = 42;
};

// Parses and validates; InputError naming the file, key (with the closest valid
// key for a typo), line, or missing file.
Scenario load_scenario(const std::string& path);

// SUMO's vehicle class names (SUMOVehicleClass.cpp, without the deprecated ones).
const std::vector<std::string>& sumo_vehicle_classes();

}  // namespace advroad
