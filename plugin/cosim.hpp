#pragma once
// The SUMO co-simulation: each 0.05 s step reads the ego's route lanes ahead into
// the Road, runs the closed loop (measure -> MPC -> plant), pushes the plant's pose
// into SUMO (moveToXY, keepRoute = 1, with the sublane model so d is kept), and
// steps SUMO with its other traffic around the ego.
#include <functional>
#include <optional>
#include <string>

#include "mpc/controller.hpp"
#include "scenario.hpp"
#include "sim/closed_loop.hpp"
#include "sumo_api.hpp"

namespace advroad {

// Test hooks: faults injected into a run to test the paths that a healthy run never
// takes. `advroad run` reads them from the environment (test_hooks_from_environment);
// they are not part of the scenario schema and not meant for normal use.
struct TestHooks {
  // ADVROAD_TEST_FAULT=FIRST,LAST[,MAX_ITER]: the controller's steps FIRST..LAST
  // (0-based) run Ipopt with that iteration limit (default 0), so that they fail and
  // the fallback chain (shifted plan, then fail-safe) takes over.
  std::optional<FaultInjection> fault;
  // ADVROAD_TEST_REMOVE_EGO_AT=T: the ego is removed from SUMO (Vehicle::remove) at
  // the first step at or after SUMO time T [s], as if SUMO or another client had
  // taken it out of the simulation.
  std::optional<double> remove_ego_at_s;
  bool any() const { return fault || remove_ego_at_s; }
};

// The hooks set in the environment; InputError naming the variable for a malformed value.
TestHooks test_hooks_from_environment();

struct RunSettings {
  sumo::Backend backend = sumo::Backend::libsumo;
  bool gui = false;                        // sumo-gui instead of sumo (TraCI only)
  std::optional<std::string> terminal;     // overrides the scenario
  std::optional<double> horizon_s;
  std::optional<int> seed;
  std::string out_dir;                     // overrides the scenario's outputs.dir
  TestHooks test_hooks;
};

struct CoSimResult {
  RunResult run;          // records, lane-keeping metrics
  std::string outcome;    // completed | road_departure | collision | teleport | ego_removed | time_limit | error
  std::string message;    // what went wrong, for the user
  int collisions = 0;     // collision events SUMO reported (any vehicle)
  int teleports = 0;
  int background_vehicles = 0;     // distinct other vehicles seen
  double background_max_speed = 0.0;
  int sumo_steps = 0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;   // simulated seconds per wall-clock second
  std::string terminal;
  double horizon_s = 0.0;
  std::string out_dir;    // where the outputs were written
};

// Live progress (one call per step).
using CoSimObserver = std::function<void(const StepRecord&, const CoSimResult&)>;

// Runs the scenario and writes log.csv, metrics.json and (if asked) fcd.xml into the
// output folder, also when the run fails (outcome and message in metrics.json).
// Bad input (InputError: a configuration value, the route against the network, an
// output folder that cannot be written) is found before the output folder is
// created: then nothing is written and the error is rethrown. SUMO writes its
// outputs into a staging folder beside the output folder, moved in once the run has
// ended; SUMO is closed on every path, so its outputs are complete.
CoSimResult run_scenario(const Scenario& scenario, const RunSettings& settings, const CoSimObserver& observer = {});

// The metrics.json content of a result.
nlohmann::json cosim_metrics_json(const Scenario& scenario, const CoSimResult& result);

}  // namespace advroad
