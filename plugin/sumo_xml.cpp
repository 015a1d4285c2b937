#include "sumo_xml.hpp"

#include <fstream>
#include <sstream>

namespace advroad {

std::optional<std::string> read_sumo_output(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string xml_attribute(const std::string& xml, std::size_t tag, const std::string& name) {
  const std::size_t end = xml.find('>', tag);
  const std::string key = " " + name + "=\"";
  const std::size_t at = xml.find(key, tag);
  if (at == std::string::npos || at > end) return "";
  const std::size_t begin = at + key.size();
  const std::size_t close = xml.find('"', begin);
  return close == std::string::npos ? "" : xml.substr(begin, close - begin);
}

}  // namespace advroad
