#pragma once
// What a fleet run adds to the output folder: fleet.csv (a row per fleet vehicle),
// the fleet's keys of metrics.json (totals and worst cases), and the network-wide
// figures read from SUMO's tripinfo.xml and summary.xml.
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/metrics.hpp"

namespace advroad {

// What a controlled vehicle met on its way (metrics.json of the ego, fleet.csv).
struct TrafficTally {
  int red_light_entries = 0;  // stop lines crossed on red
  int yellow_entries = 0;     // stop lines crossed on yellow
  int cut_ins = 0;            // vehicles that entered the path ahead too close
  std::optional<double> min_gap_m, min_time_headway_s, min_ttc_s;
};

// One fleet vehicle's run: a row of fleet.csv.
struct FleetRow {
  std::string id;
  double depart_s = 0.0;           // SUMO time the controller took it over
  std::optional<double> arrive_s;  // SUMO time it arrived
  std::string end = "driving";     // route-end, collision, teleport, removed, error; driving: still at the run's end
  int collisions = 0;              // SUMO's collisions with it in them, while driven
  int steps = 0;                   // controller steps
  RunMetrics metrics;              // of its steps
  TrafficTally tally;
  std::string message;             // what went wrong (end error)
};

// One trip of SUMO's tripinfo.xml.
struct Trip {
  std::string id;
  double duration_s = 0.0, route_length_m = 0.0, time_loss_s = 0.0;
  long halts = 0;  // waitingCount
  // Its average speed [m/s]; NaN for a trip of no duration.
  double mean_speed_mps() const;
};

// The trips of a tripinfo.xml (empty without the file).
std::vector<Trip> read_trips(const std::filesystem::path& tripinfo);

// Trips of SUMO's tripinfo.xml.
struct TripTotals {
  int trips = 0;
  double mean_duration_s = 0.0, mean_time_loss_s = 0.0;
  double mean_speed_mps = 0.0;  // of the trips with a duration
  int timed_trips = 0;          // those
  long halts = 0;  // waitingCount summed
};

struct NetworkFigures {
  TripTotals all, fleet, others;  // others: neither the ego nor the fleet
  int max_halting = 0;            // summary.xml
};

// Reads tripinfo.xml and summary.xml in `dir`; nullopt without tripinfo.xml.
std::optional<NetworkFigures> read_network_figures(const std::filesystem::path& dir, const std::string& ego_id,
                                                   const std::set<std::string>& fleet_ids);

struct FleetSummary {
  std::vector<FleetRow> rows;
  int skipped = 0;
  int threads = 1;
  std::optional<NetworkFigures> network;
};

void write_fleet_csv(const std::filesystem::path& file, const std::vector<FleetRow>& rows);
// The fleet's keys (metric_schema.cpp) into `metrics`.
void put_fleet_metrics(nlohmann::json& metrics, const FleetSummary& fleet);

}  // namespace advroad
