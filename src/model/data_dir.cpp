#include "model/data_dir.hpp"

#include <cstdlib>
#include <system_error>

// Set by src/model/CMakeLists.txt: the trees of this build, and where the data folder
// is relative to an installed program's folder.
#ifndef ADVROAD_SOURCE_TREE
#define ADVROAD_SOURCE_TREE "."
#endif
#ifndef ADVROAD_BUILD_TREE
#define ADVROAD_BUILD_TREE "."
#endif
#ifndef ADVROAD_DATA_FROM_BIN
#define ADVROAD_DATA_FROM_BIN "../share/advroad"
#endif
#ifndef ADVROAD_DATA_FROM_LIBEXEC
#define ADVROAD_DATA_FROM_LIBEXEC "../../share/advroad"
#endif

namespace advroad {

namespace fs = std::filesystem;

namespace {

fs::path installed_data_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  for (const char* relative : {ADVROAD_DATA_FROM_BIN, ADVROAD_DATA_FROM_LIBEXEC}) {
    const fs::path dir = (self.parent_path() / relative).lexically_normal();
    if (fs::is_directory(dir / "config", ec)) return dir;
  }
  return {};
}

// Whether `path` (absolute, normal) lies under `dir` (absolute, normal); the rest in `rest`.
bool under(const fs::path& path, const fs::path& dir, fs::path& rest) {
  const fs::path relative = path.lexically_relative(dir);
  if (relative.empty() || *relative.begin() == "..") return false;
  rest = relative;
  return true;
}

}  // namespace

fs::path data_dir() {
  if (const char* dir = std::getenv("ADVROAD_DATA_DIR"); dir && *dir) return dir;
  // Looked up once: the answer cannot change while the program runs.
  static const fs::path installed = installed_data_dir();
  if (!installed.empty()) return installed;
  return ADVROAD_SOURCE_TREE;
}

std::string default_data_file(const std::string& relative) { return (data_dir() / relative).string(); }

std::string locate_generated_file(const std::string& path) {
  std::error_code ec;
  if (path.empty() || fs::exists(path, ec)) return path;
  const fs::path absolute = fs::absolute(path, ec).lexically_normal();
  fs::path rest;
  if (ec || !under(absolute, fs::path(ADVROAD_SOURCE_TREE).lexically_normal(), rest)) return path;
  const fs::path generated = fs::path(ADVROAD_BUILD_TREE) / rest;
  return fs::exists(generated, ec) ? generated.string() : path;
}

}  // namespace advroad
