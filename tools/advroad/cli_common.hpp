#pragma once
// Shared conventions of the advroad subcommands: exit codes and error reporting.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace advroad::cli {

// Exit codes every subcommand follows.
enum Exit : int {
  kOk = 0,        // the job finished (a run reached its end)
  kFailed = 1,    // the job ran but failed (a departure, a collision, a regression)
  kBadInput = 2,  // bad input: a file, key or value was wrong; nothing was run
};

// A subcommand registers its options on the app and the action to run.
using Action = std::function<int()>;

void add_kernel_command(CLI::App& app, Action& action);
void add_plot_command(CLI::App& app, Action& action);
void add_run_command(CLI::App& app, Action& action);
void add_stress_command(CLI::App& app, Action& action);
void add_train_command(CLI::App& app, Action& action);  // only with libtorch (ADVROAD_HAVE_LEARN)

// Whether stderr is a terminal (live progress lines) or a log (plain lines).
bool stderr_is_terminal();

}  // namespace advroad::cli
