#include "sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "model/error.hpp"
#include "sim/metric_schema.hpp"

namespace advroad {

RunMetrics compute_metrics(const std::vector<StepRecord>& records, bool completed) {
  RunMetrics m;
  m.completed = completed;
  if (records.empty()) return m;
  m.min_edge_margin_m = records.front().edge_margin;
  std::vector<double> times;
  times.reserve(records.size());
  double sum_abs_d = 0, sum_comb = 0, sum_time = 0, sum_cpu = 0, sum_iter = 0;
  for (const StepRecord& r : records) {
    if (r.edge_margin < 0) ++m.road_departures;
    m.min_edge_margin_m = std::min(m.min_edge_margin_m, r.edge_margin);
    m.max_abs_d_m = std::max(m.max_abs_d_m, std::abs(r.d));
    sum_abs_d += std::abs(r.d);
    m.v_max_mps = std::max(m.v_max_mps, r.v);
    const double comb = std::hypot(r.a_lat, r.a_long);
    sum_comb += comb;
    m.comb_acc_max = std::max(m.comb_acc_max, comb);
    m.lat_acc_max = std::max(m.lat_acc_max, std::abs(r.a_lat));
    if (r.fallback != Fallback::none) ++m.fallback_steps;
    if (r.fallback == Fallback::failsafe) ++m.failsafe_steps;
    if (r.fallback == Fallback::plan_backup) ++m.plan_backup_steps;
    if (r.full_accel) ++m.full_accel_steps;
    m.terminal_relaxed_steps += r.terminal_relaxed != 0;
    m.max_kmax_gap = std::max(m.max_kmax_gap, r.kmax_gap);
    m.candidate_infeasible_steps += r.candidate != "none" && r.candidate != "ok";
    m.solver_failure_steps += r.solver_failure != 0;
    if (r.fallback == Fallback::none && r.network_fallback != network_fallback_name(NetworkFallback::none))
      ++m.network_fallback_steps;
    sum_time += r.solve_time_s;
    sum_cpu += r.solve_cpu_s;
    sum_iter += r.iterations;
    times.push_back(r.solve_time_s);
    m.solve_time_max_s = std::max(m.solve_time_max_s, r.solve_time_s);
  }
  const double n = static_cast<double>(records.size());
  const StepRecord& last = records.back();
  m.sim_time_s = last.t + (records.size() > 1 ? records[1].t - records[0].t : 0.0);
  m.distance_m = last.s - records.front().s;
  m.mean_abs_d_m = sum_abs_d / n;
  m.comb_acc_mean = sum_comb / n;
  m.solve_time_mean_s = sum_time / n;
  m.solve_cpu_mean_s = sum_cpu / n;
  m.iterations_mean = sum_iter / n;
  std::sort(times.begin(), times.end());
  m.solve_time_p95_s = times[static_cast<std::size_t>(std::ceil(0.95 * n)) - 1];
  return m;
}

nlohmann::json to_json(const RunMetrics& m) {
  nlohmann::json j = nlohmann::json::object();
  for (const MetricSpec& spec : metric_schema())
    if (spec.of_run) j[spec.key] = spec.of_run(m);
  return j;
}

void write_json(const std::string& path, const nlohmann::json& json) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot be written");
  out << json.dump(2) << '\n';
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace advroad
