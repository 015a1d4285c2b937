#pragma once
// Walks the ego's route lane by lane, through the internal junction lanes, and
// turns the lane geometry into centreline points for the Road (speed limit and
// half-widths from each lane). Nothing here assumes our networks: real lane
// shapes have unequal spacing, duplicate points and short internal lanes; the
// Road's fit deals with those.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/error.hpp"
#include "road/band_smoother.hpp"
#include "lane_change.hpp"
#include "road/path_point.hpp"
#include "sumo_api.hpp"

namespace advroad::sumo {

struct LaneSpan {
  std::string lane;
  std::string edge;     // "" for internal lanes
  double length = 0.0;  // polyline length of the span's points (the lane's shape, or its part before/after a change)
  double begin = 0.0;   // [m] where on the lane's shape the span starts (after a lane change's middle)
};

// Whether `lane` allows vehicle class `vclass` (SUMO's "ignoring" goes everywhere).
bool lane_allows(SumoApi& sumo, const std::string& lane, const std::string& vclass);
// The classes a lane allows, for messages: "only bus taxi" or "all but pedestrian".
std::string lane_permissions(SumoApi& sumo, const std::string& lane);

// Where a route needs another lane of the same edge than the one it arrives on.
struct LaneChange {
  std::string edge, from_lane, to_lane;
  std::string next_edge;  // the edge only `to_lane` leads to
  double start_s = 0.0, end_s = 0.0;  // [m] the change on the path (s = 0 at the route's start)
};

class RouteLanes {
 public:
  // Checks that every edge exists and the route is connected from `start_lane`
  // (the lane index on the first edge) through lanes that allow vehicle class
  // `vclass` ("": any), changing lanes within an edge where the route needs it
  // (SPEC 8.3, lane_change.hpp); InputError naming the edge and lane where it
  // breaks (no lane of the edge leads on, or the edge is too short to change).
  //
  // The lane sequence: stay in lane where the route goes on to its end from it; at a
  // junction with several lanes onward, and where a change is needed, take the lane
  // from which the route goes on farthest without another change (counted in edges,
  // as SUMO's best lanes), then the fewest lanes crossed, then the rightmost. A
  // change the route needs later is made on the first edge that has room for it.
  RouteLanes(SumoApi& sumo, std::vector<std::string> route_edges, int start_lane, std::string vclass = "",
             const LaneChangeOptions& change_options = {});

  // Points of the lanes after those already read, until `distance` metres of
  // lane geometry have been read in total (or the route ends).
  std::vector<PathPoint> read_until(double distance);
  // From now on the points read are the reference of SPEC 8.4: where the route's
  // centre line has kinks, the least-curvature path within the band round it
  // (road/band_smoother.hpp), widths measured from it; a route without kinks is
  // read as it is. Call before the first read (again: the last call holds).
  //
  // On the internal lanes of the junctions `junctions` the band is the room the
  // junction's outline leaves the car (SumoApi::junction_shape; BandArea, capped by
  // `junction_e_max` each side), with or without a kink, and the lane bounds there reach
  // to that outline; `options.areas` and `area_of` are set here.
  void use_band(const BandOptions& options, const std::vector<std::string>& junctions = {}, double junction_e_max = 0.0);
  bool finished() const { return next_ >= lanes_.size(); }
  double length_read() const { return length_read_; }
  // Polyline length from the route start to the start of `edge` (the first lane
  // on it), -1 when the route does not contain it.
  double distance_to_edge(const std::string& edge) const;
  double total_length() const { return total_length_; }
  const std::vector<LaneSpan>& lanes() const { return lanes_; }
  // The lane changes along the route, in order.
  const std::vector<LaneChange>& lane_changes() const { return changes_; }
  double max_speed() const { return max_speed_; }

 private:
  void plan(const std::vector<std::string>& route_edges, int start_lane);
  void check_start_lane(const std::string& edge, int start_lane);
  // The lanes from `start_lane` along the route, staying in lane where the route
  // allows; where it needs another lane of the edge (the nearest that leads on), the
  // walk goes on from there and records the change in `changes`.
  std::vector<LaneSpan> walk(const std::vector<std::string>& route, int start_lane, std::vector<LaneChange>& changes);
  // The connection from `lane` (on route[i - 1]) to a lane of route[i] (of those
  // whose lanes allow the class, the one going on farthest, then the rightmost);
  // none when no link leads there, InputError when the class may not.
  std::optional<LaneLink> connection(const std::vector<std::string>& route, std::size_t i, const std::string& lane);
  // The allowed links from `lane` to lanes of `edge`.
  std::vector<LaneLink> allowed_links(const std::string& lane, const std::string& edge);
  // How many edges of the route, from route[i] on, lane `lane` of route[i] leads
  // through without a lane change (1: only its own).
  int goes_on(const std::vector<std::string>& route, std::size_t i, const std::string& lane);
  // The lane of route[i - 1] to change to from `lane` for route[i] (the order
  // above); "" when no lane of it leads there.
  std::string lane_leading_to(const std::vector<std::string>& route, std::size_t i, const std::string& lane);
  // Whether edge lane `from` is long enough for the change to `to` (lane_change.hpp).
  bool change_fits(const std::string& from, const std::string& to);
  // Each span's points (lane centres, lane changes inserted) and lengths.
  void build_points();
  InputError refused(const std::string& lane, const std::string& from_edge, const std::string& edge, const std::string& refusing);
  bool allows(const std::string& lane) { return vclass_.empty() || lane_allows(sumo_, lane, vclass_); }
  std::vector<PathPoint> centre_points(const LaneSpan& span);
  LaneGeometry geometry(const std::string& lane);
  SumoApi& sumo_;
  std::string vclass_;
  LaneChangeOptions change_options_;
  std::vector<LaneChange> changes_;
  std::vector<std::vector<PathPoint>> points_;       // per lane span: the centre line (changes inserted)
  std::map<std::pair<std::size_t, std::string>, int> goes_on_;  // memo of goes_on
  std::vector<std::vector<PathPoint>> band_points_;  // per lane; empty: the centre line is read
  std::vector<LaneSpan> lanes_;
  std::size_t next_ = 0;
  double length_read_ = 0.0;
  double total_length_ = 0.0;
  double max_speed_ = 0.0;
};

// The junction an internal lane (":<junction>_<link>_<index>") lies in; "" for a
// lane of a normal edge.
std::string junction_of_lane(const std::string& lane);

// Lane id of lane `index` on `edge` (SUMO's convention edge_index).
std::string lane_id(const std::string& edge, int index);

// Polyline length.
double polyline_length(const std::vector<Point>& points);

}  // namespace advroad::sumo
