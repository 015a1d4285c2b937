// The conventions of cli_common.hpp, shared by advroad and advroad-train.
#include "cli_common.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <system_error>

#include "model/error.hpp"

namespace advroad::cli {

std::array<int, 3> parse_grid(const std::string& text) {
  std::array<int, 3> n{};
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> n[0] >> c1 >> n[1] >> c2 >> n[2]) || c1 != ',' || c2 != ',' || (!in.eof() && in.peek() != EOF))
    throw InputError("--grid '" + text + "' must be ND,NMU,NV (three integers)");
  for (int i = 0; i < 3; ++i)
    if (n[i] < 2) throw InputError("--grid '" + text + "': every axis needs at least 2 points");
  return n;
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) != 0; }

void prepare_output_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(dir.string() + ": output folder cannot be created" + (ec ? ": " + ec.message() : ""));
  const std::filesystem::path probe = dir / ".advroad-write-test";
  if (!std::ofstream(probe)) throw InputError(dir.string() + ": output folder is not writable");
  std::filesystem::remove(probe, ec);
}

int parse_and_run(CLI::App& app, const Action& action, int argc, char** argv, const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "%s: error: %s (see %s --help)\n", program, e.what(), program);
    return kBadInput;
  }
  try {
    return action ? action() : kBadInput;
  } catch (const advroad::InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: failed: %s\n", program, e.what());
    return kFailed;
  }
}

int run_subcommand_program(int argc, char** argv, void (*add_command)(CLI::App&, Action&)) {
  CLI::App app{"advroad"};
  app.require_subcommand(1);
  Action action;
  add_command(app, action);
  if (argc == 2 && std::strcmp(argv[1], "--advroad-describe") == 0) {
    const CLI::App* cmd = app.get_subcommands({}).at(0);
    std::printf("%s\n%s\n", cmd->get_name().c_str(), cmd->get_description().c_str());
    return kOk;
  }
  return parse_and_run(app, action, argc, argv, "advroad");
}

}  // namespace advroad::cli
