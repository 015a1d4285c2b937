#include "model/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "model/error.hpp"

namespace advroad {

YAML::Node load_yaml_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": file not found");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  try {
    YAML::Node node = YAML::Load(in);
    if (!node.IsDefined() || node.IsNull()) throw InputError(path + ": file is empty");
    if (!node.IsMap()) throw InputError(path + ": expected a mapping of keys at the top level");
    return node;
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
}

static std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string closest_name(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_dist = ~std::size_t{0};
  for (const auto& c : candidates) {
    std::size_t dist = edit_distance(key, c);
    if (dist < best_dist) best_dist = dist, best = c;
  }
  return best;
}

FieldReader::FieldReader(const YAML::Node& node, std::string origin) : node_(node), origin_(std::move(origin)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    throw InputError(origin_ + ": expected a mapping");
}

YAML::Node FieldReader::find(const std::string& key) {
  known_.push_back(key);
  if (!node_.IsDefined() || node_.IsNull()) return YAML::Node();
  return node_[key];
}

void FieldReader::fail(const std::string& key, const std::string& what) const {
  throw InputError(origin_ + ": key '" + key + "' " + what);
}

FieldReader& FieldReader::number(const std::string& key, double& out) {
  YAML::Node n = find(key);
  if (!n.IsDefined() || n.IsNull()) return *this;
  double v = 0;
  try {
    if (!n.IsScalar()) fail(key, "must be a number");
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a number, got '" + n.Scalar() + "' (line " + std::to_string(n.Mark().line + 1) + ")");
  }
  if (!std::isfinite(v)) fail(key, "must be finite, got " + n.Scalar());
  out = v;
  return *this;
}

FieldReader& FieldReader::integer(const std::string& key, int& out) {
  YAML::Node n = find(key);
  if (!n.IsDefined() || n.IsNull()) return *this;
  try {
    if (!n.IsScalar()) fail(key, "must be an integer");
    out = n.as<int>();
  } catch (const YAML::Exception&) {
    fail(key, "must be an integer, got '" + n.Scalar() + "'");
  }
  return *this;
}

FieldReader& FieldReader::boolean(const std::string& key, bool& out) {
  YAML::Node n = find(key);
  if (!n.IsDefined() || n.IsNull()) return *this;
  try {
    if (!n.IsScalar()) fail(key, "must be true or false");
    out = n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false, got '" + n.Scalar() + "'");
  }
  return *this;
}

FieldReader& FieldReader::text(const std::string& key, std::string& out) {
  YAML::Node n = find(key);
  if (!n.IsDefined() || n.IsNull()) return *this;
  if (!n.IsScalar()) fail(key, "must be a string");
  out = n.Scalar();
  return *this;
}

FieldReader& FieldReader::section(const std::string& key) {
  known_.push_back(key);
  return *this;
}

void FieldReader::reject_unknown() const {
  if (!node_.IsDefined() || node_.IsNull()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (std::find(known_.begin(), known_.end(), key) == known_.end())
      throw InputError(origin_ + ":" + std::to_string(kv.first.Mark().line + 1) + ": unknown key '" + key +
                       "' (did you mean '" + closest_name(key, known_) + "'?)");
  }
}

}  // namespace advroad
