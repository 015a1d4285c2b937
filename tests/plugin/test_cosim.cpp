// run_scenario driven with the fake SUMO on a scripted straight road: the outcome,
// the records, what reached SUMO, and the files of the output folder, for a
// completed run, SUMO removing the ego, a collision and solver faults that force
// the fallback chain, SUMO's driver on the ego; SUMO's error line and the pose
// conversions.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cosim.hpp"
#include "ego_bridge.hpp"
#include "fake_sumo.hpp"
#include "model/error.hpp"
#include "model/vehicle.hpp"
#include "sim/step_record.hpp"
#include "sumo_session.hpp"

using namespace advroad;
using advroad::testing::FakeSumo;
namespace fs = std::filesystem;

namespace {

constexpr double kLimit = 10.0;  // [m/s]

// Two straight edges along x, 60 m and 80 m, one lane each, at 10 m/s; a parked
// background car.
FakeSumo straight_network() {
  FakeSumo sumo;
  sumo.add_lane("a", 0, {{0, 0}, {30, 0}, {60, 0}}, kLimit);
  sumo.add_lane("b", 0, {{60, 0}, {100, 0}, {140, 0}}, kLimit);
  sumo.link("a_0", "b_0");
  sumo.vehicles["parked"] = {{50, 10}, 90.0, 3.0, "a_0"};
  return sumo;
}

Scenario straight_scenario(const fs::path& out) {
  Scenario sc;
  sc.file = "straight.yaml";
  sc.name = "straight";
  sc.sumo.net = "straight.net.xml";
  sc.ego.route = {"a", "b"};
  sc.ego.vehicle_file = default_vehicle_file();
  sc.controller.terminal = "none";
  sc.controller.horizon_s = 1.5;
  sc.end.time_limit_s = 60.0;
  sc.outputs.dir = out.string();
  return sc;
}

class CoSimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // A folder of its own, so that the staging folders beside the output folder are this run's.
    base_ = fs::temp_directory_path() / ("advroad-cosim-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(base_);
    fs::create_directories(base_);
    out_ = base_ / "run";
  }
  void TearDown() override { fs::remove_all(base_); }
  nlohmann::json metrics() const { return nlohmann::json::parse(std::ifstream(out_ / "metrics.json")); }
  // Outputs in out_ and nothing staged left beside it.
  void expect_outputs(const CoSimResult& result) const {
    EXPECT_EQ(read_log_csv((out_ / "log.csv").string()).size(), result.run.records.size());
    EXPECT_EQ(metrics().at("outcome"), outcome_name(result.outcome));
    EXPECT_TRUE(fs::exists(out_ / "fcd.xml"));  // written by the fake when closed, moved in
    for (const auto& entry : fs::directory_iterator(out_.parent_path()))
      EXPECT_NE(entry.path().filename().string().rfind(".advroad-run-", 0), 0u) << entry.path();
  }
  fs::path base_, out_;
};

TEST_F(CoSimTest, CompletesTheRouteAndWritesItsOutputs) {
  FakeSumo sumo = straight_network();
  const Scenario sc = straight_scenario(out_);
  const CoSimResult result = run_scenario(sc, RunSettings{}, sumo);
  EXPECT_EQ(result.outcome, RunOutcome::completed) << result.message;
  EXPECT_TRUE(result.message.empty());
  const VehicleParams car = load_vehicle(default_vehicle_file());
  ASSERT_FALSE(result.run.records.empty());
  EXPECT_GT(result.run.records.back().s, 140.0 - car.length - 2.0 - 1.0);
  EXPECT_EQ(result.run.metrics.road_departures, 0);
  EXPECT_EQ(result.run.metrics.fallback_steps, 0);
  EXPECT_LE(result.run.metrics.v_max_mps, kLimit + 0.1);
  EXPECT_EQ(result.run.records.front().lane_id, "a_0");
  // Every step's pose went to SUMO; SUMO was closed once; the sublane model was on.
  EXPECT_EQ(sumo.moves, static_cast<int>(result.run.records.size()));
  EXPECT_EQ(sumo.closes, 1);
  EXPECT_NE(std::find(sumo.start_args.begin(), sumo.start_args.end(), "--lateral-resolution"), sumo.start_args.end());
  // The ego followed the plant: SUMO's ego is where the last record's pose put it.
  EXPECT_NEAR(sumo.vehicles.at("ego").front.y, 0.0, 0.5);
  EXPECT_EQ(result.background_vehicles, 1);
  EXPECT_DOUBLE_EQ(result.background_max_speed, 3.0);
  EXPECT_EQ(result.sumo_steps, sumo.steps);
  expect_outputs(result);
  EXPECT_EQ(metrics().at("completed"), true);
  EXPECT_EQ(metrics().at("terminal"), "none");
  EXPECT_FALSE(metrics().contains("message"));
}

TEST_F(CoSimTest, EndsWhenSumoRemovesTheEgo) {
  FakeSumo sumo = straight_network();
  RunSettings settings;
  settings.faults.remove_ego_at_s = 3.0;
  const CoSimResult result = run_scenario(straight_scenario(out_), settings, sumo);
  EXPECT_EQ(result.outcome, RunOutcome::ego_removed);
  EXPECT_EQ(result.message.rfind("SUMO removed the ego at t = 3.", 0), 0u) << result.message;
  // Steps from t = 0 up to the one at which the ego went (inserted at t = 0.05 s).
  EXPECT_NEAR(result.run.records.back().t, 2.95, 0.06);
  EXPECT_EQ(sumo.closes, 1);
  expect_outputs(result);
  EXPECT_EQ(metrics().at("completed"), false);
  EXPECT_EQ(metrics().at("outcome"), "ego_removed");
}

TEST_F(CoSimTest, EndsAtACollisionOfTheEgo) {
  FakeSumo sumo = straight_network();
  sumo.colliding_at[41] = {"ego", "parked"};
  const CoSimResult result = run_scenario(straight_scenario(out_), RunSettings{}, sumo);
  EXPECT_EQ(result.outcome, RunOutcome::collision);
  EXPECT_EQ(result.collisions, 1);
  EXPECT_EQ(result.run.records.size(), 40u);
  expect_outputs(result);
  EXPECT_EQ(metrics().at("collisions"), 1);
}

// Two other vehicles colliding: counted apart from the ego's, and the run goes on.
TEST_F(CoSimTest, CountsCollisionsElsewhereApartFromTheEgos) {
  FakeSumo sumo = straight_network();
  sumo.colliding_at[41] = {"car_1", "car_2"};
  sumo.colliding_at[42] = {"car_1", "car_2", "car_3", "car_4"};
  const CoSimResult result = run_scenario(straight_scenario(out_), RunSettings{}, sumo);
  EXPECT_EQ(result.outcome, RunOutcome::completed) << result.message;
  EXPECT_EQ(result.collisions, 0);
  EXPECT_EQ(result.other_collisions, 3);
  expect_outputs(result);
  EXPECT_EQ(metrics().at("collisions"), 0);
  EXPECT_EQ(metrics().at("other_collisions"), 3);
  // Physical contact only, and SUMO's SSM device on the ego alone.
  const auto has = [&](const std::string& a, const std::string& b) {
    for (std::size_t i = 0; i + 1 < sumo.start_args.size(); ++i)
      if (sumo.start_args[i] == a && sumo.start_args[i + 1] == b) return true;
    return false;
  };
  EXPECT_TRUE(has("--collision.mingap-factor", "0"));
  EXPECT_TRUE(has("--device.ssm.explicit", "ego"));
}

TEST_F(CoSimTest, SolverFaultsAreDrivenThroughTheFallbackChain) {
  FakeSumo sumo = straight_network();
  RunSettings settings;
  settings.faults.solver_fault = FaultInjection{100, 139, 0};  // 40 failing solves; N = 30
  const CoSimResult result = run_scenario(straight_scenario(out_), settings, sumo);
  EXPECT_EQ(result.outcome, RunOutcome::completed) << result.message;
  const RunMetrics& m = result.run.metrics;
  EXPECT_EQ(m.fallback_steps, 40);
  EXPECT_EQ(m.failsafe_steps, 10);    // beyond N steps of the last accepted plan
  EXPECT_EQ(m.plan_backup_steps, 30);  // within them
  EXPECT_EQ(m.road_departures, 0);
  expect_outputs(result);
  EXPECT_EQ(metrics().at("fallback_steps"), 40);
  EXPECT_EQ(metrics().at("failsafe_steps"), 10);
  EXPECT_EQ(metrics().at("plan_backup_steps"), 30);
}

// SUMO's driver on the ego (advroad run --ego-driver sumo): nothing is moved, no step
// recorded; the run ends with the ego's arrival (the fake's driver takes a vehicle
// handed to it to its arrival in one step) or where the scenario ends it.
TEST_F(CoSimTest, SumoDriverHasTheEgoUntilItArrives) {
  FakeSumo sumo = straight_network();
  RunSettings settings;
  settings.ego_by_sumo = true;
  const CoSimResult result = run_scenario(straight_scenario(out_), settings, sumo);
  EXPECT_EQ(result.outcome, RunOutcome::completed) << result.message;
  EXPECT_TRUE(result.ego_by_sumo);
  EXPECT_TRUE(result.run.records.empty());
  EXPECT_EQ(sumo.moves, 0);
  EXPECT_EQ(sumo.closes, 1);
  expect_outputs(result);
  EXPECT_EQ(metrics().at("completed"), true);
}

TEST_F(CoSimTest, SumoDriverHasTheEgoUntilTheScenariosEnd) {
  FakeSumo sumo = straight_network();
  Scenario sc = straight_scenario(out_);
  sc.end.edge = "a";
  sc.end.pos = 3.0;  // the ego's front bumper is inserted 5 m along a
  RunSettings settings;
  settings.ego_by_sumo = true;
  const CoSimResult result = run_scenario(sc, settings, sumo);
  EXPECT_EQ(result.outcome, RunOutcome::completed) << result.message;
  EXPECT_TRUE(result.run.records.empty());
  EXPECT_EQ(sumo.moves, 0);
  EXPECT_TRUE(sumo.vehicles.count("ego"));  // ended before SUMO's next step
}

TEST_F(CoSimTest, BadInputWritesNothing) {
  FakeSumo sumo = straight_network();
  Scenario sc = straight_scenario(out_);
  sc.end.edge = "nowhere";
  EXPECT_THROW(run_scenario(sc, RunSettings{}, sumo), InputError);
  EXPECT_FALSE(fs::exists(out_));
  EXPECT_EQ(sumo.closes, 1);  // started, then closed on the way out
}

}  // namespace

TEST(SumoErrorLine, KeepsTheFirstErrorWithItsIndentedLines) {
  EXPECT_EQ(advroad::sumo_error_line("Loading net-file from 'x' ... \nError: bad edge\n In file 'f'\n At line 4\nQuitting (on error).\n"),
            "bad edge In file 'f' At line 4");
  EXPECT_EQ(advroad::sumo_error_line("could not connect\n  retrying\n"), "could not connect retrying");
}

TEST(EgoPose, SumoPlacementAndCentrePoseAreInverse) {
  const double length = 4.52;
  // SUMO: front bumper, degrees from north clockwise. Heading east (90 deg) -> yaw 0.
  const Pose2 east = centre_from_sumo({{10.0, 2.0}, 90.0}, length);
  EXPECT_NEAR(east.x, 10.0 - 0.5 * length, 1e-12);
  EXPECT_NEAR(east.y, 2.0, 1e-12);
  EXPECT_NEAR(east.heading, 0.0, 1e-12);
  for (const double heading : {-3.0, -1.0, 0.0, 0.5, 2.0, 3.1}) {
    const Pose2 centre{3.0, -4.0, heading};
    const SumoPlacement p = sumo_from_centre(centre, length);
    EXPECT_GE(p.angle_deg, 0.0);
    EXPECT_LT(p.angle_deg, 360.0);
    const Pose2 back = centre_from_sumo(p, length);
    EXPECT_NEAR(back.x, centre.x, 1e-9);
    EXPECT_NEAR(back.y, centre.y, 1e-9);
    EXPECT_NEAR(std::remainder(back.heading - centre.heading, 2 * M_PI), 0.0, 1e-12);
  }
}
