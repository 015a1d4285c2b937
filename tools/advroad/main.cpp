// advroad: one command line with git-style subcommands.
//
// `advroad train` is a separate program, advroad-train, installed beside advroad
// (as git runs git-foo): it is the only one that links libtorch, so that running a
// scenario never loads it.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_common.hpp"

namespace {

// advroad-train beside this executable (found through /proc/self/exe, not PATH, so
// that a build tree's advroad runs its own advroad-train).
int exec_train(int argc, char** argv) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const auto train = (ec ? std::filesystem::path(argv[0]) : self).parent_path() / "advroad-train";
  std::vector<char*> args;
  std::string name = "advroad train";
  args.push_back(name.data());
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  ::execv(train.c_str(), args.data());
  if (errno == ENOENT)
    std::fprintf(stderr,
                 "advroad: error: advroad train needs %s, which is built only when libtorch is found "
                 "(Debian: apt-get install libtorch-dev, then rebuild)\n",
                 train.c_str());
  else
    std::fprintf(stderr, "advroad: error: cannot run %s: %s\n", train.c_str(), std::strerror(errno));
  return advroad::cli::kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace advroad::cli;
  if (argc > 1 && std::strcmp(argv[1], "train") == 0) return exec_train(argc, argv);

  CLI::App app{"advroad: provably safe path following (Liniger & Van Gool, RSS 2020) in SUMO traffic"};
  app.require_subcommand(1);
  Action action;
  add_kernel_command(app, action);
  add_plot_command(app, action);
  add_run_command(app, action);
  add_stress_command(app, action);
  add_compare_command(app, action);
  add_check_command(app, action);
  add_schema_command(app, action);
  add_nn_certify_command(app, action);
  // Listed for --help only; the call itself is forwarded above.
  app.add_subcommand("train", "Train the neural-network discriminating kernel with libtorch (runs advroad-train; see advroad train --help)");
  return parse_and_run(app, action, argc, argv, "advroad");
}
