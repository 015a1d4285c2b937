#include "sim/falsify_case.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "model/error.hpp"
#include "mpc/lookahead.hpp"
#include "mpc/nndk_terminal.hpp"

namespace advroad {
namespace {

nlohmann::json piece_json(const RoadPiece& p) {
  return {{"length", p.length},          {"kappa_start", p.kappa_start}, {"kappa_end", p.kappa_end},
          {"speed_limit", p.speed_limit}, {"left", p.widths.left},        {"right", p.widths.right}};
}

RoadPiece piece_from_json(const nlohmann::json& j) {
  RoadPiece p;
  p.length = j.at("length");
  p.kappa_start = j.at("kappa_start");
  p.kappa_end = j.at("kappa_end");
  p.speed_limit = j.at("speed_limit");
  p.widths = {j.at("left"), j.at("right")};
  return p;
}

// The heading change over a segment: the integral of its curvature. The joints'
// blends are antisymmetric about each joint, so they keep it (up to the slope of
// a clothoid continued across a joint, far below what the road fit resolves).
double heading_change(const RoadSegment& segment) {
  double turn = 0.0;
  for (const RoadPiece& p : segment) turn += 0.5 * (p.kappa_start + p.kappa_end) * p.length;
  return turn;
}

// The road as it grows: the segments revealed so far and the exact end pose.
class GrowingRoad {
 public:
  GrowingRoad(const RoadSegment& first, bool open_end)
      : road_(Road::from_pieces(Pose2{0.0, 0.0, 0.0}, first, options_)) {
    const std::vector<PathPoint> points =
        sample_pieces(Pose2{0.0, 0.0, 0.0}, first, options_.transition_length, options_.sample_spacing);
    end_ = {points.back().x, points.back().y, heading_change(first)};
    road_.set_open_end(open_end);
    note(first);
  }
  void append(const RoadSegment& segment) {
    const std::vector<PathPoint> points = sample_pieces(end_, segment, options_.transition_length, options_.sample_spacing);
    road_.extend(points);
    end_ = {points.back().x, points.back().y, end_.heading + heading_change(segment)};
    note(segment);
  }
  void close() { road_.set_open_end(false); }
  Road& road() { return road_; }
  double top_speed_limit() const { return top_limit_; }
  double kappa_end() const { return kappa_end_; }

 private:
  void note(const RoadSegment& segment) {
    for (const RoadPiece& p : segment) top_limit_ = std::max(top_limit_, p.speed_limit);
    kappa_end_ = segment.back().kappa_end;
  }
  PieceRoadOptions options_;
  Road road_;
  Pose2 end_;
  double top_limit_ = 0.0, kappa_end_ = 0.0;
};

RoadSegment concatenated(const std::vector<RoadSegment>& segments) {
  RoadSegment all;
  for (const RoadSegment& s : segments) all.insert(all.end(), s.begin(), s.end());
  return all;
}

FalsifyOutcome outcome_of(const RunResult& run, double run_up_end, double free_room) {
  FalsifyOutcome o;
  const RunMetrics& m = run.metrics;
  o.road_margin_m = free_room;
  for (const StepRecord& r : run.records)
    if (r.s >= run_up_end) o.road_margin_m = std::min(o.road_margin_m, r.edge_margin);
  if (m.min_edge_margin_m < 0) o.road_margin_m = std::min(o.road_margin_m, m.min_edge_margin_m);
  o.end = outcome_name(run.end);
  o.completed = m.completed;
  o.start_feasible = !run.records.empty() && accepted_with_terminal_set(run.records.front());
  o.min_edge_margin_m = m.min_edge_margin_m;
  o.road_departures = m.road_departures;
  o.fallback_steps = m.fallback_steps;
  o.failsafe_steps = m.failsafe_steps;
  o.terminal_relaxed_steps = m.terminal_relaxed_steps;
  o.candidate_infeasible_steps = m.candidate_infeasible_steps;
  o.solver_failure_steps = m.solver_failure_steps;
  o.distance_m = m.distance_m;
  o.sim_time_s = m.sim_time_s;
  o.max_speed_mps = m.v_max_mps;
  o.min_gap_m = run.min_gap_m.value_or(0.0);
  o.collisions = run.collisions;
  return o;
}

}  // namespace

std::string reveal_name(RoadReveal reveal) { return reveal == RoadReveal::whole ? "whole" : "lookahead"; }

RoadReveal parse_reveal(const std::string& name) {
  if (name == "whole") return RoadReveal::whole;
  if (name == "lookahead") return RoadReveal::lookahead;
  throw InputError("unknown road reveal '" + name + "' (whole, lookahead)");
}

nlohmann::json to_json(const FalsifyCase& c) {
  nlohmann::json segments = nlohmann::json::array();
  for (const RoadSegment& s : c.segments) {
    nlohmann::json pieces = nlohmann::json::array();
    for (const RoadPiece& p : s) pieces.push_back(piece_json(p));
    segments.push_back(pieces);
  }
  nlohmann::json out = {{"space", c.space},
          {"variant", c.variant},
          {"horizon_s", c.horizon_s},
          {"reveal", reveal_name(c.reveal)},
          {"reveal_margin_m", c.reveal_margin_m},
          {"start", {{"s", c.start_s}, {"d", c.start_d}, {"mu", c.start_mu}, {"v", c.start_v}}},
          {"time_limit_s", c.time_limit_s},
          {"segments", segments},
          {"config", {{"mpc", c.mpc_file}, {"vehicle", c.vehicle_file}, {"plant", c.plant_file}, {"network", c.network_file}}}};
  if (c.leader) out["leader"] = to_json(*c.leader);
  return out;
}

FalsifyCase falsify_case_from_json(const nlohmann::json& j, const std::string& where) {
  try {
    FalsifyCase c;
    c.space = j.value("space", std::string());
    c.variant = j.at("variant");
    c.horizon_s = j.at("horizon_s");
    c.reveal = parse_reveal(j.at("reveal"));
    c.reveal_margin_m = j.at("reveal_margin_m");
    const nlohmann::json& start = j.at("start");
    c.start_s = start.at("s");
    c.start_d = start.at("d");
    c.start_mu = start.at("mu");
    c.start_v = start.at("v");
    c.time_limit_s = j.at("time_limit_s");
    for (const nlohmann::json& s : j.at("segments")) {
      RoadSegment segment;
      for (const nlohmann::json& p : s) segment.push_back(piece_from_json(p));
      if (segment.empty()) throw InputError("a segment has no piece");
      c.segments.push_back(segment);
    }
    if (c.segments.empty()) throw InputError("segments: none");
    if (j.contains("leader")) c.leader = scripted_leader_from_json(j.at("leader"));
    const nlohmann::json& config = j.at("config");
    c.mpc_file = config.at("mpc");
    c.vehicle_file = config.at("vehicle");
    c.plant_file = config.at("plant");
    c.network_file = config.at("network");
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": not a falsify case: " + e.what());
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

FalsifyCase read_falsify_case(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": file not found");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
  return falsify_case_from_json(j, path);
}

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FalsifyOutcome, end, completed, start_feasible, min_edge_margin_m, road_margin_m,
                                   road_departures, fallback_steps, failsafe_steps, terminal_relaxed_steps,
                                   candidate_infeasible_steps, solver_failure_steps, distance_m, sim_time_s,
                                   max_speed_mps, min_gap_m, collisions)

nlohmann::json to_json(const FalsifyOutcome& o) { return o; }

FalsifyOutcome falsify_outcome_from_json(const nlohmann::json& j) { return j.get<FalsifyOutcome>(); }

double falsify_objective(const FalsifyOutcome& o, bool with_leader) {
  return with_leader ? std::min(o.road_margin_m, o.min_gap_m) : o.road_margin_m;
}

FalsifyContext load_falsify_context(const FalsifyCase& c) {
  FalsifyContext context;
  context.car = load_vehicle(c.vehicle_file);
  context.plant = load_plant(c.plant_file);
  context.mpc = load_mpc_config(c.mpc_file);
  if (parse_terminal(c.variant) == TerminalVariant::nndk_adaptive) {
    const std::string file = c.network_file.empty() ? context.mpc.nndk.network_file : c.network_file;
    if (file.empty()) throw InputError("nndk-adaptive needs a network file (or mpc.nndk.network_file in " + c.mpc_file + ")");
    context.network = load_nndk_terminal(file);
    context.network_file = file;
  }
  return context;
}

FalsifyRun run_falsify_case(const FalsifyCase& c, const FalsifyContext& context, SegmentSource& source) {
  MpcConfig config = context.mpc;
  config.horizon_s = c.horizon_s;
  config.terminal = parse_terminal(c.variant);
  validate(config, "horizon_s");
  MpcController mpc(config, context.car, context.network);
  Plant plant(context.plant);
  const VehicleParams& car = context.car;
  FalsifyRun out;
  out.segments.push_back(c.segments.at(0));

  const bool whole = c.reveal == RoadReveal::whole;
  if (whole) {
    const RevealState at_start{c.start_s, c.start_d, c.start_mu, c.start_v, 0.0, 0.0};
    for (RoadSegment s = source.next(at_start); !s.empty(); s = source.next(at_start)) out.segments.push_back(s);
  }
  GrowingRoad growing(whole ? concatenated(out.segments) : out.segments[0], !whole);
  Road& road = growing.road();
  bool finished = whole;
  const double a_plan = car.a_comb_max * config.planning_accel_fraction;
  ClosedLoopOptions options;
  options.time_limit_s = c.time_limit_s;
  options.stop_at_departure = true;
  options.stop_at_infeasible_start = true;
  options.start_s = c.start_s;
  options.start_d = c.start_d;
  options.start_mu = c.start_mu;
  options.start_v = c.start_v;
  // Reveals segments while the known road ends within the car's look-ahead.
  options.grow_road = [&](const FrenetPose& now) {
    while (!finished) {
      const double v = plant.rear_axle_speed();
      const double ahead = road_lookahead_m(std::max(growing.top_speed_limit(), v), config.horizon_s, a_plan,
                                            config.adaptive_kmax.stop_distance_factor) -
                           kLookaheadMarginM + c.reveal_margin_m;
      if (road.length() - now.s >= ahead) break;
      const RoadSegment next = source.next({now.s, now.d, now.mu, v, growing.kappa_end(), road.length()});
      if (next.empty()) {
        finished = true;
        growing.close();
        break;
      }
      growing.append(next);
      out.segments.push_back(next);
    }
    return !finished;
  };
  std::optional<ScriptedLeader> leader;
  if (c.leader) {
    leader.emplace(*c.leader, c.start_s + front_overhang_of(car));
    options.leader = &*leader;
  }
  out.run = run_closed_loop(road, mpc, plant, car, options);
  out.road = road;
  const RunResult& run = out.run;
  double run_up_end = 0.0;
  for (const RoadPiece& p : c.segments[0]) run_up_end += p.length;
  const LaneWidths lane0 = c.segments[0].front().widths;
  out.outcome = outcome_of(run, run_up_end, edge_margin(0.0, 0.0, car, lane0));
  return out;
}

FalsifyRun replay_falsify_case(const FalsifyCase& c, const FalsifyContext& context) {
  RecordedSegments source(std::vector<RoadSegment>(c.segments.begin() + 1, c.segments.end()));
  return run_falsify_case(c, context, source);
}

}  // namespace advroad
