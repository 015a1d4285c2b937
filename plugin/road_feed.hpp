#pragma once
// The road ahead of the ego, read from SUMO lane by lane as the ego drives: the
// controller's Road always holds at least the look-ahead it needs
// (mpc/lookahead.hpp), and forgets what lies far behind.
#include "model/vehicle.hpp"
#include "mpc/mpc_config.hpp"
#include "road/road.hpp"
#include "route_lanes.hpp"
#include "scenario.hpp"
#include "sumo_api.hpp"

namespace advroad {

class RoadFeed {
 public:
  // The scenario's route in SUMO's network, each lane wide enough for the car, and
  // its end (end.edge / end.pos) on the route; InputError naming the scenario file
  // and the edge or lane otherwise.
  RoadFeed(sumo::SumoApi& api, const Scenario& scenario, const VehicleParams& car, const MpcConfig& config);

  // Where the run is complete: s on the route (the route's end less the car's length
  // and 2 m, or the scenario's end point when earlier).
  double end_s() const { return end_s_; }
  // The route's lanes the road is read from.
  const sumo::RouteLanes& lanes() const { return lanes_; }

  // The first stretch: the look-ahead from rest, and at least two points.
  Road first_road();
  // Reads more lanes when less than the look-ahead at `speed` (or the fastest limit
  // read so far) is left beyond `progress`, up to 200 m more than that; then drops
  // the road more than 200 m behind.
  void grow(Road& road, double progress, double speed);

 private:
  double lookahead(double top_speed) const;

  sumo::RouteLanes lanes_;
  double end_s_ = 0.0;
  double horizon_s_ = 0.0, a_max_ = 0.0, stop_distance_factor_ = 0.0;
};

}  // namespace advroad
