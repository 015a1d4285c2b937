// advroad check (issue #6). Being written.
#include "cli_common.hpp"
#include "model/error.hpp"

namespace advroad::cli {

void add_check_command(CLI::App& app, Action& action) {
  CLI::App* cmd = app.add_subcommand("check", "(not yet available)");
  cmd->callback([&action] { action = [] () -> int { throw InputError("advroad check is not available yet"); }; });
}

}  // namespace advroad::cli
