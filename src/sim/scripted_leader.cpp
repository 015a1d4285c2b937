#include "sim/scripted_leader.hpp"

#include <algorithm>
#include <cmath>

#include "model/error.hpp"

namespace advroad {
namespace {

void check(bool ok, const std::string& option, double value, const char* what) {
  if (!ok || !std::isfinite(value)) throw InputError(option + " " + std::to_string(value) + " " + what);
}

}  // namespace

void validate(const ScriptedLeaderSpec& spec) {
  check(spec.start_gap_m > 0, "--leader-gap", spec.start_gap_m, "must be a gap > 0 [m]");
  check(spec.speed_mps >= 0, "--leader-speed", spec.speed_mps, "must be a speed >= 0 [m/s]");
  check(spec.accel_mps2 > 0, "--leader-accel", spec.accel_mps2, "must be an acceleration > 0 [m/s^2]");
  check(spec.worst_decel_mps2 > 0, "--leader-decel", spec.worst_decel_mps2, "must be a deceleration > 0 [m/s^2]");
  check(spec.length_m > 0, "--leader-length", spec.length_m, "must be a length > 0 [m]");
  check(spec.standstill_gap_m >= 0, "--standstill-gap", spec.standstill_gap_m, "must be a gap >= 0 [m]");
  for (const LeaderBraking& b : spec.brakings) {
    check(b.t_s >= 0, "leader braking t_s", b.t_s, "must be a time >= 0 [s]");
    check(b.decel_mps2 > 0 && b.decel_mps2 <= spec.worst_decel_mps2, "leader braking decel_mps2", b.decel_mps2,
          "must be in (0, b_L = --leader-decel]");
    check(b.duration_s > 0, "leader braking duration_s", b.duration_s, "must be a duration > 0 [s]");
  }
}

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LeaderBraking, t_s, decel_mps2, duration_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ScriptedLeaderSpec, start_gap_m, speed_mps, accel_mps2, worst_decel_mps2, length_m,
                                   standstill_gap_m, brakings)

nlohmann::json to_json(const ScriptedLeaderSpec& spec) { return spec; }

ScriptedLeaderSpec scripted_leader_from_json(const nlohmann::json& j) {
  ScriptedLeaderSpec spec;
  try {
    spec = j.get<ScriptedLeaderSpec>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("leader: ") + e.what());
  }
  validate(spec);
  return spec;
}

LeaderLimits leader_limits(double leader_rear_s, double leader_speed, double worst_decel, double standstill_gap,
                           const VehicleParams& car) {
  LeaderLimits out;
  out.limit.leader_s = leader_rear_s - front_overhang_of(car) - standstill_gap;
  out.limit.leader_v = std::max(0.0, leader_speed);
  out.limit.leader_b = worst_decel;
  out.obstacles_s.push_back(out.limit.leader_stop_s());
  return out;
}

ScriptedLeader::ScriptedLeader(const ScriptedLeaderSpec& spec, double ego_front_s)
    : spec_(spec), s_(ego_front_s + spec.start_gap_m), v_(spec.speed_mps) {
  validate(spec_);
}

double ScriptedLeader::acceleration(double t) const {
  double decel = 0.0;
  for (const LeaderBraking& b : spec_.brakings)
    if (t >= b.t_s - 1e-9 && t < b.t_s + b.duration_s - 1e-9) decel = std::max(decel, b.decel_mps2);
  if (decel > 0) return -decel;
  return v_ < spec_.speed_mps ? spec_.accel_mps2 : 0.0;
}

void ScriptedLeader::advance(double t, double dt) {
  const double a = acceleration(t);
  double moving = dt;  // how long the acceleration acts before the car stops or reaches its cruise speed
  if (a < 0) moving = std::min(dt, v_ / -a);
  if (a > 0) moving = std::min(dt, (spec_.speed_mps - v_) / a);
  s_ += v_ * moving + 0.5 * a * moving * moving;
  v_ = a < 0 && moving < dt ? 0.0 : v_ + a * moving;
  if (a > 0 && moving < dt) {
    v_ = spec_.speed_mps;
    s_ += v_ * (dt - moving);
  }
  v_ = std::max(v_, 0.0);
}

LeaderLimits ScriptedLeader::limits(const VehicleParams& car) const {
  return leader_limits(s_, v_, spec_.worst_decel_mps2, spec_.standstill_gap_m, car);
}

}  // namespace advroad
