#pragma once
// The ego's vehicle in SUMO before it is added: its vType (a vType of the scenario's
// files whose size is the car's, or a copy of SUMO's default with the scenario's
// vehicle class and the car's size) and its route (the scenario's edges, or SUMO's
// router from ego.from through ego.via to ego.to for that vType).
#include <string>
#include <vector>

#include "model/vehicle.hpp"
#include "scenario.hpp"
#include "sumo_api.hpp"

namespace advroad {

struct EgoVehicle {
  std::string type;    // the vType the ego is added with
  std::string vclass;  // its vehicle class
  std::vector<std::string> route;
};

// InputError naming the scenario file and the key (ego.type, ego.vclass, ego.from,
// ego.via, ego.to) otherwise: an unknown vType or one of another size than the car
// (both sizes named), a class this SUMO does not know, an edge not in the network,
// no route for the class.
EgoVehicle prepare_ego_vehicle(sumo::SumoApi& api, const Scenario& scenario, const VehicleParams& car);

// The edges from `from` through each of `via` to `to`, routed piece by piece for
// vType `type`; InputError naming the piece without a route.
std::vector<std::string> route_through(sumo::SumoApi& api, const std::string& from, const std::vector<std::string>& via,
                                       const std::string& to, const std::string& type, const std::string& vclass);

}  // namespace advroad
