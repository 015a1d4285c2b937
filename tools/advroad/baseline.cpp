#include "baseline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "model/error.hpp"
#include "sim/metric_schema.hpp"

namespace advroad::cli {
namespace {

using ojson = nlohmann::ordered_json;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A value as shown in the table: numbers with up to 6 significant digits.
template <typename Json>
std::string show(const Json& v) {
  if (v.is_boolean()) return v.template get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.template get<long long>());
  if (v.is_number()) return fmt::format("{:.6g}", v.template get<double>());
  if (v.is_string()) return v.template get<std::string>();
  return v.dump();
}

double rounded(double v) {
  if (!std::isfinite(v) || v == 0) return v;
  return std::stod(fmt::format("{:.6g}", v));
}

// The same value, ignoring whether JSON stored a number as an integer or a double.
template <typename A, typename B>
bool same_value(const A& a, const B& b) {
  if (a.is_number() && b.is_number()) return a.template get<double>() == b.template get<double>();
  if (a.is_boolean() && b.is_boolean()) return a.template get<bool>() == b.template get<bool>();
  if (a.is_string() && b.is_string()) return a.template get<std::string>() == b.template get<std::string>();
  return false;
}

struct Interval {
  double lo = -kInf, hi = kInf;
};

// The accepted interval of a numeric rule: the tolerance around the baseline (one-
// or two-sided), cut by the hard bounds.
Interval accepted_interval(const MetricRule& r) {
  Interval i;
  if (r.abs || r.rel) {
    const double base = r.baseline.get<double>();
    const double tol = std::max(r.abs.value_or(0.0), r.rel.value_or(0.0) * std::abs(base));
    if (r.worse != MetricRule::Worse::higher) i.lo = base - tol;
    if (r.worse != MetricRule::Worse::lower) i.hi = base + tol;
  }
  if (r.min) i.lo = std::max(i.lo, *r.min);
  if (r.max) i.hi = std::min(i.hi, *r.max);
  return i;
}

std::string show_bound(double v) { return fmt::format("{:.6g}", v); }

double number(const ojson& entry, const char* key, const std::string& where, bool non_negative) {
  const ojson& v = entry.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw InputError(where + "." + key + " must be a number, not " + v.dump());
  if (non_negative && v.get<double>() < 0) throw InputError(where + "." + key + " must be >= 0, not " + v.dump());
  return v.get<double>();
}

MetricRule parse_rule(const std::string& name, const ojson& entry, const std::string& origin) {
  const std::string where = origin + ": metrics." + name;
  if (!entry.is_object()) throw InputError(where + " must be an object like {\"baseline\": 0.39, \"abs\": 0.1}, not " + entry.dump());
  static const char* const kKeys[] = {"baseline", "must_be", "abs", "rel", "worse", "min", "max"};
  for (const auto& [key, value] : entry.items())
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys))
      throw InputError(where + ": unknown key '" + key + "' (valid: baseline, must_be, abs, rel, worse, min, max)");
  MetricRule r;
  r.name = name;
  if (!entry.contains("baseline")) throw InputError(where + ": key 'baseline' is required (the recorded value)");
  r.baseline = entry.at("baseline");
  if (!r.baseline.is_number() && !r.baseline.is_boolean() && !r.baseline.is_string())
    throw InputError(where + ".baseline must be a number, true/false or a string, not " + r.baseline.dump());
  if (entry.contains("must_be")) {
    r.must_be = entry.at("must_be");
    if (!r.must_be->is_number() && !r.must_be->is_boolean() && !r.must_be->is_string())
      throw InputError(where + ".must_be must be a number, true/false or a string, not " + r.must_be->dump());
    for (const char* key : {"abs", "rel", "worse", "min", "max"})
      if (entry.contains(key)) throw InputError(where + ": 'must_be' is exact and takes no '" + std::string(key) + "'");
    return r;
  }
  const bool numeric_rule = entry.contains("abs") || entry.contains("rel") || entry.contains("min") || entry.contains("max");
  if ((numeric_rule || entry.contains("worse")) && !r.baseline.is_number())
    throw InputError(where + ": abs, rel, worse, min and max need a numeric baseline, not " + r.baseline.dump());
  if (entry.contains("abs")) r.abs = number(entry, "abs", where, true);
  if (entry.contains("rel")) r.rel = number(entry, "rel", where, true);
  if (entry.contains("min")) r.min = number(entry, "min", where, false);
  if (entry.contains("max")) r.max = number(entry, "max", where, false);
  if (r.min && r.max && *r.min > *r.max)
    throw InputError(where + ": min " + show_bound(*r.min) + " is above max " + show_bound(*r.max));
  if (entry.contains("worse")) {
    const ojson& w = entry.at("worse");
    const std::string text = w.is_string() ? w.get<std::string>() : w.dump();
    if (text == "lower") r.worse = MetricRule::Worse::lower;
    else if (text == "higher") r.worse = MetricRule::Worse::higher;
    else if (text == "either") r.worse = MetricRule::Worse::either;
    else throw InputError(where + ".worse '" + text + "' (valid: lower, higher, either)");
    if (!r.abs && !r.rel) throw InputError(where + ": 'worse' needs a tolerance 'abs' or 'rel'");
  }
  return r;
}

// A recorded value: integers as they are, other numbers to 6 significant digits.
ojson recorded(const nlohmann::json& value) {
  return value.is_number_float() ? ojson(rounded(value.get<double>())) : ojson(value);
}

// A new baseline's entry for a metric of the run, from the schema's rule; null when
// the schema puts none there.
ojson default_rule(const GateRule& g, const nlohmann::json& value) {
  ojson r;
  switch (g.kind) {
    case GateRule::Kind::none: return nullptr;
    case GateRule::Kind::must_be:
      r["baseline"] = value;
      r["must_be"] = g.must_be;
      return r;
    case GateRule::Kind::shown:
    case GateRule::Kind::tolerance:
      if (!value.is_number()) return nullptr;
      r["baseline"] = recorded(value);
      // A whole abs is a count of steps, written as one (30, not 30.0).
      if (g.abs) r["abs"] = *g.abs == std::floor(*g.abs) ? ojson(static_cast<long long>(*g.abs)) : ojson(*g.abs);
      if (g.rel) r["rel"] = *g.rel;
      if (g.worse) r["worse"] = g.worse;
      if (g.min) r["min"] = *g.min;
      return r;
  }
  return nullptr;
}

// The schema's reason when `name` is a retired metric, else nullptr.
const char* retired(const std::string& name) {
  const MetricSpec* m = find_metric(name);
  return m ? m->retired : nullptr;
}

}  // namespace

std::string MetricRule::accepted() const {
  if (must_be) return "== " + show(*must_be);
  if (!gated()) return "(not gated)";
  const Interval i = accepted_interval(*this);
  if (i.lo == -kInf) return "<= " + show_bound(i.hi);
  if (i.hi == kInf) return ">= " + show_bound(i.lo);
  return show_bound(i.lo) + " .. " + show_bound(i.hi);
}

Baseline parse_baseline(const ojson& document, const std::string& origin) {
  if (!document.is_object()) throw InputError(origin + ": a baseline is a JSON object with key 'metrics'");
  for (const auto& [key, value] : document.items())
    if (key != "description" && key != "run" && key != "metrics")
      throw InputError(origin + ": unknown key '" + key + "' (valid: description, run, metrics)");
  if (!document.contains("metrics") || !document.at("metrics").is_object() || document.at("metrics").empty())
    throw InputError(origin + ": key 'metrics' is required: an object of metric rules");
  if (document.contains("run") && !document.at("run").is_object())
    throw InputError(origin + ": 'run' must be an object like {\"scenario\": \"city\", \"terminal\": \"dd-adaptive\", \"horizon_s\": 2}");
  if (document.contains("description") && !document.at("description").is_string())
    throw InputError(origin + ": 'description' must be a string");
  Baseline b;
  b.file = origin;
  b.document = document;
  for (const auto& [name, entry] : document.at("metrics").items()) b.rules.push_back(parse_rule(name, entry, origin));
  return b;
}

Baseline read_baseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": baseline file not found");
  ojson document;
  try {
    document = ojson::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
  return parse_baseline(document, path);
}

nlohmann::json read_metrics(const std::string& given) {
  // A run folder stands for its metrics.json.
  const std::string path = std::filesystem::is_directory(given) ? (std::filesystem::path(given) / "metrics.json").string() : given;
  std::ifstream in(path);
  if (!in) throw InputError(path + ": metrics file not found");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
  if (!j.is_object()) throw InputError(path + ": not a metrics file (a JSON object)");
  return j;
}

void check_identity(const Baseline& baseline, const nlohmann::json& metrics, const std::string& metrics_file) {
  if (!baseline.document.contains("run")) return;
  for (const auto& [key, expected] : baseline.document.at("run").items()) {
    const auto it = metrics.find(key);
    if (it == metrics.end() || !same_value(expected, *it))
      throw InputError(metrics_file + ": " + key + " is " + (it == metrics.end() ? std::string("missing") : show(*it)) + ", the baseline " +
                       baseline.file + " is for " + key + " " + show(expected) + " (the wrong run?)");
  }
}

std::vector<MetricCheck> check_metrics(const Baseline& baseline, const nlohmann::json& metrics) {
  std::vector<MetricCheck> out;
  for (const MetricRule& r : baseline.rules) {
    MetricCheck c;
    c.metric = r.name;
    c.baseline = show(r.baseline);
    c.accepted = r.accepted();
    const auto it = metrics.find(r.name);
    if (it == metrics.end() && retired(r.name)) {
      c.value = "(retired)";
      c.verdict = Verdict::info;
      c.why = std::string("a retired metric: ") + retired(r.name) + "; --update drops it";
      out.push_back(c);
      continue;
    }
    if (it == metrics.end()) {
      c.value = "(missing)";
      c.verdict = r.gated() ? Verdict::regression : Verdict::info;
      c.why = "not in the run's metrics";
      out.push_back(c);
      continue;
    }
    const nlohmann::json& v = *it;
    c.value = show(v);
    if (!r.gated()) {
      c.verdict = Verdict::info;
    } else if (r.must_be) {
      c.verdict = same_value(*r.must_be, v) ? Verdict::ok : Verdict::regression;
      if (c.verdict == Verdict::regression) c.why = c.value + ", must be " + show(*r.must_be);
    } else if (!v.is_number() || !std::isfinite(v.get<double>())) {
      c.verdict = Verdict::regression;
      c.why = c.value + " is not a finite number";
    } else {
      const double x = v.get<double>();
      const Interval i = accepted_interval(r);
      if (x < i.lo) {
        c.verdict = Verdict::regression;
        c.why = c.value + " < " + show_bound(i.lo) + " (baseline " + c.baseline + ")";
      } else if (x > i.hi) {
        c.verdict = Verdict::regression;
        c.why = c.value + " > " + show_bound(i.hi) + " (baseline " + c.baseline + ")";
      } else if (r.abs || r.rel) {
        // Beyond the tolerance on the side that is not a regression: worth an --update.
        const double base = r.baseline.get<double>();
        const double tol = std::max(r.abs.value_or(0.0), r.rel.value_or(0.0) * std::abs(base));
        if (std::abs(x - base) > tol) c.verdict = Verdict::better;
      }
    }
    out.push_back(c);
  }
  return out;
}

std::string check_table(const std::vector<MetricCheck>& checks) {
  const char* const kHead[] = {"metric", "baseline", "value", "accepted", "verdict"};
  auto verdict = [](const MetricCheck& c) -> std::string {
    switch (c.verdict) {
      case Verdict::ok: return "ok";
      case Verdict::better: return "ok (better than the tolerance: consider --update)";
      case Verdict::regression: return "REGRESSION: " + c.why;
      case Verdict::info: return "info";
    }
    return "";
  };
  std::vector<std::array<std::string, 5>> rows;
  rows.push_back({kHead[0], kHead[1], kHead[2], kHead[3], kHead[4]});
  for (const MetricCheck& c : checks) rows.push_back({c.metric, c.baseline, c.value, c.accepted, verdict(c)});
  std::array<std::size_t, 5> width{};
  for (const auto& row : rows)
    for (std::size_t i = 0; i < 4; ++i) width[i] = std::max(width[i], row[i].size());
  std::ostringstream out;
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < 4; ++i) out << row[i] << std::string(width[i] - row[i].size() + 2, ' ');
    out << row[4] << '\n';
  }
  return out.str();
}

ojson default_baseline_rules(const nlohmann::json& metrics) {
  ojson rules;
  for (const MetricSpec& m : metric_schema()) {
    const auto it = metrics.find(m.key);
    if (m.retired || it == metrics.end()) continue;
    if (ojson r = default_rule(m.gate, *it); !r.is_null()) rules[m.key] = std::move(r);
  }
  return rules;
}

ojson updated_baseline(const Baseline* existing, const nlohmann::json& metrics) {
  ojson doc;
  if (existing) {
    doc = existing->document;
    for (const MetricRule& r : existing->rules)
      if (!metrics.contains(r.name) && retired(r.name)) doc["metrics"].erase(r.name);
    for (auto& [name, entry] : doc["metrics"].items()) {
      const auto it = metrics.find(name);
      if (it == metrics.end()) throw InputError(existing->file + ": metric '" + name + "' is not in the run; remove it from the baseline");
      entry["baseline"] = recorded(*it);
    }
  } else {
    const std::string scenario = metrics.value(metric_key::scenario, std::string("?"));
    const std::string terminal = metrics.value(metric_key::terminal, std::string("?"));
    const double horizon = metrics.value(metric_key::horizon_s, NAN);
    doc["description"] = fmt::format("{}, {} at {:g} s", scenario, terminal, horizon);
    doc["metrics"] = default_baseline_rules(metrics);
  }
  ojson run;
  const ojson old_run = doc.contains("run") ? doc["run"] : ojson::object();
  for (const MetricSpec& m : metric_schema())
    if (m.source == MetricSource::identity && metrics.contains(m.key)) run[m.key] = metrics.at(m.key);
  for (const auto& [key, v] : old_run.items())
    if (!run.contains(key) && metrics.contains(key)) run[key] = metrics.at(key);
  // Keep the keys in the order description, run, metrics.
  ojson out;
  if (doc.contains("description")) out["description"] = doc["description"];
  out["run"] = run;
  out["metrics"] = doc["metrics"];
  return out;
}

}  // namespace advroad::cli
