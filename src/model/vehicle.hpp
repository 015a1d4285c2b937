#pragma once
// Vehicle and input limits shared by the MPC, the safe sets and the plant
// (SPEC section 2). Defaults are the paper's Table "Model and Road Parameters".
#include <string>

namespace advroad {

struct VehicleParams {
  double wheelbase = 2.68;     // L [m]
  double rear_to_centre = 1.34;  // l_r: rear axle to geometric centre [m]
  double length = 4.52;        // L_c [m]
  double width = 1.817;        // W_c [m]
  double a_comb_max = 1.6;     // a_max: bound on sqrt(a_lat^2 + a_long^2) [m/s^2]
  double delta_max = 0.6;      // steering range [-delta_max, delta_max] [rad]
  double accel_min = -1.6;     // longitudinal input range [m/s^2]
  double accel_max = 1.6;
  double mu_max = 0.2;         // heading range relative to the path [rad]
  double v_cap = 35.0;         // top speed the safe sets consider [m/s]

  double half_length() const { return length / 2.0; }
  double half_width() const { return width / 2.0; }
};

// Throws InputError naming the offending field when a value is non-finite or out of range.
void validate(const VehicleParams& p, const std::string& origin);

// Reads the `vehicle:` section of a YAML file; unknown keys are an error.
VehicleParams load_vehicle(const std::string& path);

// The file bundled with the project (config/vehicle.yaml).
std::string default_vehicle_file();

}  // namespace advroad
