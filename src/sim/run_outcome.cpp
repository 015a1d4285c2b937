#include "sim/run_outcome.hpp"

namespace advroad {

std::string outcome_name(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::completed: return "completed";
    case RunOutcome::time_limit: return "time_limit";
    case RunOutcome::road_departure: return "road_departure";
    case RunOutcome::left_road: return "left_road";
    case RunOutcome::plant_failed: return "plant_failed";
    case RunOutcome::start_infeasible: return "start_infeasible";
    case RunOutcome::collision: return "collision";
    case RunOutcome::teleport: return "teleport";
    case RunOutcome::ego_removed: return "ego_removed";
    case RunOutcome::error: return "error";
  }
  return "unknown";
}

}  // namespace advroad
