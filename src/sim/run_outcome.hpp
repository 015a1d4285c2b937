#pragma once
// How a run ended: one list for the closed loop on a Road (src/sim) and for the SUMO
// co-simulation (plugin/), named once for metrics.json, stress.json and the CLI.
#include <string>

namespace advroad {

enum class RunOutcome {
  completed,       // reached the end of the road or route
  time_limit,      // ran out of time
  road_departure,  // a car corner left the lane
  left_road,       // |d| beyond the lane by more than a car width: no point going on
  plant_failed,    // the plant diverged (NaN guard)
  start_infeasible,  // (stop_at_infeasible_start) the first solve was not accepted with its terminal set
  collision,       // SUMO reported a collision of the ego
  teleport,        // SUMO teleported the ego
  ego_removed,     // the ego is no longer in SUMO
  error,           // anything else that stopped the run (its message says what)
};

std::string outcome_name(RunOutcome outcome);

}  // namespace advroad
