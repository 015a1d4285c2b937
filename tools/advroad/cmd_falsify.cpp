// advroad falsify: searches for the road and start state that minimise the
// closed-loop edge margin of one terminal variant, on the dynamic plant (no SUMO),
// with NLopt's CRS2 and a local polish (sim/falsify_search.hpp) over a search space
// of sim/falsify_space.hpp.
//
// What runs in parallel: --jobs independent restarts of the search, each in its own
// process (Ipopt/MUMPS keep global state), each with its share of the budget and its
// own seed; a restart's evaluations run one after the other (CRS2 is sequential).
// Each restart reports every evaluation as a JSON line through a pipe, and its best
// case (with the road it revealed) at its end. The parent merges the evaluations
// round-robin (restart 0's first, restart 1's first, ..., restart 0's second, ...)
// into one sequence, writes falsify.json, the worst case as a replay file, replays
// it (the margin must come out bit for bit) and plots it.
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "cli_common.hpp"
#include "model/error.hpp"
#include "plot/falsify_plots.hpp"
#include "plot/run_plots.hpp"
#include "process_pool.hpp"
#include "shard.hpp"
#include "sim/falsify_search.hpp"
#include "sim/falsify_space.hpp"

namespace advroad::cli {
namespace {

// The objective of an evaluation whose first solve was not accepted (the start is
// outside the controller's feasible set, so the guarantee promises nothing there)
// or that failed: larger than any margin inside a lane.
constexpr double kPenalty = 10.0;

struct FalsifyOptions {
  std::string variant = "dd-adaptive";
  double horizon_s = 2.0;
  std::string space = "road";
  int budget = 100;
  std::uint64_t seed = 1;
  int jobs = 2;
  std::string out;
  FalsifySpaceSpec spec;
  bool no_rate_bound = false;
  double reveal_margin_m = 50.0;
  double time_limit_s = 60.0;
  double local_fraction = 0.25;
  std::string config = default_mpc_file();
  std::string vehicle = default_vehicle_file();
  std::string plant = default_plant_file();
  std::string network;
  ShardOptions shard;
};

// One evaluation as a restart reports it.
struct Evaluation {
  int restart = 0, index = 0;
  std::vector<double> x;
  double objective = kPenalty;
  bool valid = false;  // the start was feasible and the run did not fail
  std::string error;
  FalsifyOutcome outcome;
};

struct Restart {
  std::vector<Evaluation> evaluations;
  nlohmann::json best_case;  // the replay file of its best evaluation
  int best_index = -1;
};

bool write_line(int fd, const nlohmann::json& j) {
  const std::string text = j.dump() + "\n";
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string absolute(const std::string& path) {
  return path.empty() ? path : std::filesystem::absolute(path).lexically_normal().string();
}

// In a restart's process: the search, every evaluation reported as it ends.
int run_restart(const FalsifyOptions& o, const FalsifyCase& base, const FalsifyContext& context, int restart, int budget,
                int fd) {
  const int n = space_dimension(o.spec);
  int index = 0;
  double best = std::numeric_limits<double>::infinity();
  nlohmann::json best_case;
  int best_index = -1;
  bool ok = true;
  const auto objective = [&](const std::vector<double>& x) {
    nlohmann::json line = {{"restart", restart}, {"index", index}, {"x", x}};
    double f = kPenalty;
    FalsifyCase c;
    try {
      c = decode_case(o.spec, context.car, x, base);
      const std::unique_ptr<SegmentSource> source = decode_source(o.spec, context.car, x);
      const FalsifyRun run = run_falsify_case(c, context, *source);
      c.segments = run.segments;
      line["outcome"] = to_json(run.outcome);
      if (run.outcome.start_feasible) f = falsify_objective(run.outcome, c.leader.has_value());
    } catch (const std::exception& e) {
      line["error"] = e.what();
    }
    line["objective"] = f;
    if (f < best) {
      best = f;
      best_case = to_json(c);
      best_index = index;
    }
    ok = write_line(fd, line) && ok;
    ++index;
    if (index % 5 == 0 || index == budget)
      fmt::print(stderr, "[restart {}] {}/{} evaluations, best margin {:.4f} m\n", restart, index, budget, best);
    return f;
  };
  SearchSettings settings;
  settings.dimension = n;
  settings.budget = budget;
  settings.seed = o.seed * 1000003ull + static_cast<std::uint64_t>(restart);
  settings.local_fraction = o.local_fraction;
  settings.random_start = restart > 0;
  minimise_on_unit_cube(settings, objective);
  ok = write_line(fd, {{"restart", restart}, {"best_index", best_index}, {"best_case", best_case}}) && ok;
  return ok ? 0 : 3;
}

Restart parse_report(const std::string& report, std::vector<std::string>& errors) {
  Restart r;
  std::istringstream in(report);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      errors.push_back("a restart wrote a line that is not JSON");
      continue;
    }
    if (j.contains("best_case")) {
      r.best_case = j.at("best_case");
      r.best_index = j.at("best_index");
      continue;
    }
    Evaluation e;
    e.restart = j.at("restart");
    e.index = j.at("index");
    e.x = j.at("x").get<std::vector<double>>();
    e.objective = j.at("objective");
    if (j.contains("error")) {
      e.error = j.at("error");
    } else {
      e.outcome = falsify_outcome_from_json(j.at("outcome"));
      e.valid = e.outcome.start_feasible;
    }
    r.evaluations.push_back(e);
  }
  return r;
}

nlohmann::json evaluation_json(const Evaluation& e) {
  nlohmann::json j = {{"restart", e.restart}, {"index", e.index}, {"objective", e.objective}, {"valid", e.valid}};
  if (!e.error.empty()) j["error"] = e.error;
  if (e.error.empty()) j["outcome"] = to_json(e.outcome);
  return j;
}

// A shard's restart reports, as they came: restarts/<r>.jsonl.
void save_restart_report(const std::filesystem::path& dir, std::size_t restart, const std::string& report) {
  std::filesystem::create_directories(dir / "restarts");
  std::ofstream(dir / "restarts" / (std::to_string(restart) + ".jsonl")) << report;
}

std::string read_restart_report(const ShardSet& shards, std::size_t restart) {
  const std::filesystem::path file = shards.folders[shards.owner[restart]] / "restarts" / (std::to_string(restart) + ".jsonl");
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": the shard has no report of restart " + std::to_string(restart));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void check_inputs(const FalsifyOptions& o) {
  if (o.out.empty()) throw InputError("advroad falsify needs --out DIR");
  if (o.budget < 1) throw InputError("--budget " + std::to_string(o.budget) + " must be at least 1");
  if (o.jobs < 1) throw InputError("--jobs " + std::to_string(o.jobs) + " must be at least 1");
  if (!(o.reveal_margin_m >= 0 && o.reveal_margin_m < 1e4))
    throw InputError("--reveal-margin " + std::to_string(o.reveal_margin_m) + " must be in [0, 1e4)");
  if (!(o.time_limit_s > 0 && o.time_limit_s < 1e5))
    throw InputError("--time-limit " + std::to_string(o.time_limit_s) + " must be positive");
  if (!(o.local_fraction >= 0 && o.local_fraction <= 1))
    throw InputError("--local-fraction " + std::to_string(o.local_fraction) + " must be in [0, 1]");
  try {
    parse_terminal(o.variant);
  } catch (const InputError& e) {
    throw InputError(std::string("--variant: ") + e.what());
  }
}

int run(FalsifyOptions o) {
  check_inputs(o);
  o.spec.space = parse_space(o.space);
  o.spec.rate_bound = !o.no_rate_bound;
  FalsifyCase base;
  base.variant = o.variant;
  base.horizon_s = o.horizon_s;
  base.reveal_margin_m = o.reveal_margin_m;
  base.time_limit_s = o.time_limit_s;
  base.mpc_file = absolute(o.config);
  base.vehicle_file = absolute(o.vehicle);
  base.plant_file = absolute(o.plant);
  base.network_file = absolute(o.network);
  const FalsifyContext context = load_falsify_context(base);
  {
    MpcConfig check = context.mpc;
    check.horizon_s = o.horizon_s;
    validate(check, "--horizon-s");
  }
  o.spec.ts = context.mpc.ts;
  validate(o.spec, context.car);
  // A shard of a falsify run is a share of its restarts (restart r in shard r mod N):
  // each restart's search depends only on its seed and budget, so the merged
  // sequence is the single run's.
  const Shard shard = shard_of(o.shard);
  const int restarts = std::min(o.jobs, o.budget);
  const std::vector<std::size_t> mine = shard_jobs(static_cast<std::size_t>(restarts), shard);
  const ShardSet merged = o.shard.merge.empty() ? ShardSet{} : merge_sources(o.shard.merge, "falsify", static_cast<std::size_t>(restarts));
  const Provenance provenance = output_provenance(
      o.shard, merged,
      {{"mpc", base.mpc_file}, {"vehicle", base.vehicle_file}, {"plant", base.plant_file}, {"network", context.network_file}});
  const std::filesystem::path dir = shard_output_folder(o.out, shard);
  prepare_output_folder(dir);

  std::vector<Restart> results(static_cast<std::size_t>(restarts));
  std::vector<std::string> errors;
  const auto budget_of = [&](int r) { return o.budget / restarts + (r < o.budget % restarts ? 1 : 0); };
  fmt::print(stderr, "falsify: {} space, {} dimensions, {} evaluations in {} restart(s)\n", o.space, space_dimension(o.spec),
             o.budget, restarts);
  if (!o.shard.merge.empty()) {
    for (std::size_t r = 0; r < results.size(); ++r) results[r] = parse_report(read_restart_report(merged, r), errors);
  } else {
    run_in_processes(
        mine.size(), static_cast<int>(mine.size()),
        [&](std::size_t i, int fd) { return run_restart(o, base, context, static_cast<int>(mine[i]), budget_of(static_cast<int>(mine[i])), fd); },
        [&](const TaskEnd& end) {
          const std::size_t r = mine[end.task];
          if (!end.exited_ok()) errors.push_back(fmt::format("restart {} {}", r, end.how()));
          results[r] = parse_report(end.report, errors);
          if (shard.on()) save_restart_report(dir, r, end.report);
        });
  }
  if (shard.on()) write_shard_manifest(dir, "falsify", shard, o.seed, mine, results.size(), {});
  if (shard.on() && mine.empty()) {
    // More shards than restarts: this one has none, which is not a failure (the
    // array's merge waits for every task to end well).
    fmt::print("falsify shard {}/{}: none of the {} restart(s)\n", shard.index, shard.count, restarts);
    return kOk;
  }

  // One sequence, round-robin over the restarts.
  std::vector<Evaluation> all;
  for (std::size_t i = 0;; ++i) {
    bool any = false;
    for (const Restart& r : results)
      if (i < r.evaluations.size()) {
        all.push_back(r.evaluations[i]);
        any = true;
      }
    if (!any) break;
  }
  std::vector<double> objective, best_so_far;
  std::vector<bool> valid;
  int departures = 0, collisions = 0, start_infeasible = 0, failed = 0;
  double best = std::numeric_limits<double>::infinity();
  std::size_t worst = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Evaluation& e = all[i];
    departures += e.valid && e.outcome.road_departures > 0;
    collisions += e.valid && e.outcome.collisions > 0;
    start_infeasible += e.error.empty() && !e.valid;
    failed += !e.error.empty();
    if (e.objective < best) {
      best = e.objective;
      worst = i;
    }
    objective.push_back(e.objective);
    valid.push_back(e.valid);
    best_so_far.push_back(best);
  }
  if (all.empty()) {
    for (const std::string& e : errors) fmt::print(stderr, "error: {}\n", e);
    throw std::runtime_error("no evaluation reported");
  }
  const Evaluation& w = all[worst];
  const nlohmann::json& worst_file = results[static_cast<std::size_t>(w.restart)].best_case;
  if (!worst_file.is_object() || worst_file.value("segments", nlohmann::json::array()).empty()) {
    for (const std::string& e : errors) fmt::print(stderr, "error: {}\n", e);
    throw std::runtime_error(fmt::format("restart {} reported no worst case", w.restart));
  }
  const FalsifyCase worst_case = falsify_case_from_json(worst_file, "worst case");
  std::ofstream(dir / "worst_case.json") << to_json(worst_case).dump(1) << '\n';

  // The replay: the same margin, bit for bit, or the file is not what was found.
  const FalsifyRun replay = replay_falsify_case(worst_case, context);
  const bool exact = w.error.empty() && to_json(replay.outcome) == to_json(w.outcome);
  if (!exact)
    errors.push_back(fmt::format("the replay of the worst case gives margin {:.17g} m, the search {:.17g} m",
                                 replay.outcome.road_margin_m, w.outcome.road_margin_m));
  std::filesystem::create_directories(dir / "worst");
  write_log_csv((dir / "worst" / "log.csv").string(), replay.run.records);
  const std::string title = fmt::format("falsify {} space: {} {:.0f} s, worst margin {:.3f} m", o.space, o.variant, o.horizon_s,
                                        replay.outcome.road_margin_m);
  write_run_plots(replay.run.records, context.car, (dir / "worst").string(), title);
  falsify_road_figure(*replay.road, replay.run.records, title).save((dir / "worst" / "road.png").string());
  falsify_progress_figure(objective, valid, best_so_far,
                          fmt::format("falsify {} space: {} {:.0f} s, {} evaluations in {} restart(s)", o.space, o.variant,
                                      o.horizon_s, all.size(), restarts))
      .save((dir / "progress.png").string());

  nlohmann::json evaluations = nlohmann::json::array();
  for (const Evaluation& e : all) evaluations.push_back(evaluation_json(e));
  nlohmann::json worst_json = evaluation_json(w);
  worst_json["margin_m"] = w.valid ? nlohmann::json(w.outcome.road_margin_m) : nlohmann::json();
  if (worst_case.leader) worst_json["min_gap_m"] = w.valid ? nlohmann::json(w.outcome.min_gap_m) : nlohmann::json();
  worst_json["x"] = w.x;
  worst_json["case_file"] = "worst_case.json";
  worst_json["replay_margin_m"] = replay.outcome.road_margin_m;
  worst_json["replay_exact"] = exact;
  const nlohmann::json summary = {
      {"space", o.space},
      {"variant", o.variant},
      {"horizon_s", o.horizon_s},
      {"budget", o.budget},
      {"seed", o.seed},
      {"jobs", o.jobs},
      {"restarts", restarts},
      {"dimension", space_dimension(o.spec)},
      {"parallel", "independent restarts, one process each; evaluations within a restart sequential"},
      {"evaluations", all.size()},
      {"departures", departures},
      {"collisions", collisions},  // only the leader space has another car
      {"start_infeasible", start_infeasible},
      {"failed_evaluations", failed},
      {"worst", worst_json},
      {"best_so_far", best_so_far},
      {"runs", evaluations},
      {"errors", errors},
      {"provenance", to_json(provenance)}};
  std::ofstream(dir / "falsify.json") << summary.dump(1) << '\n';
  fmt::print("falsify {} {} {:.1f} s: {} evaluations, {} departures, {} collisions, {} infeasible starts; worst margin {:.4f} m ({}), "
             "fallback {}, fail-safe {}, relaxed {}, candidate-infeasible {}\n",
             o.space, o.variant, o.horizon_s, all.size(), departures, collisions, start_infeasible, w.objective, w.outcome.end,
             w.outcome.fallback_steps, w.outcome.failsafe_steps, w.outcome.terminal_relaxed_steps,
             w.outcome.candidate_infeasible_steps);
  for (const std::string& e : errors) fmt::print(stderr, "error: {}\n", e);
  return errors.empty() ? kOk : kFailed;
}

}  // namespace

void add_falsify_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<FalsifyOptions>();
  CLI::App* cmd = app.add_subcommand("falsify", "Search for the road and start state with the smallest closed-loop edge margin");
  cmd->add_option("--variant", o->variant, "Terminal variant")->capture_default_str();
  cmd->add_option("--horizon-s", o->horizon_s, "Prediction horizon [s]")->capture_default_str();
  cmd->add_option("--space", o->space, "Search space: road (known whole), reactive (revealed, signs against the car) or leader (road and a braking car ahead)")
      ->capture_default_str();
  cmd->add_option("--budget", o->budget, "Closed-loop evaluations in all")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the search")->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "Parallel restarts (processes)")->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder (falsify.json, worst_case.json, worst/, progress.png)");
  FalsifySpaceSpec& s = o->spec;
  cmd->add_option("--knots", s.knots, "Curvature knots after the run-up (10 to 30)")->capture_default_str();
  cmd->add_option("--kappa-max", s.kappa_max, "Curvature bound [1/m]")->capture_default_str();
  cmd->add_flag("--no-rate-bound", o->no_rate_bound, "Curvature changes over 1 m instead of at the curvature-rate bound");
  cmd->add_option("--steering-rate", s.steering_rate, "Steering-rate limit of the proposition [rad/step]")->capture_default_str();
  cmd->add_option("--hold-min", s.hold_min_m, "Shortest hold of a knot's curvature [m]")->capture_default_str();
  cmd->add_option("--hold-max", s.hold_max_m, "Longest hold of a knot's curvature [m]")->capture_default_str();
  cmd->add_option("--run-up", s.run_up_m, "Straight before the first knot [m]")->capture_default_str();
  cmd->add_option("--half-width", s.half_width, "Lane half-width [m]")->capture_default_str();
  cmd->add_option("--speed-limit-min", s.speed_limit_min, "Lowest speed limit searched [m/s]")->capture_default_str();
  cmd->add_option("--speed-limit-max", s.speed_limit_max, "Highest speed limit searched [m/s] (at most 22.2)")->capture_default_str();
  cmd->add_option("--start-d-fraction", s.start_d_fraction, "Start offset: at most this fraction of the free room")
      ->capture_default_str();
  cmd->add_option("--start-mu", s.start_mu_max, "Start heading: at most this [rad]")->capture_default_str();
  cmd->add_option("--brakings", s.brakings, "leader: brakings of the car ahead searched (1 to 20)")->capture_default_str();
  cmd->add_option("--leader-decel", s.leader_decel, "leader: its worst-case deceleration b_L [m/s^2]")->capture_default_str();
  cmd->add_option("--standstill-gap", s.standstill_gap_m, "leader: standstill gap g_0 [m]")->capture_default_str();
  cmd->add_option("--braking-window", s.braking_window_s, "leader: brakings start within this time of the start [s]")
      ->capture_default_str();
  cmd->add_option("--leader-gap-max", s.leader_gap_max_m, "leader: start gap beyond what the ego needs to stop, at most [m]")
      ->capture_default_str();
  cmd->add_option("--reveal-margin", o->reveal_margin_m, "reactive: look-ahead margin beyond horizon + stopping distances [m]")
      ->capture_default_str();
  cmd->add_option("--time-limit", o->time_limit_s, "Time limit per evaluation [s]")->capture_default_str();
  cmd->add_option("--local-fraction", o->local_fraction, "Share of each restart's budget for the local polish")->capture_default_str();
  cmd->add_option("--config", o->config, "MPC configuration")->capture_default_str();
  cmd->add_option("--vehicle", o->vehicle, "Vehicle parameters")->capture_default_str();
  cmd->add_option("--plant", o->plant, "Plant parameters")->capture_default_str();
  cmd->add_option("--network", o->network, "NNDK network for nndk-adaptive (default: mpc.nndk.network_file of --config)");
  add_shard_options(cmd, o->shard);
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace advroad::cli
