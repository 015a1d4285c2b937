#include "model/vehicle.hpp"

#include <cmath>

#include "model/config.hpp"
#include "model/data_dir.hpp"
#include "model/error.hpp"

namespace advroad {

static void require(bool ok, const std::string& origin, const std::string& field, double value,
                    const std::string& rule) {
  if (!ok) throw InputError(origin + ": vehicle." + field + " = " + std::to_string(value) + " " + rule);
}

void validate(const VehicleParams& p, const std::string& origin) {
  auto positive = [&](const char* name, double v) { require(std::isfinite(v) && v > 0, origin, name, v, "must be > 0"); };
  positive("wheelbase", p.wheelbase);
  positive("length", p.length);
  positive("width", p.width);
  positive("a_comb_max", p.a_comb_max);
  positive("delta_max", p.delta_max);
  positive("mu_max", p.mu_max);
  positive("v_cap", p.v_cap);
  positive("accel_max", p.accel_max);
  require(std::isfinite(p.rear_to_centre) && p.rear_to_centre >= 0, origin, "rear_to_centre", p.rear_to_centre, "must be >= 0");
  require(std::isfinite(p.accel_min) && p.accel_min < 0, origin, "accel_min", p.accel_min, "must be < 0 (the car must be able to brake)");
  require(p.delta_max < 1.5, origin, "delta_max", p.delta_max, "must be below pi/2");
  require(p.mu_max < 1.5, origin, "mu_max", p.mu_max, "must be below pi/2");
}

VehicleParams load_vehicle(const std::string& path) {
  YAML::Node root = load_yaml_file(path);
  VehicleParams p;
  FieldReader top(root, path);
  top.section("vehicle").section("plant");
  top.reject_unknown();
  FieldReader(root["vehicle"], path + ": vehicle")
      .number("wheelbase", p.wheelbase)
      .number("rear_to_centre", p.rear_to_centre)
      .number("length", p.length)
      .number("width", p.width)
      .number("a_comb_max", p.a_comb_max)
      .number("delta_max", p.delta_max)
      .number("accel_min", p.accel_min)
      .number("accel_max", p.accel_max)
      .number("mu_max", p.mu_max)
      .number("v_cap", p.v_cap)
      .reject_unknown();
  validate(p, path);
  return p;
}

std::string default_vehicle_file() { return default_data_file("config/vehicle.yaml"); }

}  // namespace advroad
