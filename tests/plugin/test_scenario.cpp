// Scenario files: a valid one loads with paths resolved; malformed ones name the
// file and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <regex>

#include "model/data_dir.hpp"
#include "model/error.hpp"
#include "scenario.hpp"

using namespace advroad;
namespace fs = std::filesystem;

namespace {

class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("advroad-scenario-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "x.net.xml") << "<net/>";
    std::ofstream(dir_ / "x.rou.xml") << "<routes/>";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text) {
    const fs::path p = dir_ / "s.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  std::string error_of(const std::string& text) {
    try {
      load_scenario(write(text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

const char* kValid = R"(name: t
sumo:
  net: x.net.xml
  routes: x.rou.xml
ego:
  route: [a, b]
controller:
  terminal: none
  horizon_s: 9
end:
  edge: b
  pos: 20
)";

}  // namespace

TEST_F(ScenarioFiles, ValidFileLoadsWithPathsResolved) {
  const Scenario sc = load_scenario(write(kValid));
  EXPECT_EQ(sc.name, "t");
  EXPECT_EQ(sc.sumo.net, (dir_ / "x.net.xml").string());
  ASSERT_EQ(sc.sumo.routes.size(), 1u);
  EXPECT_EQ(sc.ego.route, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(sc.controller.terminal, "none");
  EXPECT_DOUBLE_EQ(sc.controller.horizon_s, 9);
  EXPECT_EQ(sc.end.edge, "b");
  EXPECT_DOUBLE_EQ(sc.sumo.step_length, 0.05);
  EXPECT_EQ(sc.ego.id, "ego");
}

TEST_F(ScenarioFiles, MalformedFilesNameTheProblem) {
  EXPECT_NE(error_of("name: t\nsumo: [unclosed\n").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(error_of(std::string(kValid) + "egoo: 1\n").find("did you mean 'ego'"), std::string::npos);
  std::string text = kValid;
  EXPECT_NE(error_of(text.replace(text.find("horizon_s: 9"), 12, "horizon_s: soon")).find("horizon_s"), std::string::npos);
  text = kValid;
  EXPECT_NE(error_of(text.replace(text.find("x.net.xml"), 9, "missing.net.xml")).find("sumo.net file not found"), std::string::npos);
  text = kValid;
  EXPECT_NE(error_of(text.replace(text.find("x.rou.xml"), 9, "gone.rou.xml")).find("sumo.routes file not found"), std::string::npos);
  EXPECT_NE(error_of("name: t\nsumo:\n  net: x.net.xml\n").find("ego.route"), std::string::npos);
  EXPECT_NE(error_of("sumo:\n  net: x.net.xml\n").find("'name' is required"), std::string::npos);
  text = kValid;
  EXPECT_NE(error_of(text.replace(text.find("terminal: none"), 14, "terminall: none")).find("did you mean 'terminal'"), std::string::npos);
  EXPECT_NE(error_of(std::string(kValid) + "seed: many\n").find("seed"), std::string::npos);
}

TEST_F(ScenarioFiles, FleetSection) {
  Scenario sc = load_scenario(write(kValid));
  EXPECT_FALSE(sc.fleet.active());
  sc = load_scenario(write(std::string(kValid) + "fleet:\n  type: car\n  share: 0.3\n"));
  EXPECT_TRUE(sc.fleet.active());
  EXPECT_EQ(sc.fleet.type, "car");
  EXPECT_DOUBLE_EQ(sc.fleet.share, 0.3);
  sc = load_scenario(write(std::string(kValid) + "fleet:\n  share: 0\n"));  // the study's baseline
  EXPECT_TRUE(sc.fleet.active());
  for (const char* bad : {"1.5", "-0.1"})
    EXPECT_NE(error_of(std::string(kValid) + "fleet:\n  share: " + bad + "\n").find("fleet.share must be a fraction in [0, 1], not "),
              std::string::npos);
  EXPECT_NE(error_of(std::string(kValid) + "fleet:\n  typ: car\n").find("unknown key 'typ' (did you mean 'type'?)"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kValid) + "fleet: {}\n").find("fleet needs a vType (fleet.type) or a share (fleet.share)"),
            std::string::npos);
}

TEST_F(ScenarioFiles, RoadSection) {
  Scenario sc = load_scenario(write(kValid));
  EXPECT_DOUBLE_EQ(sc.road.e_max_m, 0.5);
  EXPECT_DOUBLE_EQ(sc.road.junction_e_max_m, 1.5);
  sc = load_scenario(write(std::string(kValid) + "road:\n  junction_e_max_m: 0\n"));
  EXPECT_DOUBLE_EQ(sc.road.junction_e_max_m, 0.0);
  for (const char* key : {"e_max_m", "junction_e_max_m"}) {
    const std::string prefix = std::string(kValid) + "road:\n  " + key + ": ";
    EXPECT_NE(error_of(prefix + "-1\n").find(std::string("road.") + key + " must be a number of metres >= 0"),
              std::string::npos) << key;
    EXPECT_NE(error_of(prefix + "wide\n").find(key), std::string::npos) << key;
    EXPECT_NE(error_of(prefix + ".inf\n").find(std::string("key '") + key + "' must be finite"), std::string::npos) << key;
  }
}

TEST_F(ScenarioFiles, TrafficSection) {
  using LeaderDecel = Scenario::Traffic::LeaderDecel;
  Scenario sc = load_scenario(write(kValid));
  EXPECT_EQ(sc.traffic.leader_decel, LeaderDecel::emergency);
  EXPECT_DOUBLE_EQ(sc.traffic.comfort_decel, 3.0);
  EXPECT_DOUBLE_EQ(sc.traffic.standstill_gap_m, 3.0);
  EXPECT_DOUBLE_EQ(sc.traffic.yield_gap_s, 5.0);
  sc = load_scenario(write(std::string(kValid) + "traffic:\n  leader_decel: decel\n  standstill_gap_m: 2\n  yield_gap_s: 4.5\n"));
  EXPECT_EQ(sc.traffic.leader_decel, LeaderDecel::decel);
  EXPECT_DOUBLE_EQ(sc.traffic.standstill_gap_m, 2.0);
  EXPECT_DOUBLE_EQ(sc.traffic.yield_gap_s, 4.5);
  sc = load_scenario(write(std::string(kValid) + "traffic:\n  leader_decel: 6.5\n"));
  EXPECT_EQ(sc.traffic.leader_decel, LeaderDecel::fixed);
  EXPECT_DOUBLE_EQ(sc.traffic.leader_decel_mps2, 6.5);

  EXPECT_NE(error_of(std::string(kValid) + "traffic:\n  leader_decel: hard\n").find("traffic.leader_decel must be"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kValid) + "traffic:\n  leader_decel: -2\n").find("traffic.leader_decel must be"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kValid) + "traffic:\n  comfort_decel: 0\n").find("traffic.comfort_decel"), std::string::npos);
  EXPECT_NE(error_of(std::string(kValid) + "traffic:\n  standstill_gap_m: -1\n").find("traffic.standstill_gap_m"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kValid) + "traffic:\n  yield_gap_s: -1\n").find("traffic.yield_gap_s must be a time gap >= 0"),
            std::string::npos);
  for (const char* bad : {".nan", ".inf"})  // the number reader refuses them
    EXPECT_NE(error_of(std::string(kValid) + "traffic:\n  yield_gap_s: " + bad + "\n").find("traffic: key 'yield_gap_s' must be finite"),
              std::string::npos) << bad;
  EXPECT_NE(error_of(std::string(kValid) + "traffic:\n  yield_gap: 3\n").find("did you mean 'yield_gap_s'"), std::string::npos);
  EXPECT_NE(error_of(std::string(kValid) + "traffic:\n  leader_decell: 3\n").find("did you mean 'leader_decel'"),
            std::string::npos);
}

// A scenario in the data folder (bundled, or installed where users may not write)
// writes its outputs.dir under the current folder; any other beside itself.
TEST_F(ScenarioFiles, OutputsDirOfADataFolderScenarioIsUnderTheCurrentFolder) {
  fs::create_directories(dir_ / "data" / "scenarios");
  fs::copy(data_dir() / "config", dir_ / "data" / "config", fs::copy_options::recursive);  // the defaults
  fs::copy_file(dir_ / "x.net.xml", dir_ / "data" / "x.net.xml");
  fs::copy_file(dir_ / "x.rou.xml", dir_ / "data" / "x.rou.xml");
  const std::string text = std::string(kValid) + "outputs:\n  dir: ../out/t\n";
  const std::string replaced = std::regex_replace(text, std::regex("x\\.(net|rou)\\.xml"), "../x.$1.xml");
  const fs::path in_data = dir_ / "data" / "scenarios" / "s.yaml";
  std::ofstream(in_data) << replaced;
  fs::create_directories(dir_ / "elsewhere" / "scenarios");
  fs::copy_file(in_data, dir_ / "elsewhere" / "scenarios" / "s.yaml");
  fs::copy_file(dir_ / "x.net.xml", dir_ / "elsewhere" / "x.net.xml");
  fs::copy_file(dir_ / "x.rou.xml", dir_ / "elsewhere" / "x.rou.xml");

  const char* before = std::getenv("ADVROAD_DATA_DIR");
  const std::string saved = before ? before : "";
  ::setenv("ADVROAD_DATA_DIR", (dir_ / "data").c_str(), 1);
  const fs::path cwd = fs::current_path();
  const Scenario installed = load_scenario(in_data.string());
  const Scenario own = load_scenario((dir_ / "elsewhere" / "scenarios" / "s.yaml").string());
  if (before) ::setenv("ADVROAD_DATA_DIR", saved.c_str(), 1); else ::unsetenv("ADVROAD_DATA_DIR");

  EXPECT_EQ(installed.outputs.dir, (cwd / "out" / "t").string());
  EXPECT_EQ(own.outputs.dir, (dir_ / "elsewhere" / "out" / "t").lexically_normal().string());
}
