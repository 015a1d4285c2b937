#include "sim/plant.hpp"

#include <algorithm>
#include <sstream>

#include "model/config.hpp"
#include "model/data_dir.hpp"
#include "model/error.hpp"

namespace advroad {

namespace {

void require(bool ok, const std::string& origin, const std::string& field, double value, const std::string& rule) {
  if (!ok) throw InputError(origin + ": plant." + field + " = " + std::to_string(value) + " " + rule);
}

// RK4 is stable on the negative real axis up to h |lambda| = 2.78; keep a margin.
constexpr double kStableStepTimesRate = 2.0;

// Upper bound of the fastest decay rate [1/s] of the blended model: the kinematic
// relaxation, and the dynamic lateral and yaw modes (C / (m vx), l^2 C / (I vx)),
// which are stiffest at the lowest speed where the dynamic model has weight.
double fastest_rate(const PlantParams& p) {
  const double cornering = p.cornering_stiffness_front + p.cornering_stiffness_rear;
  const double yaw_stiffness = p.front_axle_to_cog * p.front_axle_to_cog * p.cornering_stiffness_front +
                               p.rear_axle_to_cog * p.rear_axle_to_cog * p.cornering_stiffness_rear;
  const double lateral = cornering / (p.mass * p.kinematic_below);
  const double yaw = yaw_stiffness / (p.yaw_inertia * p.kinematic_below);
  return std::max({1.0 / p.kinematic_relaxation_time, lateral, yaw});
}

std::string describe(const Plant::State& s, const Input<double>& u) {
  std::ostringstream out;
  out << "state (x " << s.x << ", y " << s.y << ", yaw " << s.yaw << ", vx " << s.vx << ", vy " << s.vy
      << ", yaw_rate " << s.yaw_rate << "), input (delta " << u.delta << ", a " << u.a << ")";
  return out.str();
}

bool finite(const Plant::State& s) {
  return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.yaw) && std::isfinite(s.vx) &&
         std::isfinite(s.vy) && std::isfinite(s.yaw_rate);
}

}  // namespace

void validate(const PlantParams& p, const std::string& origin) {
  auto positive = [&](const char* name, double v) { require(std::isfinite(v) && v > 0, origin, name, v, "must be > 0"); };
  positive("mass", p.mass);
  positive("yaw_inertia", p.yaw_inertia);
  positive("front_axle_to_cog", p.front_axle_to_cog);
  positive("rear_axle_to_cog", p.rear_axle_to_cog);
  positive("cornering_stiffness_front", p.cornering_stiffness_front);
  positive("cornering_stiffness_rear", p.cornering_stiffness_rear);
  positive("kinematic_below", p.kinematic_below);
  positive("kinematic_relaxation_time", p.kinematic_relaxation_time);
  positive("max_substep", p.max_substep);
  require(std::isfinite(p.dynamic_above) && p.dynamic_above > p.kinematic_below, origin, "dynamic_above",
          p.dynamic_above, "must exceed kinematic_below (the blend needs a ramp)");
  const double limit = kStableStepTimesRate / fastest_rate(p);
  require(p.max_substep <= limit, origin, "max_substep", p.max_substep,
          "is too long for RK4 on the stiff low-speed tyre modes; use at most " + std::to_string(limit));
}

PlantParams load_plant(const std::string& path) {
  YAML::Node root = load_yaml_file(path);
  PlantParams p;
  FieldReader top(root, path);
  top.section("plant").section("vehicle");
  top.reject_unknown();
  if (!root["plant"]) throw InputError(path + ": missing section 'plant:'");
  FieldReader(root["plant"], path + ": plant")
      .number("mass", p.mass)
      .number("yaw_inertia", p.yaw_inertia)
      .number("front_axle_to_cog", p.front_axle_to_cog)
      .number("rear_axle_to_cog", p.rear_axle_to_cog)
      .number("cornering_stiffness_front", p.cornering_stiffness_front)
      .number("cornering_stiffness_rear", p.cornering_stiffness_rear)
      .number("kinematic_below", p.kinematic_below)
      .number("dynamic_above", p.dynamic_above)
      .number("kinematic_relaxation_time", p.kinematic_relaxation_time)
      .number("max_substep", p.max_substep)
      .reject_unknown();
  validate(p, path);
  return p;
}

std::string default_plant_file() { return default_data_file("config/plant.yaml"); }

Plant::Plant(const PlantParams& params, const State& initial) : params_(params) {
  validate(params_, "Plant");
  set_state(initial);
}

Plant::State Plant::state_from_centre_pose(const Pose2& centre, double speed, const PlantParams& params,
                                           double steering) {
  if (!(std::isfinite(speed) && speed >= 0.0) || !std::isfinite(steering))
    throw InputError("Plant initial state: speed must be finite and >= 0, steering finite");
  // On the no-slip manifold: the centre moves at slip angle beta = atan(l_r tan(delta) / L).
  const double turn_per_metre = std::tan(steering) / params.wheelbase();
  const double beta = std::atan(params.rear_axle_to_cog * turn_per_metre);
  const double vx = speed * std::cos(beta);
  return {centre.x, centre.y, centre.heading, vx, vx * std::tan(beta), vx * turn_per_metre};
}

Plant::State Plant::state_from_rear_axle_pose(const Pose2& rear_axle, double speed, const PlantParams& params,
                                              double steering) {
  const double l_r = params.rear_axle_to_cog;
  const Pose2 centre{rear_axle.x + l_r * std::cos(rear_axle.heading), rear_axle.y + l_r * std::sin(rear_axle.heading),
                    rear_axle.heading};
  // Without rear slip the rear axle moves at vx, so the MPC's v is vx.
  const double turn_per_metre = std::tan(steering) / params.wheelbase();
  const double centre_speed = speed * std::hypot(1.0, l_r * turn_per_metre);
  return state_from_centre_pose(centre, centre_speed, params, steering);
}

void Plant::set_state(const State& s) {
  if (!finite(s)) throw PlantDiverged("Plant::set_state: non-finite " + describe(s, {0.0, 0.0}));
  if (s.vx < 0.0) throw InputError("Plant::set_state: vx must be >= 0 (the plant drives forwards only)");
  state_ = s;
  long_accel_ = lat_accel_ = 0.0;
}

Pose2 Plant::pose_on_axis(double ahead) const {
  return {state_.x + ahead * std::cos(state_.yaw), state_.y + ahead * std::sin(state_.yaw), state_.yaw};
}

double Plant::rear_axle_speed() const {
  return std::hypot(state_.vx, state_.vy - params_.rear_axle_to_cog * state_.yaw_rate);
}

double Plant::rear_axle_course() const {
  const double lateral = state_.vy - params_.rear_axle_to_cog * state_.yaw_rate;
  if (std::hypot(state_.vx, lateral) < 1e-3) return state_.yaw;
  return state_.yaw + std::atan2(lateral, state_.vx);
}

double Plant::slip_angle() const {
  return (state_.vx == 0.0 && state_.vy == 0.0) ? 0.0 : std::atan2(state_.vy, state_.vx);
}

void Plant::require_finite(const Input<double>& input, const char* when) const {
  if (!std::isfinite(input.delta) || !std::isfinite(input.a) || !finite(state_))
    throw PlantDiverged(std::string("Plant::advance: non-finite values ") + when + ": " + describe(state_, input));
}

void Plant::advance(const Input<double>& input, double dt) {
  if (!(std::isfinite(dt) && dt >= 0.0)) throw PlantDiverged("Plant::advance: dt must be finite and >= 0");
  require_finite(input, "on entry");
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt / params_.max_substep - 1e-9)));
  const double h = dt / substeps;
  for (int i = 0; i < substeps; ++i) rk4_substep(input, h);
  require_finite(input, "after integration");
  time_ += dt;
  update_accelerations(input);
}

void Plant::rk4_substep(const Input<double>& u, double h) {
  const State& s = state_;
  const State k1 = plant_rate(s, u, params_);
  const State k2 = plant_rate(s + (h / 2.0) * k1, u, params_);
  const State k3 = plant_rate(s + (h / 2.0) * k2, u, params_);
  const State k4 = plant_rate(s + h * k3, u, params_);
  state_ = s + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  // The stages see a car that stops within the sub-step; the combination can still
  // undershoot zero by a rounding-sized amount. Forwards only.
  state_.vx = std::max(state_.vx, 0.0);
}

void Plant::update_accelerations(const Input<double>& u) {
  const State rate = plant_rate(state_, u, params_);
  long_accel_ = rate.vx - state_.vy * state_.yaw_rate;
  lat_accel_ = rate.vy + state_.vx * state_.yaw_rate;
}

}  // namespace advroad
