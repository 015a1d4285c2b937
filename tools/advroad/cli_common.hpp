#pragma once
// Shared conventions of the advroad subcommands: exit codes and error reporting.
#include <CLI/CLI.hpp>

#include <array>
#include <filesystem>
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

// Each subcommand's cmd_<name>.cpp defines add_<name>_command(app, action), declared
// where it is called (subcommand_main.cpp).

// advroad-train (links libtorch): its options go on the program's own app.
void configure_train_command(CLI::App& app, Action& action);

// Parses argv and runs the chosen action, mapping errors to the exit codes above:
// a parse error or InputError -> kBadInput, any other exception -> kFailed.
int parse_and_run(CLI::App& app, const Action& action, int argc, char** argv, const char* program);

// main() of a subcommand's program advroad-<name>: registers that one subcommand
// (add_command) on an app named advroad and parses the arguments advroad was given
// (argv[1] is the subcommand's name), so its --help, errors and exit codes are those
// of `advroad <name>`. `advroad-<name> --advroad-describe` prints the subcommand's
// name and one-line description: the build collects them into advroad's own --help
// (describe_subcommands.cmake).
int run_subcommand_program(int argc, char** argv, void (*add_command)(CLI::App&, Action&));

// An output folder: created with its parents and probed for writing, so that a long
// job does not fail at its end; InputError naming the folder when it cannot be.
// Call it once every input is known to be good (bad input leaves nothing behind).
void prepare_output_folder(const std::filesystem::path& dir);

// --grid ND,NMU,NV: three integers, each at least 2; InputError naming the text.
std::array<int, 3> parse_grid(const std::string& text);

// Whether stderr is a terminal (live progress lines) or a log (plain lines).
bool stderr_is_terminal();

}  // namespace advroad::cli
