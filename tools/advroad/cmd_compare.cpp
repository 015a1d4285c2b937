// advroad compare: every terminal variant on every scenario, each as its own
// `advroad run` process (libsumo holds one simulation per process), --jobs at a
// time; then the paper's table (ours beside the paper's figures), lane-keeping rows
// and overlay plots per road.
//
// With --shares (a scenario with a fleet), the variants are fleet shares instead:
// one run per share, the same variant and seed, and the table of the network's and
// the fleet's figures per share (share_table.hpp); share 0 runs with SUMO's driver on
// the ego (advroad run --ego-driver sumo), so that no vehicle is controlled.
//
// A run that fails its task (leaves the road, say) is a result and goes into the
// table; a run that produced no metrics (bad input, a crash) is an error of the
// comparison: the table still gets written, and the exit code is 1.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "cli_common.hpp"
#include "compare_table.hpp"
#include "model/error.hpp"
#include "model/vehicle.hpp"
#include "mpc/mpc_config.hpp"
#include "plot/run_plots.hpp"
#include "process_pool.hpp"
#include "scenario.hpp"
#include "compare_shares.hpp"
#include "shard.hpp"
#include "sim/metric_schema.hpp"
#include "subcommand_program.hpp"

namespace advroad::cli {
namespace {

namespace fs = std::filesystem;

struct CompareOptions {
  std::vector<std::string> scenarios;
  std::string variants = kDefaultVariants;
  bool variants_given = false;  // --variants on the command line
  std::string shares;           // --shares: the runs are these fleet shares
  bool shares_given = false;
  int jobs = 2;
  // Of each --shares run's solves (advroad run --threads). Not one per core: --jobs runs
  // at a time share the cores already (the results do not depend on it).
  int threads = 1;
  std::string out;
  ShardOptions shard;
};

// One `advroad run` child.
struct Job {
  std::size_t road = 0;
  std::string terminal;
  double horizon_s = 0.0;
  std::optional<double> share;  // --shares: the fleet's share
  std::string label;  // "city dd-adaptive@2 (2 s)"
  fs::path dir;
  // After it ended:
  std::optional<nlohmann::json> metrics;
  std::string error;
  double wall_s = 0.0;
};

struct Road {
  Scenario scenario;
  std::vector<std::size_t> job_of_variant;  // per --variants item (per --shares item)
};

// The same checks `advroad run` makes before it starts SUMO, so that a typo in the
// 11th variant stops the comparison before the first run rather than after it.
void check_run_settings(const Scenario& sc, const std::string& terminal, double horizon_s, const std::string& item) {
  const std::string origin = sc.file + " with --variants item '" + item + "'";
  MpcConfig config = load_mpc_config(sc.controller.config_file.empty() ? default_mpc_file() : sc.controller.config_file);
  config.terminal = parse_terminal(terminal);
  config.horizon_s = horizon_s;
  validate(config, origin);
  if (config.terminal == TerminalVariant::nndk_adaptive && sc.controller.network_file.empty() && config.nndk.network_file.empty())
    throw InputError(origin + ": nndk-adaptive needs the network file (key controller.network, e.g. ../models/nndk_elu_3x16.json)");
}

// In the forked child: execs `advroad run` (its program, advroad-run), its output going to DIR/run.log.
int exec_run(const Job& job, const Scenario& sc, const fs::path& program, int threads) {
  std::vector<std::string> args = {"advroad",     "run", sc.file, "--terminal", job.terminal, "--horizon-s", format_seconds(job.horizon_s),
                                   "--out",       job.dir.string()};
  if (job.share) {
    args.insert(args.end(), {"--fleet-share", format_share(*job.share), "--threads", std::to_string(threads)});
    if (*job.share == 0.0) args.insert(args.end(), {"--ego-driver", "sumo"});  // no controlled vehicle at all
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (job.dir / "run.log").string();
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  ::execv(program.c_str(), argv.data());
  std::fprintf(stderr, "advroad compare: cannot run %s: %s\n", program.c_str(), std::strerror(errno));
  return 127;
}

// The last line of the run's log that says what went wrong (else its last line).
std::string reason_from_log(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last, reason;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.find("error:") != std::string::npos || line.find("failed:") != std::string::npos) reason = line;
  }
  return reason.empty() ? last : reason;
}

// Reads the run's metrics.json; else `why` says why not.
bool read_metrics(Job& job, std::string& why) {
  const fs::path metrics = job.dir / "metrics.json";
  try {
    std::ifstream in(metrics);
    job.metrics = nlohmann::json::parse(in);
    if (!job.metrics->is_object()) throw std::runtime_error("not a JSON object");
    return true;
  } catch (const std::exception& e) {
    job.metrics.reset();
    why = metrics.string() + " is not readable: " + e.what();
    return false;
  }
}

// Reads what a finished child left: metrics.json when it exited 0 (completed) or 1
// (the task failed); anything else is an error of the comparison.
void collect(Job& job, const TaskEnd& end) {
  const fs::path log = job.dir / "run.log";
  const int code = WIFEXITED(end.status) ? WEXITSTATUS(end.status) : -1;
  std::string why;
  if (WIFSIGNALED(end.status)) {
    why = end.how();
  } else if (code != kOk && code != kFailed) {
    why = end.how();
    if (const std::string reason = reason_from_log(log); !reason.empty()) why += ": " + reason;
  } else if (!fs::exists(job.dir / "metrics.json")) {
    why = end.how() + " without metrics.json";
  } else if (read_metrics(job, why)) {
    return;
  }
  job.error = why + " (log: " + log.string() + ")";
}

// --merge: the run's folder copied from the shard that ran it, its metrics read.
void collect_from_shard(Job& job, const fs::path& out, const fs::path& shard) {
  const fs::path from = shard / job.dir.lexically_relative(out);
  std::error_code ec;
  if (!fs::is_directory(from, ec)) {
    job.error = from.string() + ": the shard has no folder for this run";
    return;
  }
  fs::copy(from, job.dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  std::string why = "no metrics.json";
  if (!fs::exists(job.dir / "metrics.json") || !read_metrics(job, why)) job.error = why + " (log: " + (job.dir / "run.log").string() + ")";
}

std::string summary(const Job& job) {
  if (!job.metrics) return "ERROR, no metrics: " + job.error;
  const nlohmann::json& m = *job.metrics;
  auto num = [&](const char* key) { return m.contains(key) && m[key].is_number() ? m[key].get<double>() : NAN; };
  namespace k = metric_key;
  const std::string outcome = m.value(k::outcome, std::string("?"));
  if (job.share)
    return fmt::format("{}, {:.0f} controlled vehicles, {:.0f} trips, mean time loss {:.2f} s, fleet collisions {:.0f} [{:.0f} s wall]",
                       outcome, num("controlled_vehicles"), num("network_trips"), num("network_mean_time_loss_s"),
                       num("fleet_collisions"), job.wall_s);
  return fmt::format("{}, {:.0f} m in {:.1f} s, v max {:.2f} m/s, max |d| {:.3f} m, mean solve {:.1f} ms, fallbacks {:.0f} [{:.0f} s wall]",
                     outcome, num(k::distance_m), num(k::sim_time_s), num(k::v_max_mps), num(k::max_abs_d_m),
                     1e3 * num(k::solve_time_mean_s), num(k::fallback_steps), job.wall_s);
}

// Runs the jobs `mine`, at most `parallel` at a time, printing a line per finished run.
void run_jobs(std::vector<Job>& jobs, const std::vector<std::size_t>& mine, const std::vector<Road>& roads, int parallel, int threads) {
  const fs::path run_program = subcommand_program("run");
  run_in_processes(
      mine.size(), parallel,
      [&](std::size_t i, int) { return exec_run(jobs[mine[i]], roads[jobs[mine[i]].road].scenario, run_program, threads); },
      [&](const TaskEnd& end) {
        Job& job = jobs[mine[end.task]];
        job.wall_s = end.wall_s;
        collect(job, end);
        std::fprintf(stderr, "[%zu/%zu] %s: %s\n", end.finished, end.total, job.label.c_str(), summary(job).c_str());
      });
}

// Writes `text` to `path` through a temporary file, so that a reader never sees half.
void write_file(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw std::runtime_error(path.string() + ": cannot be written");
  }
  fs::rename(tmp, path);
}

std::vector<std::string> write_overlays(const std::vector<VariantSpec>& variants, const std::vector<Road>& roads,
                                        const std::vector<Job>& jobs, const fs::path& out) {
  std::vector<std::string> written;
  for (const Road& road : roads) {
    std::vector<LabelledRun> runs;
    for (std::size_t i = 0; i < variants.size(); ++i) {
      const Job& job = jobs[road.job_of_variant[i]];
      const fs::path log = job.dir / "log.csv";
      if (!job.metrics || !fs::exists(log)) continue;
      std::string label = job.terminal + " @ " + format_seconds(job.horizon_s) + " s";
      const std::string outcome = job.metrics->value(metric_key::outcome, std::string());
      if (outcome != "completed") label += " (" + outcome + ")";
      try {
        runs.push_back({label, read_log_csv(log.string())});
      } catch (const InputError& e) {
        std::fprintf(stderr, "advroad compare: warning: %s left out of the plots: %s\n", job.label.c_str(), e.what());
      }
    }
    if (runs.empty()) continue;
    const VehicleParams car = load_vehicle(road.scenario.ego.vehicle_file);
    for (const std::string& p : write_run_overlay(runs, car, (out / road.scenario.name).string(), road.scenario.name + ", terminal variants"))
      written.push_back(p);
  }
  return written;
}

std::string markdown_document(const CompareOptions& o, const std::vector<VariantSpec>& variants, const std::vector<RoadRuns>& table,
                              const std::vector<std::string>& plots, const fs::path& out, std::size_t runs) {
  std::string doc = "# Terminal variants compared (advroad compare)\n\n";
  doc += "Scenarios:";
  for (const std::string& s : o.scenarios) doc += " " + s;
  doc += ". " + std::to_string(runs) + " runs, " + std::to_string(o.jobs) + " at a time.\n\n";
  doc += comparison_markdown(variants, table);
  doc +=
      "\nMean solve time: wall clock per MPC solve on this machine (parallel runs share its cores); the paper's "
      "figures (in parentheses, SPEC section 7) are Julia/JuMP + IPOPT on an AMD 3900X. Mean combined "
      "acceleration: sqrt(a_lat^2 + a_long^2) of the plant. `@long` is the scenario's controller.long_horizon_s.\n";
  if (!plots.empty()) {
    doc += "\nOverlay plots:";
    for (const std::string& p : plots) doc += " " + fs::relative(p, out).string();
    doc += "\n";
  }
  doc += "\nEach run's folder: <road>/<terminal>-<horizon>s/ (log.csv, metrics.json, plots, run.log).\n";
  return doc;
}

// --shares: a job per share of the scenario's fleet, with the variant given (or the
// scenario's controller); InputError for a scenario whose fleet is not a share alone.
void add_share_jobs(Road& road, std::size_t road_index, const std::vector<VariantSpec>& variants, const std::vector<double>& shares,
                    const fs::path& out, std::vector<Job>& jobs) {
  const Scenario& sc = road.scenario;
  if (!sc.fleet.active())
    throw InputError(sc.file + ": --shares needs a scenario with a fleet (the key fleet: with a share, as scenarios/city-fleet.yaml)");
  if (!sc.fleet.type.empty())
    throw InputError(sc.file + ": --shares: fleet.type '" + sc.fleet.type +
                     "' would drive its vehicles at every share, share 0 included: give the fleet by fleet.share alone");
  const VariantSpec v = variants.empty() ? parse_variants(sc.controller.terminal).front() : variants.front();
  const double horizon = v.resolve(sc.controller.horizon_s, sc.controller.long_horizon_s);
  check_run_settings(sc, v.terminal, horizon, v.text);
  for (double share : shares) {
    Job job;
    job.road = road_index;
    job.terminal = v.terminal;
    job.horizon_s = horizon;
    job.share = share;
    job.label = sc.name + " share " + format_share(share) + " (" + v.terminal + " @ " + format_seconds(horizon) + " s)";
    job.dir = out / sc.name / share_folder_name(share);
    road.job_of_variant.push_back(jobs.size());
    jobs.push_back(std::move(job));
  }
}

// Lists the runs without metrics; the exit code of the comparison.
int report_failures(const std::vector<Job>& jobs) {
  std::size_t failed = 0;
  for (const Job& job : jobs) failed += !job.metrics;
  if (failed == 0) {
    std::printf("all %zu runs produced metrics\n", jobs.size());
    return kOk;
  }
  std::fprintf(stderr, "advroad compare: %zu of %zu runs produced no metrics:\n", failed, jobs.size());
  for (const Job& job : jobs)
    if (!job.metrics) std::fprintf(stderr, "  %s: %s\n", job.label.c_str(), job.error.c_str());
  return kFailed;
}

// --shares: the study's table, plots and document.
int finish_shares(const CompareOptions& o, const std::vector<Road>& roads, const std::vector<Job>& jobs, const fs::path& out) {
  std::vector<ShareRun> runs;
  std::vector<std::string> names;
  for (const Road& road : roads) {
    names.push_back(road.scenario.name);
    for (std::size_t j : road.job_of_variant) runs.push_back({road.scenario.name, *jobs[j].share, jobs[j].metrics, jobs[j].error});
  }
  const Job& first = jobs.front();
  std::string variant = o.variants;
  if (!o.variants_given)
    variant = roads.size() == 1 ? first.terminal + " @ " + format_seconds(first.horizon_s) + " s (the scenario's controller)"
                                : "each scenario's controller";
  const std::vector<std::string> plots = write_share_plots(runs, out);
  const std::string table = share_markdown(runs);
  write_file(out / "table.csv", share_csv(runs));
  write_file(out / "table.md", share_document(names, variant, jobs.size(), o.jobs, table, plots, out));
  std::printf("%s\n", table.c_str());
  std::printf("table: %s, %s\n", (out / "table.md").c_str(), (out / "table.csv").c_str());
  for (const std::string& p : plots) std::printf("plot: %s\n", p.c_str());
  return report_failures(jobs);
}

int run(const CompareOptions& o) {
  if (o.out.empty()) throw InputError("advroad compare needs --out DIR");
  if (o.jobs < 1) throw InputError("--jobs must be at least 1");
  if (o.threads < 0) throw InputError("--threads " + std::to_string(o.threads) + " must be >= 1 (or 0: one per core)");
  const std::vector<double> shares = o.shares_given ? parse_shares(o.shares) : std::vector<double>{};
  // With --shares: the one variant of every run (none given: each scenario's controller).
  const std::vector<VariantSpec> variants =
      o.shares_given && !o.variants_given ? std::vector<VariantSpec>{} : parse_variants(o.variants);
  if (o.shares_given && variants.size() > 1)
    throw InputError(fmt::format("--shares runs every share with one variant, --variants lists {} (give one, or leave "
                                 "--variants out for the scenario's controller)",
                                 variants.size()));
  const Shard shard = shard_of(o.shard);

  // Everything is checked before the first run starts.
  std::vector<Road> roads;
  std::vector<Job> jobs;
  std::map<std::string, std::size_t> job_index;  // folder -> job (two items may name the same run)
  const fs::path out = shard_output_folder(o.out, shard);
  for (const std::string& file : o.scenarios) {
    Road road{load_scenario(file), {}};
    for (const Road& other : roads)
      if (other.scenario.name == road.scenario.name)
        throw InputError(file + ": scenario name '" + road.scenario.name + "' is also that of " + other.scenario.file +
                         " (the run folders are named after it)");
    const Scenario& sc = road.scenario;
    if (o.shares_given) {
      add_share_jobs(road, roads.size(), variants, shares, out, jobs);
      roads.push_back(std::move(road));
      continue;
    }
    for (const VariantSpec& v : variants) {
      const double horizon = v.resolve(sc.controller.horizon_s, sc.controller.long_horizon_s);
      check_run_settings(sc, v.terminal, horizon, v.text);
      const fs::path dir = out / sc.name / run_folder_name(v.terminal, horizon);
      auto [it, fresh] = job_index.emplace(dir.string(), jobs.size());
      if (fresh) {
        Job job;
        job.road = roads.size();
        job.terminal = v.terminal;
        job.horizon_s = horizon;
        job.label = sc.name + " " + v.text + " (" + format_seconds(horizon) + " s)";
        job.dir = dir;
        jobs.push_back(std::move(job));
      }
      road.job_of_variant.push_back(it->second);
    }
    roads.push_back(std::move(road));
  }
  const std::vector<std::size_t> mine = shard_jobs(jobs.size(), shard);
  const ShardSet merged = o.shard.merge.empty() ? ShardSet{} : merge_sources(o.shard.merge, "compare", jobs.size());
  prepare_output_folder(out);
  for (std::size_t j : mine) {
    prepare_output_folder(jobs[j].dir);
    std::error_code ec;
    for (const char* stale : {"metrics.json", "log.csv", "run.log"}) fs::remove(jobs[j].dir / stale, ec);
  }

  if (!o.shard.merge.empty()) {
    for (std::size_t j = 0; j < jobs.size(); ++j) collect_from_shard(jobs[j], out, merged.folders[merged.owner[j]]);
  } else {
    std::fprintf(stderr, "advroad compare: %zu runs (%zu scenarios x %zu %s), %d at a time, into %s\n", mine.size(), roads.size(),
                 o.shares_given ? shares.size() : variants.size(), o.shares_given ? "shares" : "variants", o.jobs, out.c_str());
    run_jobs(jobs, mine, roads, std::min<int>(o.jobs, static_cast<int>(mine.size())), o.threads);
  }
  if (shard.on()) {
    // A shard's runs are merged into the table by advroad merge.
    write_shard_manifest(out, "compare", shard, nullptr, mine, jobs.size(), {"--jobs", "--threads"});
    std::size_t failed = 0;
    for (std::size_t j : mine) failed += !jobs[j].metrics;
    std::printf("shard %d/%d: %zu of %zu runs produced metrics, in %s\n", shard.index, shard.count, mine.size() - failed, mine.size(),
                out.c_str());
    return failed == 0 ? kOk : kFailed;
  }

  if (o.shares_given) return finish_shares(o, roads, jobs, out);
  std::vector<RoadRuns> table;
  for (const Road& road : roads) {
    RoadRuns r{road.scenario.name, road.scenario.controller.long_horizon_s, {}};
    for (std::size_t j : road.job_of_variant) {
      RunCell cell;
      cell.terminal = jobs[j].terminal;
      cell.horizon_s = jobs[j].horizon_s;
      cell.metrics = jobs[j].metrics;
      cell.error = jobs[j].error;
      r.cells.push_back(std::move(cell));
    }
    table.push_back(std::move(r));
  }
  const std::vector<std::string> plots = write_overlays(variants, roads, jobs, out);
  write_file(out / "table.csv", comparison_csv(variants, table));
  write_file(out / "table.md", markdown_document(o, variants, table, plots, out, jobs.size()));

  std::printf("%s\n", comparison_markdown(variants, table).c_str());
  std::printf("table: %s, %s\n", (out / "table.md").c_str(), (out / "table.csv").c_str());
  for (const std::string& p : plots) std::printf("plot: %s\n", p.c_str());
  return report_failures(jobs);
}

}  // namespace

void add_compare_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand("compare", "Run terminal variants on scenarios (a process per run) and tabulate them beside the paper");
  cmd->add_option("scenario", o->scenarios, "Scenario files (YAML)")->required();
  cmd->add_option("--variants", o->variants,
                  "Comma-separated TERMINAL@HORIZON items, one column each: HORIZON is seconds (dd-adaptive@2), 'long' "
                  "(the scenario's controller.long_horizon_s: dd-fixed@long), or left out with the '@' (the scenario's "
                  "controller.horizon_s). Terminals: none, zero-velocity, dd-fixed, dd-adaptive, nndk-adaptive")
      ->capture_default_str();
  cmd->add_option("--shares", o->shares,
                  "Comma-separated fleet shares in [0, 1] (e.g. 0,0.1,0.3,1), one run each instead of the variants, on "
                  "scenarios with a fleet (fleet.share): the same seed, one variant (--variants with one item, or the "
                  "scenario's controller); share 0 has no controlled vehicle (SUMO's driver has the ego too). Writes the "
                  "table of the network's and the fleet's figures per share and <scenario>_shares.png");
  cmd->add_option("--jobs", o->jobs, "Runs at a time (each is one advroad run process)")->capture_default_str();
  cmd->add_option("--threads", o->threads,
                  "With --shares: threads of each run's solves (advroad run --threads; 0: one per core); the runs "
                  "themselves run --jobs at a time")
      ->capture_default_str();
  cmd->add_option("--out", o->out,
                  "Output folder: table.md, table.csv, <scenario>_speed.png and _lateral.png overlays, and each run's folder "
                  "<scenario>/<terminal>-<horizon>s/ (with --shares: <scenario>_shares.png, <scenario>/share-<share>/)")
      ->required();
  add_shard_options(cmd, o->shard);
  cmd->footer(
      "Exit codes: 0 every run produced metrics (a run that failed its task, e.g. left the road, is a result in the "
      "table); 1 some run produced none (listed; the table is still written); 2 bad input (nothing run).");
  cmd->callback([o, cmd, &action] {
    o->variants_given = cmd->count("--variants") > 0;
    o->shares_given = cmd->count("--shares") > 0;
    action = [o] { return run(*o); };
  });
}

}  // namespace advroad::cli
