// The baseline rules of advroad check (tools/advroad/baseline.hpp).
#include <gtest/gtest.h>

#include "baseline.hpp"
#include "model/error.hpp"

namespace advroad::cli {
namespace {

using ojson = nlohmann::ordered_json;

nlohmann::json run_metrics() {
  return {{"scenario", "city"},       {"terminal", "dd-adaptive"}, {"horizon_s", 2.0},      {"completed", true},
          {"outcome", "completed"},   {"road_departures", 0},      {"min_edge_margin_m", 0.39}, {"max_abs_d_m", 0.19},
          {"comb_acc_mean", 0.80},    {"solve_time_mean_s", 0.0095}, {"fallback_steps", 0}};
}

Baseline baseline_of(const char* text) { return parse_baseline(ojson::parse(text), "b.json"); }

const MetricCheck& find(const std::vector<MetricCheck>& checks, const std::string& metric) {
  for (const MetricCheck& c : checks)
    if (c.metric == metric) return c;
  throw std::runtime_error("no check of " + metric);
}

TEST(Baseline, MustBeHoldsAndBreaks) {
  const Baseline b = baseline_of(R"({"metrics": {"completed": {"baseline": true, "must_be": true},
                                                  "road_departures": {"baseline": 0, "must_be": 0}}})");
  nlohmann::json m = run_metrics();
  for (const MetricCheck& c : check_metrics(b, m)) EXPECT_EQ(c.verdict, Verdict::ok) << c.metric;
  m["completed"] = false;
  m["road_departures"] = 1;
  const auto checks = check_metrics(b, m);
  EXPECT_EQ(find(checks, "completed").verdict, Verdict::regression);
  EXPECT_EQ(find(checks, "completed").why, "false, must be true");
  EXPECT_EQ(find(checks, "road_departures").verdict, Verdict::regression);
}

TEST(Baseline, IntegerAndDoubleZeroAreTheSame) {
  const Baseline b = baseline_of(R"({"metrics": {"road_departures": {"baseline": 0, "must_be": 0}}})");
  nlohmann::json m = run_metrics();
  m["road_departures"] = 0.0;
  EXPECT_EQ(check_metrics(b, m).front().verdict, Verdict::ok);
}

TEST(Baseline, OneSidedToleranceAndHardBound) {
  // Accepted: >= max(0.39 - 0.1, 0.05) = 0.29.
  const Baseline b = baseline_of(R"({"metrics": {"min_edge_margin_m": {"baseline": 0.39, "abs": 0.1, "worse": "lower", "min": 0.05}}})");
  EXPECT_EQ(b.rules.front().accepted(), ">= 0.29");
  nlohmann::json m = run_metrics();
  m["min_edge_margin_m"] = 0.30;
  EXPECT_EQ(check_metrics(b, m).front().verdict, Verdict::ok);
  m["min_edge_margin_m"] = 0.28;
  const MetricCheck c = check_metrics(b, m).front();
  EXPECT_EQ(c.verdict, Verdict::regression);
  EXPECT_EQ(c.why, "0.28 < 0.29 (baseline 0.39)");
  // Far better than the baseline is no regression, but worth an update.
  m["min_edge_margin_m"] = 0.6;
  EXPECT_EQ(check_metrics(b, m).front().verdict, Verdict::better);
}

TEST(Baseline, HardBoundCutsTheTolerance) {
  const Baseline b = baseline_of(R"({"metrics": {"min_edge_margin_m": {"baseline": 0.1, "abs": 0.1, "worse": "lower", "min": 0.05}}})");
  EXPECT_EQ(b.rules.front().accepted(), ">= 0.05");
  nlohmann::json m = run_metrics();
  m["min_edge_margin_m"] = 0.04;
  EXPECT_EQ(check_metrics(b, m).front().verdict, Verdict::regression);
}

TEST(Baseline, RelativeToleranceBothSides) {
  // max(abs 0.01, rel 0.15 * 0.8 = 0.12): [0.68, 0.92].
  const Baseline b = baseline_of(R"({"metrics": {"comb_acc_mean": {"baseline": 0.8, "rel": 0.15, "abs": 0.01}}})");
  EXPECT_EQ(b.rules.front().accepted(), "0.68 .. 0.92");
  nlohmann::json m = run_metrics();
  for (double v : {0.69, 0.8, 0.91}) {
    m["comb_acc_mean"] = v;
    EXPECT_EQ(check_metrics(b, m).front().verdict, Verdict::ok) << v;
  }
  for (double v : {0.67, 0.93}) {
    m["comb_acc_mean"] = v;
    EXPECT_EQ(check_metrics(b, m).front().verdict, Verdict::regression) << v;
  }
}

TEST(Baseline, MissingMetricOrWrongTypeIsARegression) {
  const Baseline b = baseline_of(R"({"metrics": {"distance_m": {"baseline": 777, "rel": 0.02},
                                                  "max_abs_d_m": {"baseline": 0.19, "abs": 0.1}}})");
  nlohmann::json m = run_metrics();
  m["max_abs_d_m"] = "wide";
  const auto checks = check_metrics(b, m);
  EXPECT_EQ(find(checks, "distance_m").verdict, Verdict::regression);
  EXPECT_EQ(find(checks, "distance_m").value, "(missing)");
  EXPECT_EQ(find(checks, "max_abs_d_m").verdict, Verdict::regression);
}

TEST(Baseline, NoRuleIsShownNotGated) {
  const Baseline b = baseline_of(R"({"metrics": {"solve_time_mean_s": {"baseline": 0.001}}})");
  EXPECT_FALSE(b.rules.front().gated());
  EXPECT_EQ(check_metrics(b, run_metrics()).front().verdict, Verdict::info);
}

TEST(Baseline, MalformedFilesNameTheKey) {
  auto message = [](const char* text) {
    try {
      baseline_of(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message(R"({"metrics": {"x": {"baseline": 1, "tolerance": 2}}})").find("metrics.x: unknown key 'tolerance'"), std::string::npos);
  EXPECT_NE(message(R"({"metrics": {"x": {"abs": 2}}})").find("key 'baseline' is required"), std::string::npos);
  EXPECT_NE(message(R"({"metrics": {"x": {"baseline": 1, "min": 2, "max": 1}}})").find("is above max"), std::string::npos);
  EXPECT_NE(message(R"({"metrics": {"x": {"baseline": 1, "abs": -1}}})").find("metrics.x.abs must be >= 0"), std::string::npos);
  EXPECT_NE(message(R"({"metrics": {"x": {"baseline": 1, "abs": 1, "worse": "up"}}})").find("worse 'up'"), std::string::npos);
  EXPECT_NE(message(R"({"metrics": {"x": {"baseline": 1, "worse": "lower"}}})").find("needs a tolerance"), std::string::npos);
  EXPECT_NE(message(R"({"metrics": {"x": {"baseline": true, "must_be": true, "abs": 1}}})").find("takes no 'abs'"), std::string::npos);
  EXPECT_NE(message(R"({"metrics": {"x": {"baseline": true, "abs": 1}}})").find("need a numeric baseline"), std::string::npos);
  EXPECT_NE(message(R"({"metric": {}})").find("unknown key 'metric'"), std::string::npos);
  EXPECT_NE(message(R"({"metrics": {}})").find("'metrics' is required"), std::string::npos);
}

TEST(Baseline, IdentityOfTheRun) {
  const Baseline b = baseline_of(R"({"run": {"scenario": "city", "terminal": "nndk-adaptive", "horizon_s": 2},
                                     "metrics": {"completed": {"baseline": true, "must_be": true}}})");
  try {
    check_identity(b, run_metrics(), "m.json");
    FAIL() << "a dd-adaptive run passed for an nndk-adaptive baseline";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("terminal is dd-adaptive"), std::string::npos) << e.what();
  }
  const Baseline same = baseline_of(R"({"run": {"scenario": "city", "terminal": "dd-adaptive", "horizon_s": 2.0},
                                        "metrics": {"completed": {"baseline": true, "must_be": true}}})");
  EXPECT_NO_THROW(check_identity(same, run_metrics(), "m.json"));
}

TEST(Baseline, NewBaselineFromARunPassesOnThatRun) {
  const nlohmann::json m = run_metrics();
  const ojson doc = updated_baseline(nullptr, m);
  EXPECT_EQ(doc["run"]["terminal"], "dd-adaptive");
  EXPECT_EQ(doc["metrics"]["completed"]["must_be"], true);
  EXPECT_EQ(doc["metrics"]["road_departures"]["must_be"], 0);
  EXPECT_FALSE(doc["metrics"].contains("collisions"));  // not in this run's metrics
  const Baseline b = parse_baseline(doc, "new.json");
  EXPECT_FALSE(find(check_metrics(b, m), "solve_time_mean_s").verdict == Verdict::regression);
  for (const MetricCheck& c : check_metrics(b, m)) EXPECT_NE(c.verdict, Verdict::regression) << c.metric;
}

TEST(Baseline, UpdateKeepsRulesAndDescription) {
  const Baseline old = baseline_of(R"({"description": "mine", "metrics": {
      "max_abs_d_m": {"baseline": 0.5, "abs": 0.02, "worse": "higher"},
      "completed": {"baseline": true, "must_be": true}}})");
  const ojson doc = updated_baseline(&old, run_metrics());
  EXPECT_EQ(doc["description"], "mine");
  EXPECT_DOUBLE_EQ(doc["metrics"]["max_abs_d_m"]["baseline"].get<double>(), 0.19);
  EXPECT_DOUBLE_EQ(doc["metrics"]["max_abs_d_m"]["abs"].get<double>(), 0.02);
  EXPECT_EQ(doc["metrics"].size(), 2u);
  EXPECT_EQ(doc["run"]["scenario"], "city");
}

TEST(Baseline, UpdateRefusesAMetricTheRunLacks) {
  const Baseline old = baseline_of(R"({"metrics": {"lap_time": {"baseline": 1, "abs": 1}}})");
  EXPECT_THROW(updated_baseline(&old, run_metrics()), InputError);
}

// An old baseline may still gate infeasible_solves, which runs no longer write (it
// always equalled fallback_steps): shown as retired, not a regression; --update drops it.
TEST(Baseline, ARetiredMetricIsShownNotGatedAndDroppedByUpdate) {
  const Baseline old = baseline_of(R"({"metrics": {"infeasible_solves": {"baseline": 0, "abs": 30, "rel": 1.0, "worse": "higher"},
                                                    "fallback_steps": {"baseline": 0, "abs": 30, "rel": 1.0, "worse": "higher"}}})");
  const std::vector<MetricCheck> checks = check_metrics(old, run_metrics());
  EXPECT_EQ(find(checks, "infeasible_solves").verdict, Verdict::info);
  EXPECT_EQ(find(checks, "infeasible_solves").value, "(retired)");
  EXPECT_NE(find(checks, "infeasible_solves").why.find("fallback_steps"), std::string::npos);
  EXPECT_EQ(find(checks, "fallback_steps").verdict, Verdict::ok);
  const ojson doc = updated_baseline(&old, run_metrics());
  EXPECT_FALSE(doc["metrics"].contains("infeasible_solves"));
  EXPECT_TRUE(doc["metrics"].contains("fallback_steps"));
}

// A new baseline's rules are the schema's, written as before the schema (30, not 30.0).
TEST(Baseline, NewBaselineRulesAsWritten) {
  nlohmann::json m = run_metrics();
  m["failsafe_steps"] = 0;
  m["solve_time_p95_s"] = 0.02;
  const ojson doc = updated_baseline(nullptr, m);
  EXPECT_EQ(doc["metrics"]["fallback_steps"].dump(), R"({"baseline":0,"abs":30,"rel":1.0,"worse":"higher"})");
  EXPECT_EQ(doc["metrics"]["min_edge_margin_m"].dump(), R"({"baseline":0.39,"abs":0.1,"worse":"lower","min":0.05})");
  EXPECT_EQ(doc["metrics"]["solve_time_p95_s"].dump(), R"({"baseline":0.02})");
  EXPECT_EQ(doc["description"], "city, dd-adaptive at 2 s");
}

TEST(Baseline, TableListsEveryMetric) {
  const Baseline b = baseline_of(R"({"metrics": {"completed": {"baseline": true, "must_be": true},
                                                  "max_abs_d_m": {"baseline": 0.1, "abs": 0.05, "worse": "higher"}}})");
  const std::string table = check_table(check_metrics(b, run_metrics()));
  EXPECT_NE(table.find("metric"), std::string::npos);
  EXPECT_NE(table.find("verdict"), std::string::npos);
  EXPECT_NE(table.find("REGRESSION: 0.19 > 0.15 (baseline 0.1)"), std::string::npos) << table;
  EXPECT_NE(table.find("== true"), std::string::npos) << table;
}

}  // namespace
}  // namespace advroad::cli
