#pragma once
// Whether a list of SUMO names (vehicle ids, vTypes, vehicle classes) holds one. SUMO
// hands these lists out as vectors, short enough for a linear search.
#include <algorithm>
#include <string>
#include <vector>

namespace advroad {

inline bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace advroad
