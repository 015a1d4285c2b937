#pragma once
// What made an output file: stress.json and falsify.json carry a "provenance" object
// with what tools/figures' run.json records of a run it starts (the command line and
// the source tree), and the configuration files the command read, so that a table in
// a page can be traced to the program and the inputs that wrote it:
//
//   "provenance": {"command": ["advroad", "stress", "--roads", "20", ...],
//                  "cwd": "/home/me/advroad", "source": "df5ef3d",
//                  "config_files": {"mpc": "/.../config/mpc.yaml", "vehicle": ..., "plant": ...}}
//
// A file that `advroad merge` wrote records the merge's command line and folder and
// the revision the shards were built from (merge refuses shards of different
// revisions, shard.hpp): the shards' results are what it puts together.
#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace advroad::cli {

// The revision of the source tree this program was built from: `git describe
// --always`, with "-dirty" when files other than the docs and their generators
// differed from it (tools/docblock.py's source_tree(), asked by the build:
// source_revision.cmake); "unknown (not a git checkout)" for a tree without git.
const char* source_revision();

// The command line this process was started with (argv), as the kernel holds it.
std::vector<std::string> own_command_line();

// The configuration files a command read: role ("mpc", "vehicle", "plant",
// "network", as in falsify's case files) and path, made absolute.
using ConfigFiles = std::vector<std::pair<std::string, std::string>>;

struct Provenance {
  std::vector<std::string> command;
  std::string cwd;
  std::string source;
  ConfigFiles config_files;
};

// This process's: its command line and folder, source_revision() and `files`.
Provenance own_provenance(ConfigFiles files);

nlohmann::json to_json(const Provenance& p);

}  // namespace advroad::cli
