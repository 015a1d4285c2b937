// advroad compare (issue #6). Being written.
#include "cli_common.hpp"
#include "model/error.hpp"

namespace advroad::cli {

void add_compare_command(CLI::App& app, Action& action) {
  CLI::App* cmd = app.add_subcommand("compare", "(not yet available)");
  cmd->callback([&action] { action = [] () -> int { throw InputError("advroad compare is not available yet"); }; });
}

}  // namespace advroad::cli
