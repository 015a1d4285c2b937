#pragma once
// What the ego sees of the traffic each step (SPEC 8.2), in the plugin's path
// coordinate s (the Road fed from the ego's route lanes, road_feed.hpp): the nearest
// vehicle ahead on the ego's lane sequence (internal junction lanes included) or
// standing in its path inside a junction on another connection's internal lane
// (junction_obstacle.hpp), the next traffic light on the path, and the state of the ego's next junction link.
// Everything is read through SumoApi, so the fake in tests/plugin can script it.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "junction_obstacle.hpp"
#include "road/road.hpp"
#include "route_lanes.hpp"
#include "sumo_api.hpp"

namespace advroad {

struct LeaderView {
  std::string id;
  double rear_s = 0.0;  // rear bumper on the path [m]
  double speed = 0.0;   // [m/s]
  double length = 0.0;
  double decel = 0.0, emergency_decel = 0.0;  // SUMO's getDecel, getEmergencyDecel [m/s^2]
};

struct SignalView {
  std::string tls_id;
  char state = '?';          // of the ego's link: r, y, g, G, ...
  double stop_line_s = 0.0;  // on the path [m]
  bool red() const { return state == 'r' || state == 'R' || state == 'u'; }
  bool yellow() const { return state == 'y' || state == 'Y'; }
};

// The ego's next junction link where it has to yield (SUMO's m, s, w), while its
// front bumper is before the stop line.
struct MinorLinkView {
  char state = 'm';
  std::string from_lane;     // the ego's approach lane
  double stop_line_s = 0.0;  // the approach lane's end on the path [m]
  double speed_limit = std::numeric_limits<double>::infinity();  // of the approach lane [m/s]
  // The soonest a foe reaches the junction [s]: a vehicle on an approach with right
  // of way over the ego's link, at full acceleration from its speed now (to its stop
  // line, a conservative stand-in for the conflict point); 0 for a vehicle on an
  // internal lane that crosses or merges with the ego's; infinity for none.
  double foe_arrival_s = std::numeric_limits<double>::infinity();
  std::string foe_id;  // that vehicle
  bool stop_first() const { return state == 's' || state == 'w'; }  // a stop sign, an all-way stop
};

struct TrafficSnapshot {
  std::optional<LeaderView> leader;
  std::optional<SignalView> signal;
  char link_state = '?';  // the ego's next junction link (M, m, s, w, ...); '?' when none
  // Minor link (SUMO's m, s, w): the ego has to yield there.
  bool minor_link() const { return link_state == 'm' || link_state == 's' || link_state == 'w'; }
  std::optional<MinorLinkView> minor;  // set when minor_link() and the line is ahead
};

class TrafficView {
 public:
  // `lanes`: the ego's route lanes, whose polylines the Road was built from (s = 0 at
  // the start of the first).
  TrafficView(sumo::SumoApi& api, const sumo::RouteLanes& lanes, std::string ego_id);

  // Leaders within `range` metres ahead of the ego's front bumper (at front_s); a
  // leader on the loaded road is placed by projecting its rear bumper onto it.
  TrafficSnapshot observe(const Road& road, double front_s, double range);

  // Path s of the start of each route lane (index as in lanes.lanes()).
  double lane_start_s(std::size_t index) const { return lane_start_[index]; }

 private:
  std::optional<LeaderView> find_leader(const Road& road, double front_s, double range);
  std::optional<LeaderView> junction_blocker(const Road& road, double front_s, double until_s);
  std::optional<SignalView> next_signal(double front_s);
  struct NextLink {
    std::size_t from = 0, to = 0;  // route lane indices: the approach lane, the next edge lane
    sumo::LaneLink link;
  };
  std::optional<NextLink> next_link(double front_s);
  MinorLinkView minor_link(const NextLink& next);
  std::pair<double, std::string> foe_arrival(const NextLink& next);
  std::optional<double> rear_on_path(const Road& road, const std::string& id, double length, double hint) const;

  sumo::SumoApi& api_;
  const sumo::RouteLanes& lanes_;
  std::string ego_;
  std::vector<double> lane_start_;  // size lanes + 1 (the last: the route's end)
  std::vector<double> lane_scale_;  // shape length / SUMO lane length
  // Per route lane: for an internal lane, the junction's lanes whose vehicles may
  // stand in its path (junction_neighbour_lanes); empty for an edge lane.
  std::vector<std::vector<std::string>> junction_lanes_;
  double band_half_width_ = -1.0;  // the ego's half width plus kJunctionBandMarginM, once read
};

}  // namespace advroad
