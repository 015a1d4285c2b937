// The leader as TrafficView sees it, against SUMO's own Vehicle::getLeader: on the
// bundled city road, a SUMO-driven ego follows the background traffic over the
// route's bends and its junction; at every step both must name the same vehicle, and
// the gaps (the plugin's in path coordinates, SUMO's along its lanes plus the ego's
// minGap) agree.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "model/vehicle.hpp"
#include "route_lanes.hpp"
#include "scenario.hpp"
#include "sumo_session.hpp"
#include "traffic_view.hpp"

using namespace advroad;
namespace fs = std::filesystem;

TEST(TrafficViewInSumo, LeaderMatchesSumosGetLeader) {
  const Scenario sc = load_scenario(std::string(ADVROAD_SOURCE_DIR) + "/scenarios/city.yaml");
  const fs::path out = fs::temp_directory_path() / "advroad-traffic-sumo";
  fs::create_directories(out);
  std::unique_ptr<sumo::SumoApi> api = sumo::make_libsumo_api();
  {
    SumoSession session(*api, sumo_command(sc, false, sc.seed, out), sc.file, out);
    sumo::RouteLanes lanes(*api, sc.ego.route, sc.ego.lane);
    const Road road = Road::from_polyline(lanes.read_until(1e9));
    api->copy_type("DEFAULT_VEHTYPE", "ego_type");
    api->add_route("ego_route", sc.ego.route);
    api->add_vehicle("ego", "ego_route", "ego_type", sc.ego.depart_pos, 0.0, 0);
    TrafficView view(*api, lanes, "ego");
    int compared = 0, junction_steps = 0, sumo_silent_on_last_edge = 0;
    double worst = 0.0, s_hint = 0.0;
    for (int step = 0; step < 1600; ++step) {  // 80 s
      api->step();
      const std::vector<std::string> ids = api->vehicle_ids();
      if (std::find(ids.begin(), ids.end(), "ego") == ids.end()) {
        if (compared > 0) break;  // arrived
        continue;
      }
      const sumo::Point front = api->vehicle_front("ego");
      const double yaw = (90.0 - api->vehicle_angle_deg("ego")) * M_PI / 180.0;
      s_hint = road.project(front.x, front.y, yaw, s_hint).s;
      const TrafficSnapshot seen = view.observe(road, s_hint, 150.0);
      const auto [id, dist] = api->vehicle_leader("ego", 150.0);
      // On the route's last edge SUMO reports no leader for a vehicle well within the
      // distance asked (measured: ~50 m ahead on the same lane for 2 s); the plugin
      // keeps seeing it there, which is the safe side.
      if (id.empty() && seen.leader && api->vehicle_lane(seen.leader->id) == lanes.lanes().back().lane) {
        ++sumo_silent_on_last_edge;
        continue;
      }
      if (id.empty() || !seen.leader) {
        EXPECT_EQ(id.empty(), !seen.leader) << "t = " << api->time() << ": SUMO '" << id << "', ours "
                                            << (seen.leader ? seen.leader->id + " at gap " + std::to_string(seen.leader->rear_s - s_hint) + " on " + api->vehicle_lane(seen.leader->id) : "");
        continue;
      }
      ASSERT_EQ(seen.leader->id, id) << "t = " << api->time();
      const double sumo_gap = dist + api->vehicle_min_gap("ego");
      const double gap = seen.leader->rear_s - s_hint;
      worst = std::max(worst, std::abs(gap - sumo_gap));
      EXPECT_NEAR(gap, sumo_gap, 0.3) << "t = " << api->time() << " leader " << id;
      junction_steps += api->vehicle_lane(id)[0] == ':' || api->vehicle_lane("ego")[0] == ':';
      ++compared;
    }
    std::printf("compared %d steps (%d with a vehicle in a junction), worst |gap difference| %.3f m; SUMO silent on the "
                "last edge %d steps\n", compared, junction_steps, worst, sumo_silent_on_last_edge);
    EXPECT_LT(sumo_silent_on_last_edge, compared / 10);
    EXPECT_GT(compared, 500);
    EXPECT_GT(junction_steps, 10);
  }
  fs::remove_all(out);
}
