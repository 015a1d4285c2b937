#pragma once
// Where the route's reference path bends tighter than the car can steer.
//
// The car's path curvature is at most tan(delta_max) / L (the kinematic bicycle at full
// steering). A reference bending more than that cannot be followed on its centre, and a
// Frenet frame that tight turns singular a few metres beside it (1 - d kappa = 0). A
// short bend just beyond the limit the car may still pass by cutting inside the lane;
// a longer one no terminal set lets it through: dd-envelope brakes to rest before it
// (its backup manoeuvre cannot follow it), the others run into failed solves there.
// OpenStreetMap imports draw hairpins this way (SUMO's spreewaldring link road: 119
// degrees within 6 m). The run is not refused, but the user is told where the tightest
// such bend is, once, when the route is read.
#include <optional>
#include <string>
#include <vector>

#include "route_lanes.hpp"

namespace advroad {

struct TightBend {
  double s = 0.0;         // [m] along the route's reference path, from its start
  double kappa = 0.0;     // [1/m] the reference's curvature there (signed, left positive)
  std::string lane;       // the route's lane there
  double lane_pos = 0.0;  // [m] how far along that lane's span
};

// The point of the largest |kappa| on a grid of `step` along the route's reference up
// to `until_s` (`lanes` as RoadFeed reads them, band included), when it exceeds
// `kappa_limit`; none when the reference stays within it. Reads a copy: `lanes` is
// left unread.
std::optional<TightBend> tightest_bend(const sumo::RouteLanes& lanes, double kappa_limit, double until_s,
                                       double step = 0.5);

// The tightest of `bends` (bends_beyond's), none when it is empty.
std::optional<TightBend> tightest_bend(const std::vector<TightBend>& bends);

// The same, per lane: each lane's tightest point beyond `kappa_limit`, in route order.
std::vector<TightBend> bends_beyond(const sumo::RouteLanes& lanes, double kappa_limit, double until_s, double step = 0.5);

}  // namespace advroad
