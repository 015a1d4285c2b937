// The fleet (scenario key `fleet`) with the fake SUMO on a straight road: which
// vehicles are taken over (by vType, by share), each driven to its route's end and
// handed back, its outputs (fleet.csv, fleet/<id>.csv, metrics.json's fleet keys),
// the same logs with one thread and with two, and the bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cosim.hpp"
#include "fake_sumo.hpp"
#include "fleet.hpp"
#include "model/error.hpp"
#include "model/vehicle.hpp"
#include "sim/step_record.hpp"

using namespace advroad;
using advroad::testing::FakeSumo;
namespace fs = std::filesystem;

namespace {

constexpr double kFleetSpeedLimit = 10.0;  // [m/s]

// Edges a (60 m) and b (80 m) along x; vType `car` of the vehicle file's size, `van`
// of another; the fleet candidates `f1` and `f2` on b at 8 m/s, of vType `car`.
FakeSumo fleet_network() {
  FakeSumo sumo;
  sumo.add_lane("a", 0, {{0, 0}, {30, 0}, {60, 0}}, kFleetSpeedLimit);
  sumo.add_lane("b", 0, {{60, 0}, {100, 0}, {140, 0}}, kFleetSpeedLimit);
  sumo.link("a_0", "b_0");
  const VehicleParams car = load_vehicle(default_vehicle_file());
  sumo.types["car"] = {car.length, car.width, "passenger"};
  sumo.types["van"] = {6.0, 2.2, "passenger"};
  for (const auto& [id, pos] : {std::pair<std::string, double>{"f1", 40.0}, {"f2", 12.0}}) {
    sumo.place(id, "b_0", pos, 8.0);
    sumo.vehicle_types[id] = "car";
    sumo.vehicle_routes[id] = {"b"};
  }
  return sumo;
}

Scenario fleet_scenario(const fs::path& out) {
  Scenario sc;
  sc.file = "fleet.yaml";
  sc.name = "fleet";
  sc.sumo.net = "straight.net.xml";
  sc.ego.route = {"a", "b"};
  sc.ego.vehicle_file = default_vehicle_file();
  sc.controller.terminal = "none";
  sc.controller.horizon_s = 1.5;
  sc.end.edge = "b";  // the ego ends behind the fleet's vehicles, after they have reached their end
  sc.end.pos = 20.0;
  sc.end.time_limit_s = 30.0;
  sc.fleet.type = "car";
  sc.fleet.enabled = true;
  sc.outputs.dir = out.string();
  return sc;
}

// A log's text without its solve-time columns (the only ones the load may change).
std::string without_solve_time(const fs::path& file) {
  std::ifstream in(file);
  std::string line, out;
  std::vector<bool> timing;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream split(line);
    for (std::string f; std::getline(split, f, ',');) fields.push_back(f);
    if (timing.empty())
      for (const std::string& name : fields) timing.push_back(name == "solve_time_s" || name == "solve_cpu_s");
    for (std::size_t i = 0; i < fields.size(); ++i)
      if (i >= timing.size() || !timing[i]) out += fields[i] + ",";
    out += "\n";
  }
  return out;
}

class FleetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("advroad-fleet-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(base_);
    fs::create_directories(base_);
  }
  void TearDown() override { fs::remove_all(base_); }
  fs::path base_;
};

TEST(FleetHash, IsAFractionThatDependsOnIdAndSeed) {
  EXPECT_EQ(fleet_hash("veh.3", 42), fleet_hash("veh.3", 42));
  EXPECT_NE(fleet_hash("veh.3", 42), fleet_hash("veh.3", 43));
  EXPECT_NE(fleet_hash("veh.3", 42), fleet_hash("veh.4", 42));
  int below = 0;
  for (int i = 0; i < 1000; ++i) {
    const double h = fleet_hash("flow." + std::to_string(i), 7);
    EXPECT_GE(h, 0.0);
    EXPECT_LT(h, 1.0);
    below += h < 0.3 ? 1 : 0;
  }
  EXPECT_NEAR(below, 300, 50);  // a share of 0.3 takes about 30 % of the vehicles
}

TEST_F(FleetTest, DrivesTheVehiclesOfItsTypeToTheirRouteEnd) {
  FakeSumo sumo = fleet_network();
  const fs::path out = base_ / "run";
  const CoSimResult result = run_scenario(fleet_scenario(out), RunSettings{}, sumo);
  EXPECT_EQ(result.outcome, RunOutcome::completed) << result.message;
  ASSERT_TRUE(result.fleet);
  ASSERT_EQ(result.fleet->rows.size(), 2u);
  const VehicleParams car = load_vehicle(default_vehicle_file());
  for (const FleetRow& row : result.fleet->rows) {
    SCOPED_TRACE(row.id);
    EXPECT_EQ(row.end, "route-end");
    EXPECT_EQ(row.collisions, 0);
    EXPECT_EQ(row.metrics.road_departures, 0);
    EXPECT_EQ(row.metrics.fallback_steps, 0);
    EXPECT_LE(row.metrics.v_max_mps, kFleetSpeedLimit + 0.1);
    // Driven from where it stood to its route's end less the car's length and 2 m.
    const std::vector<StepRecord>& log = result.fleet_logs.at(row.id);
    ASSERT_FALSE(log.empty());
    EXPECT_GT(log.back().s, 80.0 - car.length - 2.0 - 1.0);
    EXPECT_TRUE(row.arrive_s);  // the fake's driver takes it off at once
    EXPECT_FALSE(sumo.vehicles.count(row.id));
  }
  // f2 started behind f1 and kept behind it: it saw f1 as its leader.
  EXPECT_TRUE(result.fleet->rows[0].tally.min_gap_m || result.fleet->rows[1].tally.min_gap_m);
  EXPECT_TRUE(fs::exists(out / "fleet.csv"));
  EXPECT_TRUE(fs::exists(out / "fleet" / "f1.csv"));
  EXPECT_EQ(read_log_csv((out / "fleet" / "f2.csv").string()).size(), result.fleet_logs.at("f2").size());
  const nlohmann::json metrics = nlohmann::json::parse(std::ifstream(out / "metrics.json"));
  EXPECT_EQ(metrics.at("fleet_vehicles"), 2);
  EXPECT_EQ(metrics.at("fleet_collisions"), 0);
  EXPECT_EQ(metrics.at("fleet_road_departures"), 0);
  std::ifstream csv(out / "fleet.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("id,depart_s,arrive_s,end,distance_m,", 0), 0u) << header;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 2);
}

TEST_F(FleetTest, OneThreadAndTwoGiveTheSameLogs) {
  std::map<int, fs::path> outs;
  for (const int threads : {1, 2}) {
    FakeSumo sumo = fleet_network();
    outs[threads] = base_ / ("threads-" + std::to_string(threads));
    RunSettings settings;
    settings.threads = threads;
    const CoSimResult result = run_scenario(fleet_scenario(outs[threads]), settings, sumo);
    ASSERT_EQ(result.outcome, RunOutcome::completed) << result.message;
    EXPECT_EQ(result.fleet->threads, threads);
  }
  for (const std::string log : {"log.csv", "fleet/f1.csv", "fleet/f2.csv"}) {
    SCOPED_TRACE(log);
    const std::string one = without_solve_time(outs[1] / log);
    EXPECT_GT(one.size(), 1000u);
    EXPECT_EQ(one, without_solve_time(outs[2] / log));
  }
}

TEST_F(FleetTest, AShareTakesPassengerVehiclesOfTheCarsSize) {
  FakeSumo sumo = fleet_network();
  sumo.types["lorry"] = {12.0, 2.5, "truck"};
  sumo.place("t1", "a_0", 55.0, 0.0);  // ahead of the ego: it stops behind it
  sumo.vehicle_types["t1"] = "lorry";
  Scenario sc = fleet_scenario(base_ / "run");
  sc.fleet.type.clear();
  sc.fleet.share = 1.0;
  sc.end.edge = "a";  // before the lorry
  sc.end.pos = 20.0;
  const CoSimResult result = run_scenario(sc, RunSettings{}, sumo);
  ASSERT_TRUE(result.fleet);
  ASSERT_EQ(result.fleet->rows.size(), 2u);  // f1, f2; not the lorry
  EXPECT_EQ(result.fleet->rows[0].id, "f1");
  EXPECT_EQ(result.fleet->rows[1].id, "f2");
}

TEST_F(FleetTest, BadInputIsOneLineNamingTheKey) {
  const auto message = [&](const Scenario& sc, FakeSumo& sumo) -> std::string {
    try {
      run_scenario(sc, RunSettings{}, sumo);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  {
    FakeSumo sumo = fleet_network();
    Scenario sc = fleet_scenario(base_ / "unknown");
    sc.fleet.type = "cart";
    EXPECT_EQ(message(sc, sumo), "fleet.yaml: fleet.type 'cart' is not a vType of the scenario's SUMO files (did you mean 'car'?)");
    EXPECT_FALSE(fs::exists(base_ / "unknown"));
  }
  {
    FakeSumo sumo = fleet_network();
    Scenario sc = fleet_scenario(base_ / "size");
    sc.fleet.type = "van";
    EXPECT_NE(message(sc, sumo).find("fleet.yaml: fleet.type 'van' is 6.000 m long and 2.200 m wide, the car of "), std::string::npos)
        << message(sc, sumo);
  }
  {
    FakeSumo sumo = fleet_network();
    sumo.vehicle_types["f1"] = "van";
    Scenario sc = fleet_scenario(base_ / "share");
    sc.fleet.type.clear();
    sc.fleet.share = 1.0;
    EXPECT_NE(message(sc, sumo).find("fleet.yaml: fleet.share: vehicle 'f1' of vType 'van' is 6.000 m long"), std::string::npos);
    EXPECT_FALSE(fs::exists(base_ / "share"));
  }
}

}  // namespace
