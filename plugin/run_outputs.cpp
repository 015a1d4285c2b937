#include "run_outputs.hpp"

#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "model/error.hpp"
#include "sim/metric_schema.hpp"
#include "sim/metrics.hpp"
#include "sim/step_record.hpp"

namespace advroad {
namespace {

namespace fs = std::filesystem;

// The nearest existing folder at or above `dir`; InputError when that is not a folder.
fs::path existing_ancestor(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  while (!p.empty() && !fs::exists(p) && p.has_relative_path()) p = p.parent_path();
  if (!fs::is_directory(p))
    throw InputError(dir.string() + ": output folder cannot be created: " + p.string() + " is not a folder");
  return p;
}

}  // namespace

nlohmann::json cosim_metrics_json(const Scenario& sc, const CoSimResult& r) {
  namespace k = metric_key;
  nlohmann::json j = to_json(r.run.metrics);
  put_metric(j, k::collisions, r.collisions);
  put_metric(j, k::teleports, r.teleports);
  put_metric(j, k::background_vehicles, r.background_vehicles);
  put_metric(j, k::background_max_speed_mps, r.background_max_speed);
  put_metric(j, k::other_collisions, r.other_collisions);
  put_metric(j, k::red_light_entries, r.red_light_entries);
  put_metric(j, k::yellow_entries, r.yellow_entries);
  put_metric(j, k::cut_ins, r.cut_ins);
  if (r.min_gap_m) put_metric(j, k::min_gap_m, *r.min_gap_m);
  if (r.min_time_headway_s) put_metric(j, k::min_time_headway_s, *r.min_time_headway_s);
  if (r.min_ttc_s) put_metric(j, k::min_ttc_s, *r.min_ttc_s);
  if (r.ssm) {
    put_metric(j, k::ssm_conflicts, r.ssm->conflicts);
    if (r.ssm->min_ttc_s) put_metric(j, k::ssm_min_ttc_s, *r.ssm->min_ttc_s);
    if (r.ssm->max_drac_mps2) put_metric(j, k::ssm_max_drac_mps2, *r.ssm->max_drac_mps2);
    if (r.ssm->min_pet_s) put_metric(j, k::ssm_min_pet_s, *r.ssm->min_pet_s);
  }
  if (r.fleet) {
    put_fleet_metrics(j, *r.fleet);
    put_metric(j, "controlled_vehicles", (r.ego_by_sumo ? 0 : 1) + static_cast<int>(r.fleet->rows.size()));
  }
  put_metric(j, k::sumo_steps, r.sumo_steps);
  put_metric(j, k::real_time_factor, r.real_time_factor);
  put_metric(j, k::wall_time_s, r.wall_time_s);
  put_metric(j, k::scenario, sc.name);
  put_metric(j, k::terminal, r.terminal);
  put_metric(j, k::horizon_s, r.horizon_s);
  put_metric(j, k::outcome, outcome_name(r.outcome));
  if (!r.message.empty()) put_metric(j, k::message, r.message);
  return j;
}

void write_run_outputs(const Scenario& sc, CoSimResult& result, const fs::path& out_dir) {
  result.run.metrics = compute_metrics(result.run.records, result.outcome == RunOutcome::completed);
  const double sim_time = result.run.metrics.sim_time_s;
  result.real_time_factor = result.wall_time_s > 0 ? sim_time / result.wall_time_s : 0.0;
  write_log_csv((out_dir / "log.csv").string(), result.run.records);
  if (result.fleet) {
    write_fleet_csv(out_dir / "fleet.csv", result.fleet->rows);
    fs::create_directories(out_dir / "fleet");
    for (const auto& [id, records] : result.fleet_logs) {
      std::string name = id;
      std::replace(name.begin(), name.end(), '/', '_');  // an id is any text
      write_log_csv((out_dir / "fleet" / (name + ".csv")).string(), records);
    }
  }
  write_json((out_dir / "metrics.json").string(), cosim_metrics_json(sc, result));
}

StagingFolder::StagingFolder(const fs::path& out_dir) {
  const fs::path base = existing_ancestor(out_dir);
  std::string name = (base / ".advroad-run-XXXXXX").string();
  if (!::mkdtemp(name.data()))
    throw InputError(out_dir.string() + ": output folder is not writable (" + base.string() + ": " + std::strerror(errno) + ")");
  path_ = name;
}

StagingFolder::~StagingFolder() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void StagingFolder::move_into(const fs::path& dir) const {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError(dir.string() + ": output folder cannot be created: " + ec.message());
  for (const fs::directory_entry& entry : fs::directory_iterator(path_)) {
    const fs::path target = dir / entry.path().filename();
    fs::rename(entry.path(), target, ec);
    if (ec) {  // another file system after all: copy
      fs::copy_file(entry.path(), target, fs::copy_options::overwrite_existing);
      fs::remove(entry.path());
    }
  }
}

}  // namespace advroad
