#pragma once
// Walks the ego's route lane by lane, through the internal junction lanes, and
// turns the lane geometry into centreline points for the Road (speed limit and
// half-widths from each lane). Nothing here assumes our networks: real lane
// shapes have unequal spacing, duplicate points and short internal lanes; the
// Road's fit deals with those.
#include <optional>
#include <string>
#include <vector>

#include "model/error.hpp"
#include "road/band_smoother.hpp"
#include "road/path_point.hpp"
#include "sumo_api.hpp"

namespace advroad::sumo {

struct LaneSpan {
  std::string lane;
  std::string edge;     // "" for internal lanes
  double length = 0.0;  // polyline length of the lane's shape
};

// Whether `lane` allows vehicle class `vclass` (SUMO's "ignoring" goes everywhere).
bool lane_allows(SumoApi& sumo, const std::string& lane, const std::string& vclass);
// The classes a lane allows, for messages: "only bus taxi" or "all but pedestrian".
std::string lane_permissions(SumoApi& sumo, const std::string& lane);

// Where a route needs another lane of the same edge than the one it arrives on.
struct LaneChange {
  std::string edge, from_lane, to_lane;
  std::string next_edge;  // the edge only `to_lane` leads to
};

class RouteLanes {
 public:
  // Checks that every edge exists and the route is connected from `start_lane`
  // (the lane index on the first edge) through lanes that allow vehicle class
  // `vclass` ("": any) without a lane change; InputError naming the edge and lane
  // where it breaks, or every lane change the route needs (and a start lane that
  // needs none, if one does).
  RouteLanes(SumoApi& sumo, std::vector<std::string> route_edges, int start_lane, std::string vclass = "");

  // Points of the lanes after those already read, until `distance` metres of
  // lane geometry have been read in total (or the route ends).
  std::vector<PathPoint> read_until(double distance);
  // From now on the points read are the reference of SPEC 8.4: where the route's
  // centre line has kinks, the least-curvature path within the band round it
  // (road/band_smoother.hpp), widths measured from it; a route without kinks is
  // read as it is. Call before the first read.
  void use_band(const BandOptions& options);
  bool finished() const { return next_ >= lanes_.size(); }
  double length_read() const { return length_read_; }
  // Polyline length from the route start to the start of `edge` (the first lane
  // on it), -1 when the route does not contain it.
  double distance_to_edge(const std::string& edge) const;
  double total_length() const { return total_length_; }
  const std::vector<LaneSpan>& lanes() const { return lanes_; }
  double max_speed() const { return max_speed_; }

 private:
  void plan(const std::vector<std::string>& route_edges, int start_lane);
  void check_start_lane(const std::string& edge, int start_lane);
  // The lanes from `start_lane` along the route, staying in lane where the route
  // allows; where it needs another lane of the edge (the nearest that leads on), the
  // walk goes on from there and records the change in `changes`.
  std::vector<LaneSpan> walk(const std::vector<std::string>& route, int start_lane, std::vector<LaneChange>& changes);
  std::string lane_change_message(const std::vector<std::string>& route, int start_lane, const std::vector<LaneChange>& changes);
  // The connection from `lane` to a lane of `edge` (the first one whose lanes allow
  // the class); none when no link leads there, InputError when the class may not.
  std::optional<LaneLink> connection(const std::string& lane, const std::string& from_edge, const std::string& edge);
  // The lane of `edge` nearest to `lane` with a connection to `next_edge` for the
  // class; "" when there is none.
  std::string lane_leading_to(const std::string& edge, const std::string& lane, const std::string& next_edge);
  InputError refused(const std::string& lane, const std::string& from_edge, const std::string& edge, const std::string& refusing);
  bool allows(const std::string& lane) { return vclass_.empty() || lane_allows(sumo_, lane, vclass_); }
  std::vector<PathPoint> centre_points(const LaneSpan& span);
  SumoApi& sumo_;
  std::string vclass_;
  std::vector<std::vector<PathPoint>> band_points_;  // per lane; empty: the centre line is read
  std::vector<LaneSpan> lanes_;
  std::size_t next_ = 0;
  double length_read_ = 0.0;
  double total_length_ = 0.0;
  double max_speed_ = 0.0;
};

// Lane id of lane `index` on `edge` (SUMO's convention edge_index).
std::string lane_id(const std::string& edge, int index);

// Polyline length.
double polyline_length(const std::vector<Point>& points);

}  // namespace advroad::sumo
