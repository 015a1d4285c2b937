#pragma once
// An in-memory stand-in for SUMO's network queries, for testing the lane walk and
// the lane-geometry conversion without a simulation.
#include <map>
#include <stdexcept>

#include "route_lanes.hpp"
#include "sumo_api.hpp"

namespace advroad::testing {

class FakeSumo final : public sumo::SumoApi {
 public:
  struct Lane {
    std::vector<sumo::Point> shape;
    double width = 3.0, speed = 13.89;
    std::vector<sumo::LaneLink> links;
  };
  std::map<std::string, Lane> lanes;
  std::map<std::string, int> edges;  // edge id -> lane count

  void add_lane(const std::string& edge, int index, std::vector<sumo::Point> shape, double speed = 13.89) {
    lanes[edge + "_" + std::to_string(index)] = {std::move(shape), 3.0, speed, {}};
    if (edge[0] != ':') edges[edge] = std::max(edges[edge], index + 1);
  }
  void link(const std::string& from, const std::string& to, const std::string& via = "") { lanes.at(from).links.push_back({to, via}); }

  sumo::Backend backend() const override { return sumo::Backend::libsumo; }
  void start(const std::vector<std::string>&) override {}
  void step() override {}
  void close() override {}
  bool running() const override { return true; }
  double time() override { return 0.0; }
  std::vector<std::string> edge_ids() override {
    std::vector<std::string> out;
    for (const auto& [id, n] : edges) out.push_back(id);
    return out;
  }
  int edge_lane_count(const std::string& edge) override { return edges.at(edge); }
  std::vector<sumo::Point> lane_shape(const std::string& lane) override { return get(lane).shape; }
  double lane_width(const std::string& lane) override { return get(lane).width; }
  double lane_max_speed(const std::string& lane) override { return get(lane).speed; }
  double lane_length(const std::string& lane) override { return sumo::polyline_length(get(lane).shape); }
  std::vector<sumo::LaneLink> lane_links(const std::string& lane) override { return get(lane).links; }
  void add_route(const std::string&, const std::vector<std::string>&) override {}
  void copy_type(const std::string&, const std::string&) override {}
  void set_type_size(const std::string&, double, double) override {}
  void add_vehicle(const std::string&, const std::string&, const std::string&, double, double, int) override {}
  std::vector<std::string> vehicle_ids() override { return {}; }
  sumo::Point vehicle_front(const std::string&) override { return {}; }
  double vehicle_angle_deg(const std::string&) override { return 0.0; }
  double vehicle_speed(const std::string&) override { return 0.0; }
  std::string vehicle_lane(const std::string&) override { return ""; }
  void set_speed_mode(const std::string&, int) override {}
  void set_lane_change_mode(const std::string&, int) override {}
  void move_to_xy(const std::string&, const std::string&, int, double, double, double, int) override {}
  void set_previous_speed(const std::string&, double, double) override {}
  void remove_vehicle(const std::string&) override {}
  std::vector<std::string> colliding_ids() override { return {}; }
  std::vector<std::string> teleporting_ids() override { return {}; }
  std::vector<std::string> arrived_ids() override { return {}; }

 private:
  const Lane& get(const std::string& lane) const {
    auto it = lanes.find(lane);
    if (it == lanes.end()) throw sumo::SumoError("no lane " + lane);
    return it->second;
  }
};

}  // namespace advroad::testing
