#pragma once
// One evaluation of the falsifier (advroad falsify): a road made of segments, a
// start state and a speed limit, driven in closed loop on the dynamic plant with no
// SUMO, as in the stress test. The road is either known whole from the start, or
// revealed segment by segment as the car's look-ahead reaches its end (the SUMO
// plugin's read-ahead rule, mpc/lookahead.hpp): a segment source then picks each
// segment when it is revealed, and may pick it against the car's state at that
// moment (the reactive adversary, sim/falsify_space.hpp).
//
// A case with its segments recorded is the replay file (falsify_case.json): run
// with a source that hands out the recorded segments in order, the run makes the
// same road at the same steps, so `advroad stress --replay FILE` reproduces an
// evaluation bit for bit.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mpc/terminal_function.hpp"
#include "road/road_pieces.hpp"
#include "sim/closed_loop.hpp"
#include "sim/scripted_leader.hpp"

namespace advroad {

enum class RoadReveal { whole, lookahead };
std::string reveal_name(RoadReveal reveal);
RoadReveal parse_reveal(const std::string& name);  // InputError naming the value

using RoadSegment = std::vector<RoadPiece>;

// The car's state when a segment is revealed.
struct RevealState {
  double s = 0.0, d = 0.0, mu = 0.0, v = 0.0;
  double kappa_end = 0.0;   // curvature at the known road's end
  double road_end = 0.0;    // where the new segment starts
};

// Hands out the road's segments after the first; an empty segment: the road ends.
class SegmentSource {
 public:
  virtual ~SegmentSource() = default;
  virtual RoadSegment next(const RevealState& state) = 0;
};

// Replays recorded segments in order.
class RecordedSegments final : public SegmentSource {
 public:
  explicit RecordedSegments(std::vector<RoadSegment> segments) : segments_(std::move(segments)) {}
  RoadSegment next(const RevealState&) override { return next_ < segments_.size() ? segments_[next_++] : RoadSegment{}; }

 private:
  std::vector<RoadSegment> segments_;
  std::size_t next_ = 0;
};

struct FalsifyCase {
  std::string space;            // the search space that made it (informative)
  std::string variant = "dd-adaptive";
  double horizon_s = 2.0;
  RoadReveal reveal = RoadReveal::whole;
  double reveal_margin_m = 50.0;  // look-ahead margin (kLookaheadMarginM in the plugin)
  double start_s = 1.0, start_d = 0.0, start_mu = 0.0, start_v = 0.0;
  double time_limit_s = 120.0;
  // segments[0] is known from the start (the run-up); the rest come from the source
  // (whole: all at the start). A recorded case holds every segment revealed.
  std::vector<RoadSegment> segments;
  // A car ahead with its braking script (the leader space), or none.
  std::optional<ScriptedLeaderSpec> leader;
  // Configuration files (absolute paths).
  std::string mpc_file, vehicle_file, plant_file, network_file;
};

nlohmann::json to_json(const FalsifyCase& c);
// InputError naming `where` and the key when the JSON is not a case.
FalsifyCase falsify_case_from_json(const nlohmann::json& j, const std::string& where);
FalsifyCase read_falsify_case(const std::string& path);

// What the falsifier minimises and counts.
struct FalsifyOutcome {
  std::string end;                 // outcome_name
  bool completed = false;
  bool start_feasible = true;      // the first solve was accepted with its terminal set (the guarantee's premise)
  double min_edge_margin_m = 0.0;  // over the whole run; < 0: a departure (the run ends there)
  // What the falsifier minimises: the smallest edge margin from the end of the
  // run-up on, where the segments the adversary chose begin (the start offset is a
  // given, so the margin before that point says little about the road), or the
  // whole run's when it departed anywhere; the lane's free room when the car never
  // got past the run-up.
  double road_margin_m = 0.0;
  int road_departures = 0;
  int fallback_steps = 0, failsafe_steps = 0;
  int terminal_relaxed_steps = 0, candidate_infeasible_steps = 0, solver_failure_steps = 0;
  double distance_m = 0.0, sim_time_s = 0.0;
  double max_speed_mps = 0.0;
  // With a leader: the smallest gap from the front bumper to its rear bumper (0
  // without one), and contacts (0 or 1: the run ends there).
  double min_gap_m = 0.0;
  int collisions = 0;
};
nlohmann::json to_json(const FalsifyOutcome& o);
// What the search minimises: the road margin, and with a leader the smaller of it and
// the gap (both reach 0 where the guarantee breaks: a corner on the edge, contact).
double falsify_objective(const FalsifyOutcome& o, bool with_leader);
FalsifyOutcome falsify_outcome_from_json(const nlohmann::json& j);

// Everything an evaluation needs that is loaded once.
struct FalsifyContext {
  VehicleParams car;
  PlantParams plant;
  MpcConfig mpc;  // horizon and terminal set set per case
  std::shared_ptr<const SmoothTerminalFunction> network;
  std::string network_file;  // the file `network` was loaded from; empty without one
};
// Loads the case's configuration files (InputError naming the file).
FalsifyContext load_falsify_context(const FalsifyCase& c);

struct FalsifyRun {
  FalsifyOutcome outcome;
  RunResult run;
  // The segments revealed, in order (segments[0] first): the case to replay.
  std::vector<RoadSegment> segments;
  // The road as driven (revealed segment by segment, it is not the road of all
  // segments fitted at once).
  std::optional<Road> road;
};

// The closed loop of one case, its later segments taken from `source` (whole: all
// at once before the first step; lookahead: whenever the known road ends within the
// look-ahead of the car).
FalsifyRun run_falsify_case(const FalsifyCase& c, const FalsifyContext& context, SegmentSource& source);
// A recorded case: its own segments.
FalsifyRun replay_falsify_case(const FalsifyCase& c, const FalsifyContext& context);

}  // namespace advroad
