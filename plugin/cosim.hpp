#pragma once
// The SUMO co-simulation: each 0.05 s step reads the ego's route lanes ahead into
// the Road (road_feed.hpp), runs the closed loop (measure -> MPC -> plant), pushes
// the plant's pose into SUMO (ego_bridge.hpp: moveToXY, keepRoute = 1, with the
// sublane model so d is kept), and steps SUMO with its other traffic around the ego.
// With a fleet (scenario key `fleet`, fleet.hpp) the same is done for each fleet
// vehicle (controlled_vehicle.hpp), the step's solves in parallel (solve_pool.hpp);
// SUMO is called from the calling thread only.
#include <functional>
#include <optional>
#include <string>

#include "mpc/controller.hpp"
#include "run_outputs.hpp"
#include "scenario.hpp"
#include "sumo_api.hpp"

namespace advroad {

// Faults injected into a run, to test the paths that a healthy run never takes.
// Empty in a normal run; set by tests, and by `advroad run`'s hidden --test-* options.
struct FaultPolicy {
  // The controller's steps first_step..last_step (0-based) run Ipopt with that
  // iteration limit, so that they fail and the fallback (the backup
  // manoeuvre: plan-backup, then fail-safe steps) takes over.
  std::optional<FaultInjection> solver_fault;
  // The ego is removed from SUMO (Vehicle::remove) at the first step at or after SUMO
  // time T [s], as if SUMO or another client had taken it out of the simulation.
  std::optional<double> remove_ego_at_s;
  bool any() const { return solver_fault || remove_ego_at_s; }
};

struct RunSettings {
  sumo::Backend backend = sumo::Backend::libsumo;  // when run_scenario creates SUMO's client
  bool gui = false;                        // sumo-gui instead of sumo (TraCI only)
  std::optional<std::string> terminal;     // overrides the scenario
  std::optional<double> horizon_s;
  std::optional<int> seed;
  std::string out_dir;                     // overrides the scenario's outputs.dir
  int threads = 0;                         // of the solves of a step with a fleet; 0: one per core
  // SUMO's own driver drives the ego (its vType, route and departure as ever), so that
  // a fleet study's share 0 has no controlled vehicle; the run still ends with the ego
  // (at the scenario's end: end.edge at end.pos by its front bumper, else its arrival).
  bool ego_by_sumo = false;
  FaultPolicy faults;
};

// Live progress (one call per step).
using CoSimObserver = std::function<void(const StepRecord&, const CoSimResult&)>;

// Runs the scenario with `sumo` (started and closed here) and writes log.csv,
// metrics.json and (if asked) fcd.xml into the output folder, also when the run fails
// (outcome and message in metrics.json). Bad input (InputError: a configuration
// value, the route against the network, an output folder that cannot be written) is
// found before the output folder is created: then nothing is written and the error
// is rethrown. SUMO writes its outputs into a staging folder beside the output
// folder, moved in once the run has ended; SUMO is closed on every path, so its
// outputs are complete.
CoSimResult run_scenario(const Scenario& scenario, const RunSettings& settings, sumo::SumoApi& sumo,
                         const CoSimObserver& observer = {});

// The same with SUMO of settings.backend: libsumo (embedded) or libtraci (an external sumo).
CoSimResult run_scenario(const Scenario& scenario, const RunSettings& settings, const CoSimObserver& observer = {});

}  // namespace advroad
