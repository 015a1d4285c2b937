// The program of one subcommand, advroad-<name> (see main.cpp): it registers that one
// subcommand on an app named advroad and parses the arguments advroad was given
// (argv[1] is the subcommand's name), so its --help, errors and exit codes are those of
// `advroad <name>`. ADVROAD_ADD_COMMAND is the subcommand's add_<name>_command.
//
// `advroad-<name> --advroad-describe` prints the subcommand's one-line description: the
// build collects them into advroad's own --help (describe_subcommands.cmake).
#include <cstdio>
#include <cstring>

#include "cli_common.hpp"

namespace advroad::cli {
// Declared here only, so that a new subcommand needs no line in cli_common.hpp.
void ADVROAD_ADD_COMMAND(CLI::App& app, Action& action);
}  // namespace advroad::cli

int main(int argc, char** argv) {
  using namespace advroad::cli;
  CLI::App app{"advroad"};
  app.require_subcommand(1);
  Action action;
  ADVROAD_ADD_COMMAND(app, action);
  if (argc == 2 && std::strcmp(argv[1], "--advroad-describe") == 0) {
    const CLI::App* cmd = app.get_subcommands({}).at(0);
    std::printf("%s\n%s\n", cmd->get_name().c_str(), cmd->get_description().c_str());
    return kOk;
  }
  return parse_and_run(app, action, argc, argv, "advroad");
}
