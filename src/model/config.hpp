#pragma once
// Strict YAML reading: every key must be known, every number finite. Errors name
// the file, the key and (when yaml-cpp knows it) the line.
#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

namespace advroad {

// Parses a YAML file; syntax errors become InputError with file and line.
YAML::Node load_yaml_file(const std::string& path);

// Closest candidate by edit distance, for "did you mean" hints.
std::string closest_name(const std::string& key, const std::vector<std::string>& candidates);

// Reads named scalar fields of a map node into the bound variables.
class FieldReader {
 public:
  FieldReader(const YAML::Node& node, std::string origin);

  FieldReader& number(const std::string& key, double& out);
  FieldReader& integer(const std::string& key, int& out);
  FieldReader& boolean(const std::string& key, bool& out);
  FieldReader& text(const std::string& key, std::string& out);
  // Marks a key as known without reading it (sub-sections read elsewhere).
  FieldReader& section(const std::string& key);
  // Throws on any key that was not declared above.
  void reject_unknown() const;

 private:
  YAML::Node find(const std::string& key);
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  YAML::Node node_;
  std::string origin_;
  std::vector<std::string> known_;
};

}  // namespace advroad
