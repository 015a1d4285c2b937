// advroad stress: every terminal variant on every random adversarial road, closed
// loop on the plant (no SUMO). Each run is a child process (Ipopt/MUMPS keep global
// state, so processes rather than threads), --jobs at a time, reporting its outcome
// as a JSON line through a pipe. Every input is checked before the output folder is
// created; a worker that dies is reported, not silently missing from the tables.
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_common.hpp"
#include "model/error.hpp"
#include "mpc/nndk_terminal.hpp"
#include "process_pool.hpp"
#include "safeset/discriminating_domain.hpp"
#include "sim/falsify_case.hpp"
#include "shard.hpp"
#include "sim/stress.hpp"

namespace advroad::cli {
namespace {

struct StressOptions {
  int roads = 20;
  std::uint64_t seed = 1;
  std::string variants = "none,dd-adaptive,dd-fixed";
  double horizon_s = 2.0;
  int jobs = 2;
  std::string out;
  double kappa_max = 0.05;
  double length_m = 300.0;
  double run_up_m = 30.0;
  double half_width = 1.5;
  double speed_limit = 13.89;
  double steering_rate = 0.02;
  double time_limit_s = 120.0;
  std::string config = default_mpc_file();
  std::string vehicle = default_vehicle_file();
  std::string plant = default_plant_file();
  std::string network;  // nndk-adaptive; empty: the --config file's mpc.nndk.network_file
  std::string replay;   // a case file of advroad falsify (falsify_case.json)
  double start_v = 0.0;
  bool no_rate_bound = false;
  bool leader = false;
  RandomLeaderSpec leader_spec;
  bool logs = false;
  ShardOptions shard;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// In a task's child process: one run, reported as a JSON line (its error as one too).
int run_case(const StressSetup& setup, const StressCase& c, int fd) {
  nlohmann::json line;
  try {
    line = to_json(run_stress_case(setup, c));
  } catch (const std::exception& e) {
    line = {{"road", c.road}, {"variant", c.variant}, {"error", e.what()}};
  }
  const std::string text = line.dump() + "\n";
  return ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) ? 0 : 3;
}

void check_positive(const char* option, double value) {
  if (!(value > 0) || !std::isfinite(value))
    throw InputError(std::string(option) + " " + std::to_string(value) + " must be a positive number");
}

// --replay FILE: the one case, run as advroad falsify ran it; its outcome on stdout
// (the margin with every digit) and, with --out, log.csv and outcome.json there.
int replay(const StressOptions& o) {
  const FalsifyCase c = read_falsify_case(o.replay);
  const FalsifyContext context = load_falsify_context(c);
  if (!o.out.empty()) prepare_output_folder(o.out);
  const FalsifyRun run = replay_falsify_case(c, context);
  const nlohmann::json outcome = to_json(run.outcome);
  if (!o.out.empty()) {
    const std::filesystem::path dir(o.out);
    write_log_csv((dir / "log.csv").string(), run.run.records);
    std::ofstream(dir / "outcome.json") << outcome.dump(1) << '\n';
  }
  std::printf("%s\n", outcome.dump().c_str());
  return run.outcome.road_departures > 0 || run.outcome.collisions > 0 ? kFailed : kOk;
}

// --merge: each case's outcome from the stress.json of the shard that ran it, and the
// shards' errors; returns how many cases reported.
std::size_t read_shard_outcomes(const ShardSet& shards, const std::vector<StressCase>& cases, std::vector<StressOutcome>& outcomes,
                                std::vector<std::string>& errors) {
  std::vector<nlohmann::json> results;
  for (const std::filesystem::path& f : shards.folders) {
    const std::filesystem::path file = f / "stress.json";
    std::ifstream in(file);
    try {
      results.push_back(nlohmann::json::parse(in));
      for (const nlohmann::json& e : results.back().at("errors")) errors.push_back(e.get<std::string>());
    } catch (const nlohmann::json::exception& e) {
      throw InputError(file.string() + ": not the stress.json of a shard: " + e.what());
    }
  }
  std::size_t reported = 0;
  for (std::size_t i = 0; i < cases.size(); ++i)
    for (const nlohmann::json& r : results[shards.owner[i]].at("runs"))
      if (r.at("road") == cases[i].road && r.at("variant") == cases[i].variant) {
        outcomes.push_back(stress_outcome_from_json(r));
        ++reported;
        break;
      }
  return reported;
}

int run(const StressOptions& o) {
  if (!o.replay.empty()) return replay(o);
  if (o.out.empty()) throw InputError("advroad stress needs --out DIR");
  if (o.roads < 1) throw InputError("--roads must be at least 1");
  if (o.jobs < 1) throw InputError("--jobs must be at least 1");
  const Shard shard = shard_of(o.shard);
  check_positive("--kappa-max", o.kappa_max);
  check_positive("--length", o.length_m);
  check_positive("--half-width", o.half_width);
  check_positive("--speed-limit", o.speed_limit);
  check_positive("--steering-rate", o.steering_rate);
  check_positive("--time-limit", o.time_limit_s);
  if (!(o.start_v >= 0 && o.start_v <= o.speed_limit))
    throw InputError("--start-speed " + std::to_string(o.start_v) + " must be in [0, --speed-limit]");
  if (o.leader) validate(o.leader_spec);
  if (!(o.run_up_m >= 0 && o.run_up_m < o.length_m))
    throw InputError("--run-up " + std::to_string(o.run_up_m) + " must be in [0, --length)");
  StressSetup setup;
  setup.car = load_vehicle(o.vehicle);
  setup.plant = load_plant(o.plant);
  setup.mpc = load_mpc_config(o.config);
  setup.mpc.horizon_s = o.horizon_s;
  validate(setup.mpc, "--horizon-s");
  setup.seed = o.seed;
  setup.time_limit_s = o.time_limit_s;
  setup.road = {o.kappa_max, o.length_m, o.half_width, o.speed_limit, o.steering_rate, setup.mpc.ts};
  setup.road.straight_start_m = o.run_up_m;
  setup.road.rate_bound = !o.no_rate_bound;
  setup.start_v = o.start_v;
  setup.leader = o.leader;
  setup.leader_spec = o.leader_spec;
  if (o.logs) setup.log_dir = (shard_output_folder(o.out, shard) / "logs").string();
  try {
    check_dd_parameters(o.kappa_max, setup.car, {o.half_width, o.half_width});
  } catch (const InputError& e) {
    throw InputError(std::string("--kappa-max / --half-width: ") + e.what());
  }
  const std::vector<std::string> variants = split(o.variants);
  if (variants.empty()) throw InputError("--variants lists no variant");
  std::vector<StressCase> cases;
  for (int road = 0; road < o.roads; ++road)
    for (const std::string& v : variants) {
      try {
        parse_terminal(v);  // every name checked before any work
      } catch (const InputError& e) {
        throw InputError(std::string("--variants: ") + e.what());
      }
      cases.push_back({road, v});
    }
  std::string network_file;  // the network loaded, if any
  if (std::find(variants.begin(), variants.end(), terminal_name(TerminalVariant::nndk_adaptive)) != variants.end()) {
    network_file = o.network.empty() ? setup.mpc.nndk.network_file : o.network;
    if (network_file.empty()) throw InputError("nndk-adaptive needs --network FILE (or mpc.nndk.network_file in --config)");
    setup.network = load_nndk_terminal(network_file);  // InputError naming the file; loaded once for every worker
  }
  const std::vector<std::size_t> mine = shard_jobs(cases.size(), shard);
  const ShardSet merged = o.shard.merge.empty() ? ShardSet{} : merge_sources(o.shard.merge, "stress", cases.size());
  const Provenance provenance =
      output_provenance(o.shard, merged, {{"mpc", o.config}, {"vehicle", o.vehicle}, {"plant", o.plant}, {"network", network_file}});
  const std::filesystem::path dir = shard_output_folder(o.out, shard);
  prepare_output_folder(dir);

  std::vector<StressOutcome> outcomes;
  std::vector<std::string> errors;
  std::size_t reported = 0;
  if (!o.shard.merge.empty()) reported = read_shard_outcomes(merged, cases, outcomes, errors);
  const int jobs = std::min<int>(o.jobs, static_cast<int>(mine.size()));
  run_in_processes(
      o.shard.merge.empty() ? mine.size() : 0, jobs, [&](std::size_t i, int fd) { return run_case(setup, cases[mine[i]], fd); },
      [&](const TaskEnd& end) {
        const StressCase& c = cases[mine[end.task]];
        if (!end.exited_ok()) errors.push_back("a worker process (" + c.variant + " road " + std::to_string(c.road) + ") " + end.how());
        nlohmann::json j;
        try {
          j = nlohmann::json::parse(end.report);
        } catch (const nlohmann::json::exception&) {
          return;  // no report: counted below
        }
        ++reported;
        if (j.contains("error")) {
          errors.push_back(fmt::format("{} road {}: {}", c.variant, c.road, j.at("error").get<std::string>()));
          fmt::print(stderr, "[{}/{}] {} road {}: error\n", end.finished, end.total, c.variant, c.road);
          return;
        }
        outcomes.push_back(stress_outcome_from_json(j));
        const StressOutcome& r = outcomes.back();
        fmt::print(stderr, "[{}/{}] {:<14} road {:4}: {:<12} departures {}, fallbacks {}, fail-safe {}, relaxed {}, candidate-infeasible {}{}\n",
                   end.finished, end.total, r.variant, r.road, r.completed ? "completed" : r.end, r.road_departures, r.fallback_steps,
                   r.failsafe_steps, r.terminal_relaxed_steps, r.candidate_infeasible_steps,
                   r.leader ? fmt::format(", collisions {}, min gap {:.2f} m", r.collisions, r.min_gap_m) : std::string());
      });
  const std::size_t expected = o.shard.merge.empty() ? mine.size() : cases.size();
  if (reported < expected)
    errors.push_back(std::to_string(expected - reported) + " of " + std::to_string(expected) + " runs did not report");

  std::sort(outcomes.begin(), outcomes.end(), [](const StressOutcome& a, const StressOutcome& b) {
    return a.road != b.road ? a.road < b.road : a.variant < b.variant;
  });
  std::vector<StressSummary> rows = summarise(outcomes);
  // Rows in the order the variants were asked for.
  std::stable_sort(rows.begin(), rows.end(), [&](const StressSummary& a, const StressSummary& b) {
    return std::find(variants.begin(), variants.end(), a.variant) < std::find(variants.begin(), variants.end(), b.variant);
  });
  std::ofstream(dir / "stress.md") << stress_table_markdown(rows);
  std::ofstream(dir / "stress.csv") << stress_table_csv(rows);
  nlohmann::json all = nlohmann::json::array();
  for (const StressOutcome& r : outcomes) all.push_back(to_json(r));
  nlohmann::json summary = {{"roads", o.roads},         {"seed", o.seed},           {"kappa_max", o.kappa_max},
                            {"length_m", o.length_m},   {"run_up_m", o.run_up_m},   {"half_width", o.half_width},
                            {"speed_limit", o.speed_limit}, {"horizon_s", o.horizon_s}, {"steering_rate", o.steering_rate},
                            {"variants", variants},     {"runs", all},              {"errors", errors},
                            {"start_speed", o.start_v}, {"rate_bound", !o.no_rate_bound},
                            {"provenance", to_json(provenance)}};
  if (o.leader)
    summary["leader"] = {{"worst_decel_mps2", o.leader_spec.worst_decel_mps2},
                         {"standstill_gap_m", o.leader_spec.standstill_gap_m},
                         {"brakings_max", o.leader_spec.brakings_max}};
  std::ofstream(dir / "stress.json") << summary.dump(1) << '\n';
  if (shard.on()) write_shard_manifest(dir, "stress", shard, o.seed, mine, cases.size(), {"--jobs"});
  std::printf("%s", stress_table_markdown(rows).c_str());
  for (const std::string& e : errors) std::fprintf(stderr, "error: %s\n", e.c_str());
  return errors.empty() ? kOk : kFailed;
}

}  // namespace

void add_stress_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<StressOptions>();
  CLI::App* cmd = app.add_subcommand("stress", "Run terminal variants on random adversarial roads (closed loop, no SUMO)");
  cmd->add_option("--roads", o->roads, "Number of random roads")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the road family")->capture_default_str();
  cmd->add_option("--variants", o->variants, "Comma-separated terminal variants")->capture_default_str();
  cmd->add_option("--horizon-s", o->horizon_s, "Prediction horizon [s]")->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "Worker processes")->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder (stress.md, stress.csv, stress.json)");
  cmd->add_option("--kappa-max", o->kappa_max, "Curvature bound of the roads [1/m]")->capture_default_str();
  cmd->add_option("--length", o->length_m, "Road length [m], the run-up included")->capture_default_str();
  cmd->add_option("--run-up", o->run_up_m, "Straight at the start of every road, before the adversary plays [m]")->capture_default_str();
  cmd->add_option("--half-width", o->half_width, "Lane half-width [m]")->capture_default_str();
  cmd->add_option("--speed-limit", o->speed_limit, "Speed limit [m/s]")->capture_default_str();
  cmd->add_option("--steering-rate", o->steering_rate, "Steering-rate limit of the proposition [rad/step]")->capture_default_str();
  cmd->add_option("--time-limit", o->time_limit_s, "Time limit per run [s]")->capture_default_str();
  cmd->add_option("--config", o->config, "MPC configuration")->capture_default_str();
  cmd->add_option("--vehicle", o->vehicle, "Vehicle parameters")->capture_default_str();
  cmd->add_option("--plant", o->plant, "Plant parameters")->capture_default_str();
  cmd->add_option("--network", o->network, "NNDK network for nndk-adaptive (default: mpc.nndk.network_file of --config)");
  cmd->add_option("--start-speed", o->start_v, "Start speed [m/s], up to --speed-limit")->capture_default_str();
  cmd->add_flag("--no-rate-bound", o->no_rate_bound, "Curvature changes over 1 m instead of at the curvature-rate bound");
  cmd->add_flag("--leader", o->leader, "A car ahead on every road that brakes at random times at up to b_L and stops");
  cmd->add_option("--leader-decel", o->leader_spec.worst_decel_mps2, "--leader: its worst-case deceleration b_L [m/s^2]")
      ->capture_default_str();
  cmd->add_option("--leader-brakings", o->leader_spec.brakings_max, "--leader: at most this many brakings per road")
      ->capture_default_str();
  cmd->add_option("--standstill-gap", o->leader_spec.standstill_gap_m, "--leader: standstill gap g_0 [m]")->capture_default_str();
  cmd->add_flag("--logs", o->logs, "Write each case's per-step log to <--out>/logs/<variant>-road-<road>/log.csv");
  cmd->add_option("--replay", o->replay, "Run one case file of advroad falsify (worst_case.json) instead of random roads");
  add_shard_options(cmd, o->shard);
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace advroad::cli
