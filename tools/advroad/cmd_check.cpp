// advroad check: the regression gate. A run's metrics.json against a stored
// baseline with per-metric tolerances (schema in baseline.hpp); --update rewrites
// the baseline from a run when a change is intended.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "baseline.hpp"
#include "cli_common.hpp"
#include "model/error.hpp"
#include "sim/metric_schema.hpp"

namespace advroad::cli {
namespace {

namespace fs = std::filesystem;

struct CheckOptions {
  std::string baseline;
  std::vector<std::string> metrics;
  bool update = false;
};

std::string run_name(const nlohmann::json& m) {
  std::string name = m.value(metric_key::scenario, std::string("?")) + " " + m.value(metric_key::terminal, std::string("?"));
  if (m.contains(metric_key::horizon_s) && m[metric_key::horizon_s].is_number())
    name += fmt::format(" @ {:g} s", m[metric_key::horizon_s].get<double>());
  return name;
}

std::vector<std::string> regressions(const std::vector<MetricCheck>& checks) {
  std::vector<std::string> out;
  for (const MetricCheck& c : checks)
    if (c.verdict == Verdict::regression) out.push_back(c.metric + " " + c.why);
  return out;
}

// Prints the table of one run and returns whether it regressed.
bool check_one(const Baseline& baseline, const std::string& file) {
  const nlohmann::json metrics = read_metrics(file);
  check_identity(baseline, metrics, file);
  const std::vector<MetricCheck> checks = check_metrics(baseline, metrics);
  std::printf("%s (%s) against %s\n%s", file.c_str(), run_name(metrics).c_str(), baseline.file.c_str(), check_table(checks).c_str());
  const std::vector<std::string> bad = regressions(checks);
  int gated = 0;
  for (const MetricCheck& c : checks) gated += c.verdict != Verdict::info;  // a retired metric is not gated
  if (bad.empty()) {
    std::printf("ok: all %d gated metrics within the baseline\n\n", gated);
    return false;
  }
  for (const std::string& b : bad) std::printf("REGRESSION %s\n", b.c_str());
  std::printf("\n");
  return true;
}

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path parent = fs::absolute(path).parent_path();
  if (!fs::is_directory(parent)) throw InputError(path.string() + ": folder " + parent.string() + " does not exist");
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw InputError(path.string() + ": cannot be written");
  }
  fs::rename(tmp, path);
}

int update(const CheckOptions& o) {
  if (o.metrics.size() != 1)
    throw InputError("--update rewrites the baseline from one run: give one METRICS.json, not " + std::to_string(o.metrics.size()));
  const std::string& file = o.metrics.front();
  const nlohmann::json metrics = read_metrics(file);
  std::optional<Baseline> old;
  if (fs::exists(o.baseline)) {
    old = read_baseline(o.baseline);
    check_identity(*old, metrics, file);
    std::printf("before the update:\n%s", check_table(check_metrics(*old, metrics)).c_str());
  }
  const nlohmann::ordered_json document = updated_baseline(old ? &*old : nullptr, metrics);
  const Baseline fresh = parse_baseline(document, o.baseline);
  // Tolerances hold around the new values by construction; what can still fail are the
  // absolute requirements (must_be, min, max), which no update may relax.
  const std::vector<std::string> bad = regressions(check_metrics(fresh, metrics));
  if (!bad.empty()) {
    for (const std::string& b : bad) std::printf("REGRESSION %s\n", b.c_str());
    std::printf("%s not updated: the run breaks the baseline's absolute requirements (edit the file to change them)\n",
                o.baseline.c_str());
    return kFailed;
  }
  write_atomically(o.baseline, document.dump(2) + "\n");
  std::printf("%s %s from %s (%s)\n", o.baseline.c_str(), old ? "updated" : "created", file.c_str(), run_name(metrics).c_str());
  return kOk;
}

int run(const CheckOptions& o) {
  if (o.update) return update(o);
  const Baseline baseline = read_baseline(o.baseline);
  // Every file is read and matched before any verdict, so bad input is exit 2.
  for (const std::string& file : o.metrics) check_identity(baseline, read_metrics(file), file);
  bool regressed = false;
  for (const std::string& file : o.metrics) regressed = check_one(baseline, file) || regressed;
  return regressed ? kFailed : kOk;
}

}  // namespace

void add_check_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand("check", "Regression gate: compare runs' metrics.json with a stored baseline and its tolerances");
  cmd->add_option("--baseline", o->baseline, "Baseline file (JSON; see tests/baselines/ and the schema in tools/advroad/baseline.hpp)")
      ->required();
  cmd->add_option("metrics", o->metrics, "metrics.json of runs, or run folders holding one (advroad run writes it)")->required();
  cmd->add_flag("--update", o->update,
                "Rewrite the baseline's recorded values (and run identity) from the one run given, keeping its rules; "
                "create it with the default rules if it does not exist");
  cmd->footer(
      "Per metric the baseline holds 'baseline' (the recorded value) and rules: must_be V; abs A / rel R (deviation "
      "allowed: max(A, R |baseline|)) with worse: lower | higher | either; min X / max Y (hard bounds). No rule: shown, "
      "not gated.\nExit codes: 0 no regression (or baseline written); 1 a regression (each named), or --update refused; "
      "2 bad input (a missing or malformed file, the wrong run for the baseline).");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace advroad::cli
