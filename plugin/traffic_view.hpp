#pragma once
// What the ego sees of the traffic each step (SPEC 8.2), in the plugin's path
// coordinate s (the Road fed from the ego's route lanes, road_feed.hpp): the nearest
// vehicle ahead on the ego's lane sequence (internal junction lanes included), the
// next traffic light on the path, and the state of the ego's next junction link.
// Everything is read through SumoApi, so the fake in tests/plugin can script it.
#include <optional>
#include <string>
#include <vector>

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

struct TrafficSnapshot {
  std::optional<LeaderView> leader;
  std::optional<SignalView> signal;
  char link_state = '?';  // the ego's next junction link (M, m, s, w, ...); '?' when none
  // Minor link (SUMO's m, s, w): the ego has to yield there.
  bool minor_link() const { return link_state == 'm' || link_state == 's' || link_state == 'w'; }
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
  std::optional<SignalView> next_signal(double front_s);
  char next_link_state(double front_s);
  std::optional<double> rear_on_path(const Road& road, const std::string& id, double length, double hint) const;

  sumo::SumoApi& api_;
  const sumo::RouteLanes& lanes_;
  std::string ego_;
  std::vector<double> lane_start_;  // size lanes + 1 (the last: the route's end)
  std::vector<double> lane_scale_;  // shape length / SUMO lane length
};

}  // namespace advroad
