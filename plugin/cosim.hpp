#pragma once
// The SUMO co-simulation: each 0.05 s step reads the ego's route lanes ahead into
// the Road, runs the closed loop (measure -> MPC -> plant), pushes the plant's pose
// into SUMO (moveToXY, keepRoute = 1, with the sublane model so d is kept), and
// steps SUMO with its other traffic around the ego.
#include <functional>
#include <optional>
#include <string>

#include "scenario.hpp"
#include "sim/closed_loop.hpp"
#include "sumo_api.hpp"

namespace advroad {

struct RunSettings {
  sumo::Backend backend = sumo::Backend::libsumo;
  bool gui = false;                        // sumo-gui instead of sumo (TraCI only)
  std::optional<std::string> terminal;     // overrides the scenario
  std::optional<double> horizon_s;
  std::optional<int> seed;
  std::string out_dir;                     // overrides the scenario's outputs.dir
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

// Runs the scenario; writes log.csv, metrics.json and (if asked) fcd.xml into the
// output folder in every case, bad input included (then rethrows the InputError).
// SUMO is closed on every path, so its outputs are complete.
CoSimResult run_scenario(const Scenario& scenario, const RunSettings& settings, const CoSimObserver& observer = {});

// The metrics.json content of a result.
nlohmann::json cosim_metrics_json(const Scenario& scenario, const CoSimResult& result);

}  // namespace advroad
