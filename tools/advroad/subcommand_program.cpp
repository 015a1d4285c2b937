#include "subcommand_program.hpp"

#include <system_error>

#ifndef ADVROAD_LIBEXEC_FROM_BIN
#define ADVROAD_LIBEXEC_FROM_BIN "../libexec/advroad"
#endif

namespace advroad::cli {

std::filesystem::path subcommand_program(const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path dir = ec ? fs::path(".") : self.parent_path();
  const std::string file = "advroad-" + name;
  const fs::path installed = (dir / ADVROAD_LIBEXEC_FROM_BIN / file).lexically_normal();
  if (fs::exists(installed, ec)) return installed;
  return dir / file;
}

}  // namespace advroad::cli
