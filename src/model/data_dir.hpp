#pragma once
// Where the data files are: config/ (the default parameter files), models/,
// scenarios/ and sumo_nets/, laid out as in the source tree.
#include <filesystem>
#include <string>

namespace advroad {

// The data folder, the first of:
//   1. $ADVROAD_DATA_DIR, when set and not empty;
//   2. an installed tree, <prefix>/share/advroad, found from the running program
//      (/proc/self/exe) in <prefix>/bin or <prefix>/libexec/advroad, when it has config/;
//   3. the source tree the program was built from (programs run from the build tree:
//      the tests, tools/demo).
std::filesystem::path data_dir();

// data_dir() / relative, e.g. default_data_file("config/vehicle.yaml").
std::string default_data_file(const std::string& relative);

// The files the build generates (the SUMO networks, sumo_nets/*.net.xml) are written
// to the build tree only, at the place the source tree would have them; the source
// tree's scenarios name them relative to themselves (../sumo_nets/city.net.xml). A
// path under the source tree that does not exist there is therefore its build-tree
// counterpart when that exists; any other path is returned unchanged.
std::string locate_generated_file(const std::string& path);

}  // namespace advroad
