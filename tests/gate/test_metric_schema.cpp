// The metrics schema (sim/metric_schema.hpp) against what is written and gated:
// metrics.json's keys, a real run's keys, the baselines' keys and rules.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "baseline.hpp"
#include "sim/metric_schema.hpp"
#include "sim/metrics.hpp"

namespace advroad {
namespace {

std::set<std::string> live_keys(MetricSource source) {
  std::set<std::string> keys;
  for (const MetricSpec& m : metric_schema())
    if (!m.retired && m.source == source) keys.insert(m.key);
  return keys;
}

TEST(MetricSchema, KeysAreUniqueAndDescribed) {
  std::set<std::string> seen;
  for (const MetricSpec& m : metric_schema()) {
    EXPECT_TRUE(seen.insert(m.key).second) << m.key;
    EXPECT_NE(std::string(m.description), "") << m.key;
    EXPECT_EQ(m.of_run != nullptr, m.source == MetricSource::closed_loop && !m.retired) << m.key;
  }
}

// to_json writes exactly the closed loop's live keys.
TEST(MetricSchema, ToJsonWritesTheClosedLoopsKeys) {
  std::set<std::string> written;
  const nlohmann::json json = to_json(RunMetrics{});
  for (const auto& [key, value] : json.items()) written.insert(key);
  EXPECT_EQ(written, live_keys(MetricSource::closed_loop));
}

// A real run's metrics.json (advroad run): every key is in the schema, and every key
// the co-simulation writes is there (message only when the run did not complete, the
// SSM measures only when SUMO logged a conflict, the fleet_* and network_* keys only in
// a run with a fleet; the closed loop's keys are checked on to_json above,
// sample-run.json predating full_accel_steps).
bool written_when_measured(const std::string& key) {
  namespace k = metric_key;
  const bool fleet_run_only = key.rfind("fleet_", 0) == 0 || key.rfind("network_", 0) == 0 || key == "controlled_vehicles";
  return key == k::message || key == k::ssm_min_ttc_s || key == k::ssm_max_drac_mps2 || key == k::ssm_min_pet_s ||
         fleet_run_only;
}

TEST(MetricSchema, ARunsMetricsMatchTheSchema) {
  std::ifstream in(std::string(ADVROAD_GATE_DATA) + "/sample-run.json");
  const nlohmann::json run = nlohmann::json::parse(in);
  for (const auto& [key, value] : run.items()) {
    const MetricSpec* m = find_metric(key);
    ASSERT_TRUE(m) << key << " is not in the schema";
    EXPECT_FALSE(m->retired) << key;
    switch (m->type) {
      case MetricType::boolean: EXPECT_TRUE(value.is_boolean()) << key; break;
      case MetricType::integer: EXPECT_TRUE(value.is_number_integer()) << key; break;
      case MetricType::number: EXPECT_TRUE(value.is_number()) << key; break;
      case MetricType::text: EXPECT_TRUE(value.is_string()) << key; break;
    }
  }
  for (const MetricSpec& m : metric_schema())
    if (!m.retired && m.source != MetricSource::closed_loop && !written_when_measured(m.key)) {
      EXPECT_TRUE(run.contains(m.key)) << m.key;
    }
}

// The bundled baselines gate the keys the schema's default rules gate, with the
// same rules (an --update keeps them; a new baseline gets them).
TEST(MetricSchema, BaselinesHoldTheSchemasRules) {
  for (const auto& entry : std::filesystem::directory_iterator(ADVROAD_BASELINES)) {
    const cli::Baseline b = cli::read_baseline(entry.path().string());
    for (const cli::MetricRule& r : b.rules) {
      const MetricSpec* m = find_metric(r.name);
      ASSERT_TRUE(m) << entry.path() << ": " << r.name;
      EXPECT_FALSE(m->retired) << entry.path() << ": " << r.name;
      EXPECT_EQ(r.gated(), m->gate.kind == GateRule::Kind::must_be || m->gate.kind == GateRule::Kind::tolerance) << r.name;
      if (m->gate.kind == GateRule::Kind::tolerance) {
        EXPECT_EQ(r.abs, m->gate.abs) << r.name;
        EXPECT_EQ(r.rel, m->gate.rel) << r.name;
        EXPECT_EQ(r.min, m->gate.min) << r.name;
      }
    }
  }
}

TEST(MetricSchema, PutMetricRefusesAnUndocumentedKey) {
  nlohmann::json j;
  put_metric(j, metric_key::collisions, 0);
  EXPECT_EQ(j.at("collisions"), 0);
  EXPECT_THROW(put_metric(j, "lap_time_s", 1.0), std::logic_error);
  EXPECT_THROW(put_metric(j, "infeasible_solves", 0), std::logic_error);  // retired
}

TEST(MetricSchema, MarkdownListsEveryKey) {
  const std::string md = metric_schema_markdown();
  for (const MetricSpec& m : metric_schema()) EXPECT_NE(md.find(std::string("`") + m.key + "`"), std::string::npos) << m.key;
  EXPECT_NE(md.find("| `min_edge_margin_m` | number | m |"), std::string::npos) << md;
}

}  // namespace
}  // namespace advroad
