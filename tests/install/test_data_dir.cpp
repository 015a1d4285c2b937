// The data folder's lookup and the build tree's generated files (src/model/data_dir.hpp).
#include "model/data_dir.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace {

// Sets ADVROAD_DATA_DIR for one test, restoring it after.
class DataDirEnv {
 public:
  explicit DataDirEnv(const char* value) {
    if (const char* old = std::getenv("ADVROAD_DATA_DIR")) old_ = old, had_ = true;
    if (value) ::setenv("ADVROAD_DATA_DIR", value, 1);
    else ::unsetenv("ADVROAD_DATA_DIR");
  }
  ~DataDirEnv() {
    if (had_) ::setenv("ADVROAD_DATA_DIR", old_.c_str(), 1);
    else ::unsetenv("ADVROAD_DATA_DIR");
  }

 private:
  std::string old_;
  bool had_ = false;
};

}  // namespace

TEST(DataDir, FromTheBuildTreeIsTheSourceTree) {
  DataDirEnv env(nullptr);
  EXPECT_EQ(advroad::data_dir(), fs::path(ADVROAD_TEST_SOURCE_TREE));
  EXPECT_EQ(advroad::default_data_file("config/vehicle.yaml"), ADVROAD_TEST_SOURCE_TREE "/config/vehicle.yaml");
  EXPECT_TRUE(fs::exists(advroad::default_data_file("config/mpc.yaml")));
}

TEST(DataDir, EnvironmentOverrides) {
  DataDirEnv env("/opt/elsewhere/share/advroad");
  EXPECT_EQ(advroad::data_dir(), fs::path("/opt/elsewhere/share/advroad"));
  EXPECT_EQ(advroad::default_data_file("config/plant.yaml"), "/opt/elsewhere/share/advroad/config/plant.yaml");
}

TEST(DataDir, EmptyEnvironmentIsUnset) {
  DataDirEnv env("");
  EXPECT_EQ(advroad::data_dir(), fs::path(ADVROAD_TEST_SOURCE_TREE));
}

TEST(GeneratedFile, MissingInTheSourceTreeIsTheBuildTreesFile) {
  const std::string in_source = ADVROAD_TEST_SOURCE_TREE "/sumo_nets/city.net.xml";
  // CMake warns about such a net, an older build's; it shadows the build tree's.
  if (fs::exists(in_source)) GTEST_SKIP() << in_source << " is left from an older build: delete it";
  const std::string built = ADVROAD_TEST_BUILD_TREE "/sumo_nets/city.net.xml";
  ASSERT_TRUE(fs::exists(built));
  EXPECT_EQ(advroad::locate_generated_file(in_source), built);
  // Named the way the scenarios name it, relative to scenarios/.
  EXPECT_EQ(advroad::locate_generated_file(ADVROAD_TEST_SOURCE_TREE "/scenarios/../sumo_nets/city.net.xml"), built);
}

TEST(GeneratedFile, OtherPathsAreUnchanged) {
  const std::string routes = ADVROAD_TEST_SOURCE_TREE "/sumo_nets/city.rou.xml";  // exists in the source tree
  EXPECT_EQ(advroad::locate_generated_file(routes), routes);
  const std::string missing = ADVROAD_TEST_SOURCE_TREE "/sumo_nets/no-such.net.xml";  // in neither tree
  EXPECT_EQ(advroad::locate_generated_file(missing), missing);
  EXPECT_EQ(advroad::locate_generated_file("/nonexistent/city.net.xml"), "/nonexistent/city.net.xml");
  EXPECT_EQ(advroad::locate_generated_file(""), "");
}
