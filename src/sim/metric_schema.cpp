#include "sim/metric_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "sim/metrics.hpp"

namespace advroad {
namespace {

using Kind = GateRule::Kind;

GateRule must_be(nlohmann::json value) { return {Kind::must_be, std::move(value), {}, {}, {}, nullptr}; }
GateRule tolerance(std::optional<double> abs, std::optional<double> rel, const char* worse = nullptr,
                   std::optional<double> min = {}) {
  return {Kind::tolerance, {}, abs, rel, min, worse};
}
GateRule shown() { return {Kind::shown, {}, {}, {}, {}, nullptr}; }
GateRule none() { return {}; }
TableColumn row(int index, const char* label, const char* format = "{:g}", bool paper = false) {
  return {index, label, format, paper};
}
TableColumn no_row() { return {}; }

template <auto Member>
nlohmann::json field(const RunMetrics& m) {
  return m.*Member;
}

constexpr auto kLoop = MetricSource::closed_loop;
constexpr auto kCosim = MetricSource::cosim;
constexpr auto kIdentity = MetricSource::identity;
constexpr auto kBool = MetricType::boolean;
constexpr auto kInt = MetricType::integer;
constexpr auto kNumber = MetricType::number;
constexpr auto kText = MetricType::text;

// The rules of a new baseline: lane keeping exact; the drive's geometry and comfort
// within a few per cent or cm; the controller's fallbacks and its effort in Ipopt
// iterations (independent of the machine's load, unlike its time); wall clock only as
// a sanity bound of ten times the baseline, or shown.
std::vector<MetricSpec> build_schema() {
  return {
      {"completed", kBool, "", kLoop, field<&RunMetrics::completed>,
       "the run reached its end (the scenario's end point) on the road, within its time limit",  //
       must_be(true), row(2, "completed")},
      {"road_departures", kInt, "", kLoop, field<&RunMetrics::road_departures>,
       "steps with a car corner outside the lane (edge margin < 0)",  //
       must_be(0), row(4, "road departures")},
      {"collisions", kInt, "", kCosim, nullptr,
       "collision events SUMO reported with the ego in them: physical contact (--collision.mingap-factor 0, junctions "
       "checked); the run ends at the first",
       must_be(0), row(13, "ego collisions")},
      {"other_collisions", kInt, "", kCosim, nullptr,
       "collision events SUMO reported between other vehicles (one per pair and step; not the ego's)",  //
       shown(), no_row()},
      {"teleports", kInt, "", kCosim, nullptr,
       "teleports SUMO reported (any vehicle)",  //
       must_be(0), no_row()},
      {"distance_m", kNumber, "m", kLoop, field<&RunMetrics::distance_m>,
       "arc length s travelled: the last step's s minus the first's",  //
       tolerance({}, 0.02), row(3, "distance [m]", "{:.0f}")},
      {"sim_time_s", kNumber, "s", kLoop, field<&RunMetrics::sim_time_s>,
       "simulated time: the last step's t plus one control period",  //
       tolerance({}, 0.15, "higher"), no_row()},
      {"min_edge_margin_m", kNumber, "m", kLoop, field<&RunMetrics::min_edge_margin_m>,
       "minimum over the steps of the nearest car corner's distance to the lane edge (> 0 inside)",  //
       tolerance(0.1, {}, "lower", 0.05), row(5, "min edge margin [m]", "{:.3f}")},
      {"max_abs_d_m", kNumber, "m", kLoop, field<&RunMetrics::max_abs_d_m>,
       "maximum over the steps of abs(d), the lateral offset from the lane's centre line",  //
       tolerance(0.1, {}, "higher"), row(6, "max abs(d) [m]", "{:.3f}")},
      {"mean_abs_d_m", kNumber, "m", kLoop, field<&RunMetrics::mean_abs_d_m>,
       "mean over the steps of abs(d)",  //
       tolerance(0.03, {}, "higher"), no_row()},
      {"v_max_mps", kNumber, "m/s", kLoop, field<&RunMetrics::v_max_mps>,
       "maximum over the steps of the speed v",  //
       tolerance({}, 0.05), row(7, "v max [m/s]", "{:.2f}")},
      {"comb_acc_mean", kNumber, "m/s^2", kLoop, field<&RunMetrics::comb_acc_mean>,
       "mean over the steps of sqrt(a_lat^2 + a_long^2) of the plant",  //
       tolerance({}, 0.15), row(1, "mean combined acceleration [m/s^2]", "{:.4f}", true)},
      {"comb_acc_max", kNumber, "m/s^2", kLoop, field<&RunMetrics::comb_acc_max>,
       "maximum over the steps of sqrt(a_lat^2 + a_long^2)",  //
       tolerance({}, 0.3, "higher"), no_row()},
      {"lat_acc_max", kNumber, "m/s^2", kLoop, field<&RunMetrics::lat_acc_max>,
       "maximum over the steps of abs(a_lat)",  //
       tolerance({}, 0.3, "higher"), no_row()},
      {"fallback_steps", kInt, "", kLoop, field<&RunMetrics::fallback_steps>,
       "steps whose solve was not accepted, so that a fallback was applied (the braking envelope's backup "
       "manoeuvre, tracked by feedback from the measured state)",
       tolerance(30, 1.0, "higher"), row(8, "fallback steps")},
      {"failsafe_steps", kInt, "", kLoop, field<&RunMetrics::failsafe_steps>,
       "fallback steps more than N steps after the last accepted plan, or without one (the fail-safe policy: "
       "the same manoeuvre)",  //
       tolerance(5, {}, "higher"), no_row()},
      {"plan_backup_steps", kInt, "", kLoop, field<&RunMetrics::plan_backup_steps>,
       "fallback steps within N steps of the last accepted plan (fallback_steps = plan_backup_steps + "
       "failsafe_steps; log.csv's fallback names each step's)",  //
       shown(), no_row()},
      {"terminal_relaxed_steps", kInt, "", kLoop, field<&RunMetrics::terminal_relaxed_steps>,
       "steps whose terminal set was relaxed to what the previous plan can still reach (Z_DD's speed bound raised, "
       "kmax_used lowered): the set used was no discriminating domain of the road ahead",
       tolerance(30, 1.0, "higher"), row(9, "relaxed terminal steps")},
      {"max_kmax_gap", kNumber, "1/m", kLoop, field<&RunMetrics::max_kmax_gap>,
       "maximum over the steps of kmax_ahead - kmax_used (0 when kmax_used never fell below the largest curvature "
       "ahead; 0 for the sets without a kmax: none, zero-velocity, dd-envelope)",
       shown(), row(10, "max kmax_ahead - kmax_used [1/m]", "{:.4f}")},
      {"candidate_infeasible_steps", kInt, "", kLoop, field<&RunMetrics::candidate_infeasible_steps>,
       "steps whose candidate (the previous plan shifted to the measured state plus the backup manoeuvre, rolled "
       "through the NLP's trapezoid) violates a bound or row of the step's NLP by more than 1e-3: the plant's "
       "mismatch, or a terminal set that is not recursively feasible, broke the recursion",
       tolerance(30, 1.0, "higher"), row(11, "candidate-infeasible steps")},
      {"solver_failure_steps", kInt, "", kLoop, field<&RunMetrics::solver_failure_steps>,
       "fallback steps whose candidate was not found infeasible (feasible, or no plan to build it from): the NLP "
       "had a feasible point and no solve was accepted; fallback_steps less these are the candidate-infeasible "
       "fallback steps",
       tolerance(30, 1.0, "higher"), row(12, "solver failures")},
      {"iterations_mean", kNumber, "", kLoop, field<&RunMetrics::iterations_mean>,
       "mean over the steps of Ipopt's iterations",  //
       tolerance({}, 0.5, "higher"), no_row()},
      {"solve_time_mean_s", kNumber, "s", kLoop, field<&RunMetrics::solve_time_mean_s>,
       "mean over the steps of the MPC solve's wall-clock time (it grows with the machine's load: shown, the gate "
       "bounds solve_cpu_mean_s)",  //
       shown(), row(0, "mean solve time [s]", "{:.4f}", true)},
      {"solve_cpu_mean_s", kNumber, "s", kLoop, field<&RunMetrics::solve_cpu_mean_s>,
       "mean over the steps of the CPU time the solving thread spent in the MPC solve; unlike the wall-clock time "
       "it does not count the time the thread waited for a core",  //
       tolerance({}, 4.0, "higher"), no_row()},
      {"solve_time_p95_s", kNumber, "s", kLoop, field<&RunMetrics::solve_time_p95_s>,
       "95th percentile (nearest rank) of the solve times",  //
       shown(), no_row()},
      {"real_time_factor", kNumber, "", kCosim, nullptr,
       "simulated seconds per wall-clock second of the whole run",  //
       shown(), no_row()},
      {"solve_time_max_s", kNumber, "s", kLoop, field<&RunMetrics::solve_time_max_s>,
       "maximum of the solve times",  //
       none(), no_row()},
      {"full_accel_steps", kInt, "", kLoop, field<&RunMetrics::full_accel_steps>,
       "steps whose applied plan needed the full a_max (the planning margin given up)",  //
       none(), no_row()},
      {"network_fallback_steps", kInt, "", kLoop, field<&RunMetrics::network_fallback_steps>,
       "nndk-adaptive: steps whose accepted solve used Z_DD instead of the network (kmax above the model's range, "
       "a lane ahead narrower than the trained one, a relaxed set, or a failed network solve; the reason per step in "
       "log.csv's network_fallback); 0 for the other variants",
       shown(), no_row()},
      {"outcome", kText, "", kCosim, nullptr,
       "how the run ended: completed, road_departure, collision, teleport, ego_removed, time_limit or error",  //
       none(), no_row()},
      {"message", kText, "", kCosim, nullptr,
       "what went wrong, when the run did not complete (absent otherwise)",  //
       none(), no_row()},
      {"background_vehicles", kInt, "", kCosim, nullptr,
       "distinct other vehicles seen in SUMO",  //
       none(), no_row()},
      {"background_max_speed_mps", kNumber, "m/s", kCosim, nullptr,
       "the fastest other vehicle's speed (sampled every 20 SUMO steps)",  //
       none(), no_row()},
      {"red_light_entries", kInt, "", kCosim, nullptr,
       "times the ego's front bumper crossed a stop line while its light was red",  //
       tolerance(0, {}, "higher"), row(14, "red-light entries")},
      {"yellow_entries", kInt, "", kCosim, nullptr,
       "times the ego's front bumper crossed a stop line while its light was yellow (too late to stop at the "
       "comfortable deceleration)",
       shown(), row(15, "yellow entries")},
      {"cut_ins", kInt, "", kCosim, nullptr,
       "vehicles that became the ego's leader at a gap the worst-case gap constraint could not keep even braking at the "
       "plan's a_max (outside the guarantee): the ego braked as hard as U(v) allows while it lasted (log.csv's cut_in)",
       shown(), row(16, "cut-ins")},
      {"min_gap_m", kNumber, "m", kCosim, nullptr,
       "smallest gap from the ego's front bumper to the rear of the vehicle ahead on its path (absent: none seen)",  //
       tolerance(0.5, 0.1, "lower"), row(17, "min gap to the leader [m]", "{:.2f}")},
      {"min_time_headway_s", kNumber, "s", kCosim, nullptr,
       "smallest gap / ego speed over the steps with a leader and the ego above 1 m/s (absent: none)",  //
       tolerance(0.2, 0.1, "lower"), row(18, "min time headway [s]", "{:.2f}")},
      {"min_ttc_s", kNumber, "s", kCosim, nullptr,
       "smallest time to collision with the leader, gap / (ego speed - leader speed), over the steps closing in on it "
       "(absent: never closing in)",
       tolerance(0.5, 0.2, "lower"), row(19, "min time to collision [s]", "{:.2f}")},
      {"ssm_conflicts", kInt, "", kCosim, nullptr,
       "conflicts SUMO's SSM device of the ego logged in ssm.xml (an encounter with TTC below 3 s, DRAC above 3 m/s^2 "
       "or PET below 2 s; absent: no ssm.xml)",
       tolerance(2, {}, "higher"), row(20, "SSM conflicts")},
      {"ssm_min_ttc_s", kNumber, "s", kCosim, nullptr,
       "smallest TTC over the SSM conflicts (absent: none measured)",  //
       shown(), row(21, "SSM min TTC [s]", "{:.2f}")},
      {"ssm_max_drac_mps2", kNumber, "m/s^2", kCosim, nullptr,
       "largest deceleration rate to avoid a crash (DRAC) over the SSM conflicts (absent: none measured)",  //
       shown(), no_row()},
      {"ssm_min_pet_s", kNumber, "s", kCosim, nullptr,
       "smallest post-encroachment time over the SSM conflicts (absent: none measured)",  //
       shown(), no_row()},
      // The fleet (scenario key `fleet`, plugin/fleet.hpp): written only by a run with one.
      {"fleet_vehicles", kInt, "", kCosim, nullptr,
       "vehicles of SUMO's traffic the controller drove besides the ego (fleet.type, fleet.share); one row each in "
       "fleet.csv",
       shown(), no_row()},
      {"controlled_vehicles", kInt, "", kCosim, nullptr,
       "vehicles the controller drove: the ego (unless SUMO's driver had it: advroad run --ego-driver sumo, share 0 of "
       "advroad compare --shares) and fleet_vehicles",
       shown(), no_row()},
      {"fleet_skipped", kInt, "", kCosim, nullptr,
       "fleet vehicles SUMO kept driving: their route needs what the controller cannot drive (a lane change on an "
       "edge too short for it, a lane narrower than the car) or they were first seen inside a junction",
       shown(), no_row()},
      {"fleet_collisions", kInt, "", kCosim, nullptr,
       "collision events SUMO reported with a fleet vehicle in them while the controller drove it",  //
       must_be(0), no_row()},
      {"fleet_road_departures", kInt, "", kCosim, nullptr,
       "steps of fleet vehicles with a car corner outside the lane, summed over the fleet",  //
       must_be(0), no_row()},
      {"fleet_red_light_entries", kInt, "", kCosim, nullptr, "stop lines fleet vehicles crossed on red, summed",  //
       must_be(0), no_row()},
      {"fleet_fallback_steps", kInt, "", kCosim, nullptr, "fallback steps of the fleet's controllers, summed",  //
       shown(), no_row()},
      {"fleet_errors", kInt, "", kCosim, nullptr,
       "fleet vehicles handed back to SUMO after their step failed (fleet.csv's end 'error')",  //
       must_be(0), no_row()},
      {"fleet_arrived", kInt, "", kCosim, nullptr, "fleet vehicles SUMO reported arrived", shown(), no_row()},
      {"fleet_min_gap_m", kNumber, "m", kCosim, nullptr,
       "smallest gap of a fleet vehicle to the vehicle ahead on its path (absent: none seen)",  //
       shown(), no_row()},
      {"fleet_min_edge_margin_m", kNumber, "m", kCosim, nullptr,
       "smallest edge margin over the fleet's steps (the worst vehicle's min_edge_margin_m)",  //
       shown(), no_row()},
      {"fleet_comb_acc_mean", kNumber, "m/s^2", kCosim, nullptr,
       "mean over the fleet vehicles of their comb_acc_mean (comfort)",  //
       shown(), no_row()},
      {"fleet_solve_time_mean_s", kNumber, "s", kCosim, nullptr,
       "mean over the fleet's steps of the solve time (threads share the cores: see fleet_threads)",  //
       none(), no_row()},
      {"fleet_threads", kInt, "", kCosim, nullptr, "threads the step's solves ran on (--threads)", none(), no_row()},
      {"network_trips", kInt, "", kCosim, nullptr,
       "trips of the run in tripinfo.xml, ego and fleet included, those still under way at the run's end with their "
       "figures so far (--tripinfo-output.write-unfinished)",  //
       shown(), no_row()},
      {"network_mean_travel_time_s", kNumber, "s", kCosim, nullptr,
       "mean duration of the trips (tripinfo.xml)",  //
       shown(), no_row()},
      {"network_mean_time_loss_s", kNumber, "s", kCosim, nullptr,
       "mean time loss of the trips: the time lost to driving below the ideal speed (tripinfo.xml)",  //
       shown(), no_row()},
      {"network_mean_speed_mps", kNumber, "m/s", kCosim, nullptr,
       "mean over the trips of their average speed, routeLength / duration (tripinfo.xml; trips of no duration left "
       "out)",  //
       shown(), no_row()},
      {"network_halts", kInt, "", kCosim, nullptr,
       "halts (SUMO's waitingCount: speed below 0.1 m/s) summed over the trips (tripinfo.xml)",  //
       shown(), no_row()},
      {"network_max_halting", kInt, "", kCosim, nullptr,
       "most vehicles halting at once in the network (summary.xml)",  //
       shown(), no_row()},
      {"network_fleet_mean_time_loss_s", kNumber, "s", kCosim, nullptr,
       "mean time loss of the fleet's trips (absent: none)",  //
       shown(), no_row()},
      {"network_others_mean_time_loss_s", kNumber, "s", kCosim, nullptr,
       "mean time loss of the trips of the vehicles neither ego nor fleet (absent: none)",  //
       shown(), no_row()},
      {"network_fleet_mean_speed_mps", kNumber, "m/s", kCosim, nullptr,
       "mean average speed of the fleet's trips (absent: none)",  //
       shown(), no_row()},
      {"network_others_mean_speed_mps", kNumber, "m/s", kCosim, nullptr,
       "mean average speed of the trips of the vehicles neither ego nor fleet (absent: none)",  //
       shown(), no_row()},
      {"sumo_steps", kInt, "", kCosim, nullptr, "SUMO simulation steps", none(), no_row()},
      {"wall_time_s", kNumber, "s", kCosim, nullptr, "wall-clock time of the co-simulation", none(), no_row()},
      {"scenario", kText, "", kIdentity, nullptr, "the scenario's name", none(), no_row()},
      {"terminal", kText, "", kIdentity, nullptr, "the terminal variant", none(), no_row()},
      {"horizon_s", kNumber, "s", kIdentity, nullptr, "the prediction horizon", none(), no_row()},
      {"infeasible_solves", kInt, "", kLoop, nullptr, "steps whose solve was not accepted", none(), no_row(),
       "it always equalled fallback_steps (a step falls back exactly when its solve is not accepted)"},
  };
}

const char* type_name(MetricType type) {
  switch (type) {
    case MetricType::boolean: return "true/false";
    case MetricType::integer: return "integer";
    case MetricType::number: return "number";
    case MetricType::text: return "text";
  }
  return "";
}

const char* source_name(MetricSource source) {
  switch (source) {
    case MetricSource::closed_loop: return "closed loop";
    case MetricSource::cosim: return "SUMO run";
    case MetricSource::identity: return "run identity";
  }
  return "";
}

std::string gate_text(const GateRule& g) {
  switch (g.kind) {
    case Kind::none: return "";
    case Kind::shown: return "shown, not gated";
    case Kind::must_be: return "must be " + g.must_be.dump();
    case Kind::tolerance: {
      std::string tol;
      if (g.abs) tol = fmt::format("{:g}", *g.abs);
      if (g.rel) tol = (tol.empty() ? "" : "max(" + tol + ", ") + fmt::format("{:g} %", 100 * *g.rel) + (g.abs ? ")" : "");
      std::string text = g.worse ? fmt::format("{} by more than {}", g.worse, tol) : "off by more than " + tol;
      if (g.min) text += fmt::format("; never below {:g}", *g.min);
      return "regression when " + text;
    }
  }
  return "";
}

}  // namespace

const std::vector<MetricSpec>& metric_schema() {
  static const std::vector<MetricSpec> schema = build_schema();
  return schema;
}

const MetricSpec* find_metric(std::string_view key) {
  for (const MetricSpec& m : metric_schema())
    if (key == m.key) return &m;
  return nullptr;
}

std::vector<const MetricSpec*> table_metrics() {
  std::vector<const MetricSpec*> rows;
  for (const MetricSpec& m : metric_schema())
    if (m.column.row >= 0) rows.push_back(&m);
  std::sort(rows.begin(), rows.end(), [](const MetricSpec* a, const MetricSpec* b) { return a->column.row < b->column.row; });
  return rows;
}

void put_metric(nlohmann::json& metrics, std::string_view key, nlohmann::json value) {
  const MetricSpec* m = find_metric(key);
  if (!m || m->retired) throw std::logic_error("metrics.json key '" + std::string(key) + "' is not in the schema (src/sim/metric_schema.cpp)");
  metrics[m->key] = std::move(value);
}

std::string metric_schema_markdown() {
  std::string out =
      "| key | type | unit | written by | how it is computed | new baseline's rule | comparison table |\n"
      "|---|---|---|---|---|---|---|\n";
  std::string retired;
  for (const MetricSpec& m : metric_schema()) {
    if (m.retired) {
      retired += fmt::format("- `{}` ({}): no longer written; {}. A baseline that still lists it shows it as retired, "
                             "not gated, and `--update` drops it.\n",
                             m.key, m.description, m.retired);
      continue;
    }
    const std::string column = m.column.row < 0 ? "" : std::string(m.column.label) + (m.column.paper ? " (beside the paper's)" : "");
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} | {} |\n", m.key, type_name(m.type), m.unit, source_name(m.source),
                       m.description, gate_text(m.gate), column);
  }
  if (!retired.empty()) out += "\nRetired keys:\n\n" + retired;
  return out;
}

}  // namespace advroad
