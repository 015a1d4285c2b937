#include "provenance.hpp"

#include <filesystem>
#include <fstream>

namespace advroad::cli {

std::vector<std::string> own_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> args;
  for (std::string arg; std::getline(in, arg, '\0');) args.push_back(arg);
  return args;
}

Provenance own_provenance(ConfigFiles files) {
  for (auto& [role, path] : files)
    if (!path.empty()) path = std::filesystem::absolute(path).lexically_normal().string();
  return {own_command_line(), std::filesystem::current_path().string(), source_revision(), std::move(files)};
}

nlohmann::json to_json(const Provenance& p) {
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [role, path] : p.config_files)
    if (!path.empty()) files[role] = path;
  return {{"command", p.command}, {"cwd", p.cwd}, {"source", p.source}, {"config_files", files}};
}

}  // namespace advroad::cli
