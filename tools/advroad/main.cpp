// advroad: one command line with git-style subcommands.
#include <unistd.h>

#include <cstdio>
#include <exception>

#include "cli_common.hpp"
#include "model/error.hpp"

namespace advroad::cli {
bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) != 0; }
}  // namespace advroad::cli

int main(int argc, char** argv) {
  using namespace advroad::cli;
  CLI::App app{"advroad: provably safe path following (Liniger & Van Gool, RSS 2020) in SUMO traffic"};
  app.require_subcommand(1);
  Action action;
  add_kernel_command(app, action);
  add_plot_command(app, action);
  add_run_command(app, action);
  add_stress_command(app, action);
#ifdef ADVROAD_HAVE_LEARN
  add_train_command(app, action);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "advroad: error: %s (see advroad --help)\n", e.what());
    return kBadInput;
  }
  try {
    return action ? action() : kBadInput;
  } catch (const advroad::InputError& e) {
    std::fprintf(stderr, "advroad: error: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "advroad: failed: %s\n", e.what());
    return kFailed;
  }
}
