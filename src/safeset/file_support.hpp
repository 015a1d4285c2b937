#pragma once
// What the kernel files and the NN model files share: the vehicle's record and
// reading a whole file.
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "model/error.hpp"
#include "model/vehicle.hpp"

namespace advroad::file_support {

// The vehicle parameters a kernel or a network was computed for, as recorded in its
// file (and compared on load: a different car needs another set).
inline nlohmann::json vehicle_json(const VehicleParams& p) {
  return {{"wheelbase", p.wheelbase}, {"rear_to_centre", p.rear_to_centre}, {"length", p.length},
          {"width", p.width},         {"a_comb_max", p.a_comb_max},         {"delta_max", p.delta_max},
          {"accel_min", p.accel_min}, {"accel_max", p.accel_max},           {"mu_max", p.mu_max},
          {"v_cap", p.v_cap}};
}

// The file's bytes; InputError naming it when it cannot be read.
inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read");
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace advroad::file_support
