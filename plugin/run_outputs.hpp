#pragma once
// What a co-simulation run produces: its result, and the files of its output folder
// (log.csv, metrics.json, and SUMO's fcd.xml, staged while SUMO runs).
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fleet_outputs.hpp"
#include "scenario.hpp"
#include "sim/closed_loop.hpp"
#include "ssm_summary.hpp"
#include "sim/run_outcome.hpp"

namespace advroad {

struct CoSimResult {
  RunResult run;          // records, lane-keeping metrics
  RunOutcome outcome = RunOutcome::time_limit;
  std::string message;    // what went wrong, for the user
  int collisions = 0;        // collision events SUMO reported with the ego in them
  int other_collisions = 0;  // those between other vehicles
  int teleports = 0;
  int background_vehicles = 0;     // distinct other vehicles seen
  double background_max_speed = 0.0;
  // The traffic ahead of the ego (SPEC 8.2).
  int red_light_entries = 0;       // stop lines crossed on red
  int yellow_entries = 0;          // stop lines crossed on yellow
  int cut_ins = 0;                 // vehicles that entered the path ahead too close (cut_in.hpp)
  std::optional<double> min_gap_m; // to the vehicle ahead on the path (none seen: empty)
  std::optional<double> min_time_headway_s, min_ttc_s;  // to it (none seen, never closing in: empty)
  std::optional<SsmSummary> ssm;   // SUMO's SSM device of the ego (ssm.xml; absent: empty)
  int sumo_steps = 0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;   // simulated seconds per wall-clock second
  std::string terminal;
  double horizon_s = 0.0;
  std::string out_dir;    // where the outputs were written
  bool ego_by_sumo = false;  // SUMO's driver drove the ego (RunSettings::ego_by_sumo): no records
  // A run with a fleet (scenario key `fleet`): its vehicles, and their log.csv rows
  // (fleet/<id>.csv).
  std::optional<FleetSummary> fleet;
  std::map<std::string, std::vector<StepRecord>> fleet_logs;
};

// The metrics.json content of a result.
nlohmann::json cosim_metrics_json(const Scenario& scenario, const CoSimResult& result);

// Computes the result's metrics and real-time factor, and writes log.csv and
// metrics.json into `out_dir`.
void write_run_outputs(const Scenario& scenario, CoSimResult& result, const std::filesystem::path& out_dir);

// SUMO's outputs are written here while it runs: a fresh hidden folder inside the
// nearest existing folder of the output path (so that moving them in is a rename on
// the same file system). Creating it is also the check that the output folder can be
// written, before anything runs (InputError otherwise). Removed with whatever it
// holds when it goes out of scope.
class StagingFolder {
 public:
  explicit StagingFolder(const std::filesystem::path& out_dir);
  ~StagingFolder();
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

  // Moves every file into `dir` (created), replacing files of the same name.
  void move_into(const std::filesystem::path& dir) const;

 private:
  std::filesystem::path path_;
};

}  // namespace advroad
