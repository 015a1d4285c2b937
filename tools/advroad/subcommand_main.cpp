// The program of one subcommand, advroad-<name> (see main.cpp): main() hands the
// subcommand's add_<name>_command (ADVROAD_ADD_COMMAND) to run_subcommand_program
// (subcommand_program.cpp), which registers it on an app named advroad and parses the
// arguments advroad was given.
//
// Compiled once per subcommand, so it includes no CLI11: the types are only declared.
#include <functional>

namespace CLI {
class App;
}  // namespace CLI

namespace advroad::cli {
// Declared here only, so that a new subcommand needs no line in cli_common.hpp.
void ADVROAD_ADD_COMMAND(CLI::App& app, std::function<int()>& action);
int run_subcommand_program(int argc, char** argv, void (*add_command)(CLI::App&, std::function<int()>&));
}  // namespace advroad::cli

int main(int argc, char** argv) { return advroad::cli::run_subcommand_program(argc, argv, &advroad::cli::ADVROAD_ADD_COMMAND); }
