#include "road_feed.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>

#include <fmt/format.h>

#include "model/error.hpp"
#include "mpc/lookahead.hpp"
#include "tight_bend.hpp"

namespace advroad {
namespace {

constexpr double kReadAheadM = 200.0;   // read this much more than needed, so reads are rare
constexpr double kKeepBehindM = 200.0;  // road kept behind the ego
constexpr double kFirstReadStepM = 50.0;

sumo::RouteLanes checked_lanes(sumo::SumoApi& api, const Scenario& sc, const EgoVehicle& ego, const VehicleParams& car) {
  try {
    const sumo::LaneChangeOptions changes{.duration_s = sc.road.lane_change_s, .min_length_m = sc.road.lane_change_min_m};
    sumo::RouteLanes lanes(api, ego.route, sc.ego.lane, ego.vclass, changes);
    for (const sumo::LaneSpan& span : lanes.lanes()) {
      const double width = api.lane_width(span.lane);
      if (!(width > car.width))
        throw InputError(fmt::format("lane '{}' is {:.2f} m wide, narrower than the car ({:.2f} m, {})", span.lane, width,
                                     car.width, sc.ego.vehicle_file));
    }
    lanes.use_band({.e_max = sc.road.e_max_m, .car_width = car.width});
    return lanes;
  } catch (const InputError& e) {
    const std::string key = sc.ego.route.empty() ? "ego.from/ego.to" : "ego.route";
    throw InputError(sc.file + ": " + key + " in " + sc.sumo.net + ": " + e.what());
  }
}

double route_end_s(const sumo::RouteLanes& lanes, const Scenario& sc, const VehicleParams& car) {
  const double route_end = lanes.total_length() - car.length - 2.0;
  if (sc.end.edge.empty()) return route_end;
  const double edge_start = lanes.distance_to_edge(sc.end.edge);
  if (edge_start < 0) throw InputError(sc.file + ": end.edge '" + sc.end.edge + "' is not on the ego's route");
  return std::min(route_end, edge_start + std::max(0.0, sc.end.pos));
}

// SPEC 8.4: inside a junction the drivable area is the junction's outline. Where the
// reference bends tighter than the car steers on an internal lane, the band of those
// junctions is widened to the room their outlines leave (RouteLanes::use_band); a
// junction still too tight refuses the route, naming it. Returns the bends beyond
// `steerable` left on the route (on normal lanes only), from the last fit.
std::vector<TightBend> fit_junctions(sumo::RouteLanes& lanes, const Scenario& sc, const VehicleParams& car, double end_s,
                                     double steerable) {
  const auto in_junction = [](const TightBend& bend) { return !sumo::junction_of_lane(bend.lane).empty(); };
  std::vector<TightBend> bends = bends_beyond(lanes, steerable, end_s);
  if (std::none_of(bends.begin(), bends.end(), in_junction)) return bends;
  if (sc.road.junction_e_max_m > 0) {
    std::vector<std::string> junctions;
    for (const TightBend& bend : bends)
      if (in_junction(bend)) junctions.push_back(sumo::junction_of_lane(bend.lane));
    try {
      lanes.use_band({.e_max = sc.road.e_max_m, .car_width = car.width}, junctions, sc.road.junction_e_max_m);
    } catch (const sumo::SumoError& e) {
      throw InputError(fmt::format("{}: the outline of junction '{}' cannot be read: {}", sc.file, junctions.front(), e.what()));
    }
    bends = bends_beyond(lanes, steerable, end_s);
  }
  std::vector<TightBend> tight;
  std::copy_if(bends.begin(), bends.end(), std::back_inserter(tight), in_junction);
  if (tight.empty()) return bends;
  const TightBend worst = *tightest_bend(tight);
  const std::string key = sc.ego.route.empty() ? "ego.from/ego.to" : "ego.route";
  throw InputError(fmt::format(
      "{}: {} in {}: junction '{}' is tighter than the car steers: the reference bends at {:.3f} 1/m on its lane '{}' "
      "({:.0f} m along the route), more than tan(delta_max) / wheelbase = {:.3f} 1/m, {} (SPEC 8.4; docs/networks.md, "
      "Coarse geometry)",
      sc.file, key, sc.sumo.net, sumo::junction_of_lane(worst.lane), std::abs(worst.kappa), worst.lane, worst.s, steerable,
      sc.road.junction_e_max_m > 0
          ? fmt::format("also within the room its outline leaves the car (road.junction_e_max_m {:g})", sc.road.junction_e_max_m)
          : std::string("and road.junction_e_max_m is 0")));
}

void warn_of_tight_bend(const std::vector<TightBend>& bends, const Scenario& sc, double steerable) {
  const std::optional<TightBend> bend = tightest_bend(bends);
  if (!bend) return;
  fmt::print(stderr,
             "advroad: warning: {}: {}'s route bends at up to {:.3f} 1/m, {:.0f} m along it (lane '{}', {:.0f} m into "
             "it), more than the car steers (tan(delta_max) / wheelbase = {:.3f} 1/m): the car may stop before it "
             "(road.e_max_m widens the band round a kinked lane; docs/networks.md, Coarse geometry)\n",
             sc.file, sc.ego.id, std::abs(bend->kappa), bend->s, bend->lane, bend->lane_pos, steerable);
}

}  // namespace

RoadFeed::RoadFeed(sumo::SumoApi& api, const Scenario& sc, const EgoVehicle& ego, const VehicleParams& car,
                   const MpcConfig& config)
    : lanes_(checked_lanes(api, sc, ego, car)),
      end_s_(route_end_s(lanes_, sc, car)),
      horizon_s_(config.horizon_s),
      a_max_(car.a_comb_max * config.planning_accel_fraction),
      stop_distance_factor_(config.adaptive_kmax.stop_distance_factor) {
  // The car's tightest path curvature: the kinematic bicycle at full steering.
  const double steerable = std::tan(car.delta_max) / car.wheelbase;
  warn_of_tight_bend(fit_junctions(lanes_, sc, car, end_s_, steerable), sc, steerable);
}

double RoadFeed::lookahead(double top_speed) const {
  return road_lookahead_m(top_speed, horizon_s_, a_max_, stop_distance_factor_);
}

Road RoadFeed::first_road() {
  std::vector<PathPoint> points = lanes_.read_until(lookahead(0.0));
  while (!lanes_.finished() && points.size() < 2) {
    const std::vector<PathPoint> more = lanes_.read_until(lanes_.length_read() + kFirstReadStepM);
    points.insert(points.end(), more.begin(), more.end());
  }
  Road road = Road::from_polyline(points);
  road.set_open_end(!lanes_.finished());
  return road;
}

void RoadFeed::grow(Road& road, double progress, double speed) {
  const double ahead = lookahead(std::max(lanes_.max_speed(), speed));
  if (!lanes_.finished() && road.length() - progress < ahead) {
    road.extend(lanes_.read_until(progress + ahead + kReadAheadM));
    road.trim_before(progress - kKeepBehindM);
    road.set_open_end(!lanes_.finished());
  }
}

}  // namespace advroad
