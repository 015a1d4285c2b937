#pragma once
// advroad check: a run's metrics.json against a stored baseline with per-metric
// tolerances. The baseline file (JSON):
//
//   {
//     "description": "city, dd-adaptive at 2 s",          // optional, kept by --update
//     "run": {"scenario": "city", "terminal": "dd-adaptive", "horizon_s": 2},
//                                  // optional: the run it is for; another run is bad input
//     "metrics": {
//       "completed":         {"baseline": true, "must_be": true},
//       "road_departures":   {"baseline": 0, "must_be": 0},
//       "min_edge_margin_m": {"baseline": 0.394, "abs": 0.1, "worse": "lower", "min": 0.05},
//       "comb_acc_mean":     {"baseline": 0.803, "rel": 0.15},
//       "solve_time_mean_s": {"baseline": 0.0095}      // no rule: shown, not gated
//     }
//   }
//
// Per metric: "baseline" (the recorded value, required) and rules:
//   must_be V        the value must equal V (a number, true/false or a string);
//                    not combined with the others
//   abs A, rel R     allowed deviation from the baseline: max(A, R |baseline|)
//   worse            which deviation is a regression: "lower", "higher" or "either"
//                    (default); the other direction is never one
//   min X, max Y     hard bounds on the value, whatever the baseline
// A metric missing from the run, or of another type than its baseline, is a
// regression; one the metrics schema (sim/metric_schema.hpp) lists as retired is
// shown, not gated, and --update drops it.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace advroad::cli {

struct MetricRule {
  std::string name;
  nlohmann::ordered_json baseline;
  std::optional<nlohmann::ordered_json> must_be;
  std::optional<double> abs, rel, min, max;
  enum class Worse { either, lower, higher } worse = Worse::either;

  bool gated() const { return must_be || abs || rel || min || max; }
  // The accepted values, "[lo, hi]" as text: "== true", ">= 0.294", "761 .. 792",
  // "(not gated)".
  std::string accepted() const;
};

struct Baseline {
  std::string file;
  nlohmann::ordered_json document;  // as read, for --update to keep what it does not change
  std::vector<MetricRule> rules;    // in file order
};

// Reads and validates; InputError naming the file and key when it is not a baseline.
Baseline read_baseline(const std::string& path);
// The same from JSON text (`origin` names it in errors).
Baseline parse_baseline(const nlohmann::ordered_json& document, const std::string& origin);

enum class Verdict { ok, better, regression, info };

struct MetricCheck {
  std::string metric;
  std::string baseline, value, accepted;  // as shown
  Verdict verdict = Verdict::ok;
  std::string why;  // a regression: "0.21 < 0.294 (baseline 0.394)"
};

// Reads a metrics.json (or a run folder's); InputError naming the file when it is
// missing or not a JSON object.
nlohmann::json read_metrics(const std::string& path);

// InputError when the baseline's "run" block does not match the metrics (the wrong
// file given); `metrics_file` names it.
void check_identity(const Baseline& baseline, const nlohmann::json& metrics, const std::string& metrics_file);

std::vector<MetricCheck> check_metrics(const Baseline& baseline, const nlohmann::json& metrics);

// The table of metric, baseline, value, accepted, verdict.
std::string check_table(const std::vector<MetricCheck>& checks);

// The baseline document rewritten from a run: each metric's "baseline" (rounded to 6
// significant digits) and the "run" block from the metrics, rules and description
// kept. Without an existing baseline (nullptr), the default rules of
// default_baseline_rules() around the run's values.
nlohmann::ordered_json updated_baseline(const Baseline* existing, const nlohmann::json& metrics);

// The rules a new baseline gets: the metrics schema's (lane keeping and comfort;
// solver times shown or loosely bounded, since they follow the machine's load).
nlohmann::ordered_json default_baseline_rules(const nlohmann::json& metrics);

}  // namespace advroad::cli
