#pragma once
// The metrics schema: every key of a run's metrics.json, described once. The table
// drives metrics.json (to_json), the default rules of a new baseline (advroad check),
// the rows of the comparison table (advroad compare) and the docs
// (docs/outputs.md, written by `advroad schema --doc`).
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace advroad {

struct RunMetrics;

// Who writes a key into metrics.json.
enum class MetricSource {
  closed_loop,  // compute_metrics over the run's steps (src/sim/metrics.cpp)
  cosim,        // the SUMO co-simulation around it (plugin/cosim.cpp)
  identity,     // which run it was (scenario, terminal, horizon): checked, not measured
};

enum class MetricType { boolean, integer, number, text };

// The rule a new baseline gets for the metric (advroad check --update on a run
// without a baseline; the grammar is in tools/advroad/baseline.hpp).
struct GateRule {
  enum class Kind {
    none,       // not in a new baseline
    shown,      // in it without a rule: shown, not gated
    must_be,    // the value must equal `must_be`
    tolerance,  // max(abs, rel |baseline|) around the baseline, on the `worse` side
  } kind = Kind::none;
  nlohmann::json must_be;            // Kind::must_be
  std::optional<double> abs, rel;    // Kind::tolerance
  std::optional<double> min;         // a hard bound below, whatever the baseline
  const char* worse = nullptr;       // "lower", "higher"; nullptr: either side
};

// A row of the comparison table (advroad compare).
struct TableColumn {
  int row = -1;                 // position among the rows; -1: not in the table
  const char* label = nullptr;  // "min edge margin [m]"
  const char* format = "{:g}";  // fmt format of a number in the Markdown table
  bool paper = false;           // the paper (SPEC section 7) gives this figure
};

struct MetricSpec {
  const char* key;              // the JSON key
  MetricType type;
  const char* unit;             // "m", "m/s^2", "s", "" (a count or a flag)
  MetricSource source;
  nlohmann::json (*of_run)(const RunMetrics&);  // the value, for MetricSource::closed_loop
  const char* description;      // how it is computed, one line
  GateRule gate;
  TableColumn column;
  // Retired keys are written no more; an old baseline may still name them.
  const char* retired = nullptr;  // why, when retired
};

// Every key, in the order of a new baseline (then the keys it leaves out).
const std::vector<MetricSpec>& metric_schema();

// The entry of a key; nullptr when the schema has none.
const MetricSpec* find_metric(std::string_view key);

// The comparison table's rows, in their order.
std::vector<const MetricSpec*> table_metrics();

// Sets metrics[key] = value; std::logic_error when the schema has no such (live) key,
// so that every key written is documented.
void put_metric(nlohmann::json& metrics, std::string_view key, nlohmann::json value);

// The schema as Markdown (the metrics section of docs/outputs.md).
std::string metric_schema_markdown();

// The keys the code reads by name.
namespace metric_key {
inline constexpr const char* completed = "completed";
inline constexpr const char* outcome = "outcome";
inline constexpr const char* message = "message";
inline constexpr const char* scenario = "scenario";
inline constexpr const char* terminal = "terminal";
inline constexpr const char* horizon_s = "horizon_s";
inline constexpr const char* sim_time_s = "sim_time_s";
inline constexpr const char* distance_m = "distance_m";
inline constexpr const char* road_departures = "road_departures";
inline constexpr const char* min_edge_margin_m = "min_edge_margin_m";
inline constexpr const char* max_abs_d_m = "max_abs_d_m";
inline constexpr const char* v_max_mps = "v_max_mps";
inline constexpr const char* comb_acc_mean = "comb_acc_mean";
inline constexpr const char* fallback_steps = "fallback_steps";
inline constexpr const char* failsafe_steps = "failsafe_steps";
inline constexpr const char* plan_backup_steps = "plan_backup_steps";
inline constexpr const char* solve_time_mean_s = "solve_time_mean_s";
inline constexpr const char* collisions = "collisions";
inline constexpr const char* teleports = "teleports";
inline constexpr const char* other_collisions = "other_collisions";
inline constexpr const char* red_light_entries = "red_light_entries";
inline constexpr const char* yellow_entries = "yellow_entries";
inline constexpr const char* cut_ins = "cut_ins";
inline constexpr const char* min_gap_m = "min_gap_m";
inline constexpr const char* min_time_headway_s = "min_time_headway_s";
inline constexpr const char* min_ttc_s = "min_ttc_s";
inline constexpr const char* ssm_conflicts = "ssm_conflicts";
inline constexpr const char* ssm_min_ttc_s = "ssm_min_ttc_s";
inline constexpr const char* ssm_max_drac_mps2 = "ssm_max_drac_mps2";
inline constexpr const char* ssm_min_pet_s = "ssm_min_pet_s";
inline constexpr const char* background_vehicles = "background_vehicles";
inline constexpr const char* background_max_speed_mps = "background_max_speed_mps";
inline constexpr const char* sumo_steps = "sumo_steps";
inline constexpr const char* real_time_factor = "real_time_factor";
inline constexpr const char* wall_time_s = "wall_time_s";
}  // namespace metric_key

}  // namespace advroad
