// advroad: one command line with git-style subcommands.
//
// This program only dispatches: `advroad <name> ...` execs the subcommand's own program,
// advroad-<name> (subcommand_main.cpp; installed in libexec/advroad, as git runs
// git-<name>), with the same arguments. Each of those links only what its subcommand
// uses, so `advroad --help` and `advroad kernel` start without loading SUMO, Ipopt or
// OpenCV (their ~250 shared libraries took most of a quarter second to relocate).
// The list below (name and description of each) is written by the build from the
// programs themselves (describe_subcommands.cmake).
//
// `advroad train` is advroad-train, built only when libtorch was found: it is the only
// program that links libtorch.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "subcommand_program.hpp"

namespace {

struct Subcommand {
  const char* name;
  const char* description;
};

constexpr Subcommand kSubcommands[] = {
#include "subcommands.inc"
};

constexpr Subcommand kTrain{"train",
                            "Train the neural-network discriminating kernel with libtorch (runs advroad-train; see advroad train --help)"};

// Replaces this process with the subcommand's program; returns only when that fails.
// advroad-train takes the arguments after `train` (its app is the subcommand's), the
// others the whole command line.
int exec_subcommand(const std::string& name, int argc, char** argv) {
  const auto program = advroad::cli::subcommand_program(name);
  const bool train = name == kTrain.name;
  std::string train_name = "advroad train";
  std::vector<char*> args;
  if (train) args.push_back(train_name.data());
  for (int i = train ? 2 : 0; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  ::execv(program.c_str(), args.data());
  if (train && errno == ENOENT)
    std::fprintf(stderr,
                 "advroad: error: advroad train needs %s, which is built only when libtorch is found "
                 "(Debian: apt-get install libtorch-dev, then rebuild)\n",
                 program.c_str());
  else
    std::fprintf(stderr, "advroad: error: cannot run %s: %s\n", program.c_str(), std::strerror(errno));
  return train ? advroad::cli::kBadInput : advroad::cli::kFailed;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace advroad::cli;
  if (argc > 1) {
    if (std::strcmp(argv[1], kTrain.name) == 0) return exec_subcommand(kTrain.name, argc, argv);
    for (const Subcommand& s : kSubcommands)
      if (std::strcmp(argv[1], s.name) == 0) return exec_subcommand(s.name, argc, argv);
  }
  // No subcommand, an unknown one, or --help: CLI11 says which, as each program would.
  CLI::App app{"advroad: provably safe path following (Liniger & Van Gool, RSS 2020) in SUMO traffic"};
  app.require_subcommand(1);
  for (const Subcommand& s : kSubcommands) app.add_subcommand(s.name, s.description);
  app.add_subcommand(kTrain.name, kTrain.description);
  return parse_and_run(app, Action{}, argc, argv, "advroad");
}
