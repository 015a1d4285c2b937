#pragma once
// Where the program of a subcommand is: `advroad <name>` runs advroad-<name> (git's
// git-<name> pattern), so that each subcommand loads only the libraries it links.
#include <filesystem>
#include <string>

namespace advroad::cli {

// advroad-<name>, found from the running program (/proc/self/exe, not PATH, so that a
// build tree's advroad runs its own programs): in ../libexec/advroad from an installed
// bin/advroad, else beside the running program (the build tree, where all of them are
// in one folder, and one installed subcommand's program running another).
std::filesystem::path subcommand_program(const std::string& name);

}  // namespace advroad::cli
