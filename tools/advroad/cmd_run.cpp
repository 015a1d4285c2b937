// advroad run: drive the ego through a scenario's SUMO traffic, headless.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cli_common.hpp"
#include <filesystem>
#include <optional>
#include <set>

#include "cosim.hpp"
#include "model/error.hpp"
#include "plot/fleet_plots.hpp"
#include "plot/run_plots.hpp"

namespace advroad::cli {
namespace {

struct RunOptions {
  std::string scenario;
  std::string terminal;
  double horizon_s = std::nan("");  // NaN: the scenario's
  std::string out;
  std::string sumo_mode = "embedded";
  bool gui = false;
  int seed = -1;
  int threads = 0;  // 0: one per core
  std::string ego_driver = "controller";
  double fleet_share = std::nan("");  // NaN: the scenario's
  // Hidden, for tests only (tests/reliability): faults injected into the run.
  std::string test_fault;                      // FIRST,LAST[,MAX_ITER]
  double test_remove_ego_at_s = std::nan("");  // NaN: none
};

// --test-fault FIRST,LAST[,MAX_ITER]: the controller's steps FIRST..LAST (0-based) run
// Ipopt with that iteration limit (default 0).
FaultInjection parse_test_fault(const std::string& text) {
  std::vector<long> fields;
  const char* p = text.c_str();
  for (;;) {
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(p, &end, 10);
    if (end == p || errno != 0 || value < 0 || value > 100000000) break;
    fields.push_back(value);
    p = end;
    if (*p != ',') break;
    ++p;
  }
  if (*p != '\0' || fields.size() < 2 || fields.size() > 3 || fields[1] < fields[0])
    throw InputError("--test-fault '" + text + "' must be FIRST,LAST[,MAX_ITER] with 0 <= FIRST <= LAST");
  FaultInjection fault;
  fault.first_step = static_cast<int>(fields[0]);
  fault.last_step = static_cast<int>(fields[1]);
  fault.max_iter = fields.size() == 3 ? static_cast<int>(fields[2]) : 0;
  return fault;
}

FaultPolicy test_faults(const RunOptions& o) {
  FaultPolicy faults;
  if (!o.test_fault.empty()) faults.solver_fault = parse_test_fault(o.test_fault);
  if (!std::isnan(o.test_remove_ego_at_s)) {
    if (!std::isfinite(o.test_remove_ego_at_s) || o.test_remove_ego_at_s < 0)
      throw InputError("--test-remove-ego-at " + std::to_string(o.test_remove_ego_at_s) + " must be a time >= 0 [s]");
    faults.remove_ego_at_s = o.test_remove_ego_at_s;
  }
  return faults;
}

CoSimObserver progress_printer() {
  const bool live = stderr_is_terminal();
  return [live, next_plain = 0.0](const StepRecord& r, const CoSimResult& res) mutable {
    const double rtf = res.wall_time_s > 0 ? r.t / res.wall_time_s : 0.0;
    if (live) {
      std::fprintf(stderr, "\r  t %6.1f s  s %7.1f m  v %5.2f m/s  d %+5.2f m  solve %6.2f ms  x%.0f real time   ", r.t, r.s, r.v, r.d,
                   1e3 * r.solve_time_s, rtf);
      std::fflush(stderr);
    } else if (r.t >= next_plain) {
      std::fprintf(stderr, "  t %6.1f s  s %7.1f m  v %5.2f m/s  d %+5.2f m  solve %6.2f ms\n", r.t, r.s, r.v, r.d, 1e3 * r.solve_time_s);
      next_plain += 10.0;
    }
  };
}

void print_fleet(const FleetSummary& fleet) {
  int collisions = 0, departures = 0, red = 0, fallbacks = 0;
  for (const FleetRow& r : fleet.rows) {
    collisions += r.collisions;
    departures += r.metrics.road_departures;
    red += r.tally.red_light_entries;
    fallbacks += r.metrics.fallback_steps;
  }
  std::printf("  fleet: %zu vehicles (%d left to SUMO), collisions %d, departures %d, red-light entries %d, fallbacks %d, "
              "%d threads\n",
              fleet.rows.size(), fleet.skipped, collisions, departures, red, fallbacks, fleet.threads);
  if (const auto& n = fleet.network)
    std::printf("  network: %d trips, mean travel time %.1f s, mean time loss %.1f s (fleet %.1f s, others %.1f s), "
                "halts %ld\n",
                n->all.trips, n->all.mean_duration_s, n->all.mean_time_loss_s, n->fleet.mean_time_loss_s,
                n->others.mean_time_loss_s, n->all.halts);
}

// fleet_trips.png: the fleet's trips against those of the uncontrolled traffic
// (tripinfo.xml; the ego in neither group, as in metrics.json's network_* keys).
std::optional<std::string> write_fleet_trips_plot(const CoSimResult& result, const std::string& ego_id, const std::string& title) {
  namespace fs = std::filesystem;
  const fs::path tripinfo = fs::path(result.out_dir) / "tripinfo.xml";
  if (!result.fleet || !fs::exists(tripinfo)) return std::nullopt;
  std::set<std::string> fleet_ids;
  for (const FleetRow& row : result.fleet->rows) fleet_ids.insert(row.id);
  TripGroup fleet{"fleet", {}, {}}, others{"uncontrolled", {}, {}};
  for (const Trip& trip : read_trips(tripinfo)) {
    if (trip.id == ego_id) continue;
    TripGroup& group = fleet_ids.count(trip.id) ? fleet : others;
    group.mean_speed_mps.push_back(trip.mean_speed_mps());
    group.time_loss_s.push_back(trip.time_loss_s);
  }
  const std::string path = (fs::path(result.out_dir) / "fleet_trips.png").string();
  fleet_trips_figure({fleet, others}, title + ", trips of the fleet and of the uncontrolled traffic").save(path);
  return path;
}

int run(const RunOptions& o) {
  Scenario scenario = load_scenario(o.scenario);
  if (!std::isnan(o.fleet_share)) {
    if (!(o.fleet_share >= 0.0 && o.fleet_share <= 1.0))
      throw InputError("--fleet-share " + std::to_string(o.fleet_share) + " must be a fraction in [0, 1]");
    scenario.fleet.share = o.fleet_share;
    scenario.fleet.enabled = true;
  }
  RunSettings settings;
  if (o.sumo_mode == "traci") {
    settings.backend = sumo::Backend::traci;
  } else if (o.sumo_mode != "embedded") {
    throw InputError("--sumo-mode '" + o.sumo_mode + "' (valid: embedded, traci)");
  }
  if (o.gui && settings.backend != sumo::Backend::traci) throw InputError("--gui needs --sumo-mode traci (libsumo has no GUI)");
  settings.gui = o.gui;
  if (!o.terminal.empty()) settings.terminal = o.terminal;
  if (!std::isnan(o.horizon_s)) settings.horizon_s = o.horizon_s;
  if (o.seed >= 0) settings.seed = o.seed;
  settings.out_dir = o.out;
  if (o.threads < 0) throw InputError("--threads " + std::to_string(o.threads) + " must be >= 1 (or 0: one per core)");
  settings.threads = o.threads;
  if (o.ego_driver == "sumo") {
    settings.ego_by_sumo = true;
  } else if (o.ego_driver != "controller") {
    throw InputError("--ego-driver '" + o.ego_driver + "' (valid: controller, sumo)");
  }
  if (settings.ego_by_sumo && (!o.test_fault.empty() || !std::isnan(o.test_remove_ego_at_s)))
    throw InputError("--ego-driver sumo leaves no controller to inject faults into (--test-*)");
  settings.faults = test_faults(o);
  if (settings.faults.any()) std::fprintf(stderr, "advroad run: injected faults are active (--test-*)\n");
  const CoSimResult result = run_scenario(scenario, settings, progress_printer());
  if (stderr_is_terminal()) std::fprintf(stderr, "\n");
  const std::string title = scenario.name + ": " + result.terminal + " @ " + std::to_string(result.horizon_s).substr(0, 4) + " s";
  std::vector<std::string> plots;
  if (!result.run.records.empty())  // none when SUMO's driver had the ego
    plots = write_run_plots(result.run.records, load_vehicle(scenario.ego.vehicle_file), result.out_dir, title);
  if (const std::optional<std::string> trips = write_fleet_trips_plot(result, scenario.ego.id, title)) plots.push_back(*trips);
  const RunMetrics& m = result.run.metrics;
  std::printf("%s %s @ %.1f s%s: %s%s%s\n", scenario.name.c_str(), result.terminal.c_str(), result.horizon_s,
              result.ego_by_sumo ? " (the ego driven by SUMO)" : "", outcome_name(result.outcome).c_str(),
              result.message.empty() ? "" : ": ", result.message.c_str());
  std::printf("  %.0f m in %.1f s, v max %.2f m/s, max |d| %.3f m, min edge margin %.3f m, departures %d\n", m.distance_m,
              m.sim_time_s, m.v_max_mps, m.max_abs_d_m, m.min_edge_margin_m, m.road_departures);
  std::printf("  comb. acc mean %.3f m/s^2, solve mean %.2f ms (p95 %.2f), fallbacks %d, collisions %d, teleports %d, "
              "background vehicles %d, %.1fx real time\n",
              m.comb_acc_mean, 1e3 * m.solve_time_mean_s, 1e3 * m.solve_time_p95_s, m.fallback_steps, result.collisions,
              result.teleports, result.background_vehicles, result.real_time_factor);
  if (result.min_gap_m || result.red_light_entries || result.yellow_entries || result.other_collisions) {
    char gap[48] = "no vehicle ahead";
    if (result.min_gap_m) std::snprintf(gap, sizeof gap, "min gap %.2f m", *result.min_gap_m);
    std::printf("  traffic: %s, cut-ins %d, red-light entries %d, yellow entries %d, other collisions %d, SSM conflicts %d\n", gap,
                result.cut_ins, result.red_light_entries, result.yellow_entries, result.other_collisions,
                result.ssm ? result.ssm->conflicts : 0);
  }
  if (result.fleet) print_fleet(*result.fleet);
  std::printf("  outputs in %s: log.csv, metrics.json%s%s%s, %zu plots\n", result.out_dir.c_str(), scenario.outputs.fcd ? ", fcd.xml" : "",
              result.ssm ? ", ssm.xml" : "", result.fleet ? ", fleet.csv, fleet/, tripinfo.xml, summary.xml" : "", plots.size());
  return result.outcome == RunOutcome::completed ? kOk : kFailed;
}

}  // namespace

void add_run_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario: the MPC drives the ego through SUMO traffic, headless");
  cmd->add_option("scenario", o->scenario, "Scenario file (YAML)")->required();
  cmd->add_option("--terminal", o->terminal, "Terminal constraint: none, zero-velocity, dd-fixed, dd-adaptive, nndk-adaptive, dd-envelope");
  cmd->add_option("--horizon-s", o->horizon_s, "Prediction horizon [s] (a multiple of 0.05)");
  cmd->add_option("--out", o->out, "Output folder (default: the scenario's outputs.dir)");
  cmd->add_option("--sumo-mode", o->sumo_mode, "embedded (libsumo) or traci (external sumo)")->capture_default_str();
  cmd->add_flag("--gui", o->gui, "Show sumo-gui (with --sumo-mode traci)");
  cmd->add_option("--seed", o->seed, "SUMO's random seed (default: the scenario's)");
  cmd->add_option("--fleet-share", o->fleet_share, "The fleet's share of the departing passenger vehicles (overrides fleet.share)");
  cmd->add_option("--ego-driver", o->ego_driver,
                  "Who drives the ego: controller, or sumo (SUMO's own driver, as a vehicle of the traffic: a fleet "
                  "study's baseline without any controlled vehicle; no log.csv rows)")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "Threads for the controllers' solves of a fleet (default 0: one per core)");
  // Not in --help (group ""): tests/reliability drives the fallback and ego-removal paths with them.
  cmd->add_option("--test-fault", o->test_fault, "Controller steps FIRST,LAST[,MAX_ITER] whose solves are made to fail")->group("");
  cmd->add_option("--test-remove-ego-at", o->test_remove_ego_at_s, "SUMO time [s] at which the ego is removed")->group("");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace advroad::cli
