#include "sim/stress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "safeset/discriminating_domain.hpp"
#include "sim/closed_loop.hpp"
#include "sim/scripted_leader.hpp"

namespace advroad {

StressOutcome run_stress_case(const StressSetup& setup, const StressCase& c) {
  const Road road = random_road(setup.road, setup.car, setup.seed, c.road);
  MpcConfig config = setup.mpc;
  config.terminal = parse_terminal(c.variant);
  MpcController mpc(config, setup.car, setup.network);
  Plant plant(setup.plant, Plant::state_from_centre_pose(road.pose(0.0), 0.0, setup.plant));
  ClosedLoopOptions options;
  options.time_limit_s = setup.time_limit_s;
  options.start_s = 1.0;
  options.start_v = setup.start_v;
  options.stop_at_departure = true;
  std::optional<ScriptedLeader> leader;
  if (setup.leader) {
    const double top = std::min(setup.road.speed_limit, dd_speed_bound(0.0, setup.road.kappa_max, setup.car.v_cap, setup.car));
    const double ego_decel = setup.car.a_comb_max * config.planning_accel_fraction;
    leader.emplace(random_leader(setup.leader_spec, top, setup.start_v, ego_decel, setup.seed, c.road),
                   options.start_s + front_overhang_of(setup.car));
    options.leader = &*leader;
  }
  const RunResult run = run_closed_loop(road, mpc, plant, setup.car, options);
  if (!setup.log_dir.empty()) {
    const std::filesystem::path dir = std::filesystem::path(setup.log_dir) / fmt::format("{}-road-{}", c.variant, c.road);
    std::filesystem::create_directories(dir);
    write_log_csv((dir / "log.csv").string(), run.records);
  }
  StressOutcome o;
  o.road = c.road;
  o.variant = c.variant;
  o.completed = run.metrics.completed;
  o.end = outcome_name(run.end);
  o.road_departures = run.metrics.road_departures;
  o.fallback_steps = run.metrics.fallback_steps;
  o.failsafe_steps = run.metrics.failsafe_steps;
  o.min_edge_margin_m = run.metrics.min_edge_margin_m;
  o.mean_speed_mps = run.metrics.sim_time_s > 0 ? run.metrics.distance_m / run.metrics.sim_time_s : 0.0;
  o.solve_time_mean_s = run.metrics.solve_time_mean_s;
  o.terminal_relaxed_steps = run.metrics.terminal_relaxed_steps;
  o.max_kmax_gap = run.metrics.max_kmax_gap;
  o.candidate_infeasible_steps = run.metrics.candidate_infeasible_steps;
  o.solver_failure_steps = run.metrics.solver_failure_steps;
  o.start_feasible = !run.records.empty() && accepted_with_terminal_set(run.records.front());
  o.leader = setup.leader;
  o.min_gap_m = run.min_gap_m.value_or(0.0);
  o.collisions = run.collisions;
  return o;
}

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(StressOutcome, road, variant, completed, end, road_departures, fallback_steps,
                                   failsafe_steps, min_edge_margin_m, mean_speed_mps, solve_time_mean_s,
                                   terminal_relaxed_steps, max_kmax_gap, candidate_infeasible_steps,
                                   solver_failure_steps, start_feasible, leader, min_gap_m, collisions)

nlohmann::json to_json(const StressOutcome& o) { return o; }

StressOutcome stress_outcome_from_json(const nlohmann::json& j) { return j.get<StressOutcome>(); }

std::vector<StressSummary> summarise(const std::vector<StressOutcome>& outcomes) {
  std::vector<StressSummary> rows;
  std::map<std::string, std::size_t> index;
  for (const StressOutcome& o : outcomes) {
    auto [it, fresh] = index.try_emplace(o.variant, rows.size());
    if (fresh) {
      rows.push_back({});
      rows.back().variant = o.variant;
      rows.back().min_edge_margin_m = o.min_edge_margin_m;
    }
    StressSummary& r = rows[it->second];
    ++r.roads;
    r.completed += o.completed;
    r.roads_with_departures += o.road_departures > 0;
    r.road_departures += o.road_departures;
    r.fallback_steps += o.fallback_steps;
    r.failsafe_steps += o.failsafe_steps;
    r.min_edge_margin_m = std::min(r.min_edge_margin_m, o.min_edge_margin_m);
    r.mean_speed_mps += o.mean_speed_mps;
    r.solve_time_mean_s += o.solve_time_mean_s;
    r.terminal_relaxed_steps += o.terminal_relaxed_steps;
    r.max_kmax_gap = std::max(r.max_kmax_gap, o.max_kmax_gap);
    r.candidate_infeasible_steps += o.candidate_infeasible_steps;
    r.solver_failure_steps += o.solver_failure_steps;
    r.start_infeasible += !o.start_feasible;
    if (o.leader) {
      r.min_gap_m = r.leader_runs == 0 ? o.min_gap_m : std::min(r.min_gap_m, o.min_gap_m);
      ++r.leader_runs;
      r.collisions += o.collisions;
    }
  }
  for (StressSummary& r : rows) {
    r.mean_speed_mps /= r.roads;
    r.solve_time_mean_s /= r.roads;
  }
  return rows;
}

namespace {

bool has_extra_columns(const std::vector<StressSummary>& rows) {
  return std::any_of(rows.begin(), rows.end(), [](const StressSummary& r) { return r.leader_runs > 0 || r.start_infeasible > 0; });
}

}  // namespace

std::string stress_table_markdown(const std::vector<StressSummary>& rows) {
  std::ostringstream out;
  out << "| variant | roads | completed | roads with departures | departure steps | fallback steps | "
         "fail-safe steps | min edge margin [m] | mean speed [m/s] | mean solve [ms] | relaxed terminal steps | "
         "max kmax gap [1/m] | candidate-infeasible steps | solver failures |";
  const bool extra = has_extra_columns(rows);
  out << (extra ? " start infeasible | collisions | min gap [m] |\n" : "\n");
  out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|" << (extra ? "---|---|---|" : "") << "\n";
  for (const StressSummary& r : rows) {
    out << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {:.3f} | {:.2f} | {:.2f} | {} | {:.4f} | {} | {} |", r.variant,
                       r.roads, r.completed, r.roads_with_departures, r.road_departures, r.fallback_steps, r.failsafe_steps,
                       r.min_edge_margin_m, r.mean_speed_mps, 1e3 * r.solve_time_mean_s, r.terminal_relaxed_steps,
                       r.max_kmax_gap, r.candidate_infeasible_steps, r.solver_failure_steps);
    if (extra)
      out << fmt::format(" {} | {} | {} |", r.start_infeasible, r.collisions,
                         r.leader_runs > 0 ? fmt::format("{:.3f}", r.min_gap_m) : std::string("-"));
    out << "\n";
  }
  return out.str();
}

std::string stress_table_csv(const std::vector<StressSummary>& rows) {
  std::ostringstream out;
  out << "variant,roads,completed,roads_with_departures,road_departures,fallback_steps,failsafe_steps,"
         "min_edge_margin_m,mean_speed_mps,solve_time_mean_s,terminal_relaxed_steps,max_kmax_gap,"
         "candidate_infeasible_steps,solver_failure_steps";
  const bool extra = has_extra_columns(rows);
  out << (extra ? ",start_infeasible,collisions,min_gap_m\n" : "\n");
  for (const StressSummary& r : rows) {
    out << r.variant << ',' << r.roads << ',' << r.completed << ',' << r.roads_with_departures << ',' << r.road_departures << ','
        << r.fallback_steps << ',' << r.failsafe_steps << ',' << r.min_edge_margin_m << ','
        << r.mean_speed_mps << ',' << r.solve_time_mean_s << ',' << r.terminal_relaxed_steps << ',' << r.max_kmax_gap << ','
        << r.candidate_infeasible_steps << ',' << r.solver_failure_steps;
    if (extra) {
      out << ',' << r.start_infeasible << ',' << r.collisions << ',';
      if (r.leader_runs > 0) out << r.min_gap_m;
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace advroad
