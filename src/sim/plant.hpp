#pragma once
// Simulation truth (SPEC section 1): dynamic single-track model with linear tyre
// forces (Rajamani, "Vehicle Dynamics and Control", ch. 2), blended into the
// kinematic bicycle at low speed as Kabzan et al. 2019 (AMZ driverless) do, so that
// standstill is regular.
//
// Coordinates: global x, y [m] of the centre of gravity (with l_f = l_r it is the
// geometric centre of the car), yaw [rad] (not wrapped, continuous), body-frame
// velocities vx (forward), vy (left) [m/s] and yaw rate [rad/s].
//
// Inputs (model/curvilinear.hpp Input): steering angle delta [rad] of the front
// wheel and longitudinal command a [m/s^2]. a is the longitudinal tyre force per
// unit mass, F_x = m a, acting at the rear wheel along the body x axis. Driving
// straight it is exactly d(vx)/dt; in a corner the front tyre's side force adds a
// small drag (F_yf sin(delta) / m), which the MPC's model (dv = a) does not know.
//
// Blending: lambda = clamp((vx - kinematic_below) / (dynamic_above - kinematic_below), 0, 1),
// rate = lambda * dynamic + (1 - lambda) * kinematic. The dynamic part divides by
// vx and is evaluated only when lambda > 0 (vx > kinematic_below > 0).
//
// Kinematic part: Kabzan's kinematic rows drive vy and yaw rate with the steering
// rate; our steering is held constant over a control period, so it jumps instead.
// The kinematic rows therefore follow the no-slip values
//   vy* = vx tan(delta) l_r / L,  r* = vx tan(delta) / L
// (their time derivative at constant delta, plus a first-order relaxation onto them
// with time constant kinematic_relaxation_time). Without the relaxation a steering
// step would never turn the car at low speed, and any lateral velocity left over
// from the dynamic regime would make a stopped car creep sideways.
//
// Standstill: vx never becomes negative. A braking command at vx = 0 gives zero
// acceleration (the brakes hold the car; it does not roll backwards).
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/curvilinear.hpp"
#include "road/pose.hpp"

namespace advroad {

struct PlantParams {
  double mass = 1093.3;                        // m [kg]
  double yaw_inertia = 1791.6;                 // I_z [kg m^2]
  double front_axle_to_cog = 1.34;             // l_f [m]
  double rear_axle_to_cog = 1.34;              // l_r [m]
  double cornering_stiffness_front = 117500.0;  // C_f, whole axle [N/rad]
  double cornering_stiffness_rear = 117500.0;   // C_r, whole axle [N/rad]
  double kinematic_below = 3.0;                // purely kinematic below this vx [m/s]
  double dynamic_above = 5.0;                  // purely dynamic above this vx [m/s]
  double kinematic_relaxation_time = 0.02;     // [s], see the header comment
  double max_substep = 0.005;                  // longest RK4 sub-step [s]

  double wheelbase() const { return front_axle_to_cog + rear_axle_to_cog; }
  // Steady-state understeer gradient K [rad / (m/s^2)]: delta = L / R + K a_y.
  // Positive understeers, zero is neutral, negative oversteers (Rajamani eq. 3.15).
  double understeer_gradient() const {
    return mass / wheelbase() *
           (rear_axle_to_cog / cornering_stiffness_front - front_axle_to_cog / cornering_stiffness_rear);
  }
};

// Throws InputError naming the field when a value is non-finite or out of range,
// including a sub-step too long for RK4 to integrate the stiff low-speed tyre modes.
void validate(const PlantParams& p, const std::string& origin);

// Reads the `plant:` section of a YAML file (a `vehicle:` section may sit beside
// it and is ignored here); unknown keys are an error.
PlantParams load_plant(const std::string& path);

// The file bundled with the project (config/plant.yaml).
std::string default_plant_file();

template <typename T>
struct SingleTrackState {
  T x, y, yaw, vx, vy, yaw_rate;
};

template <typename T>
SingleTrackState<T> operator+(const SingleTrackState<T>& a, const SingleTrackState<T>& b) {
  return {a.x + b.x, a.y + b.y, a.yaw + b.yaw, a.vx + b.vx, a.vy + b.vy, a.yaw_rate + b.yaw_rate};
}

template <typename T>
SingleTrackState<T> operator*(double k, const SingleTrackState<T>& a) {
  return {k * a.x, k * a.y, k * a.yaw, k * a.vx, k * a.vy, k * a.yaw_rate};
}

// Weight of the dynamic model at longitudinal speed vx, in [0, 1].
template <typename T>
T dynamic_weight(const T& vx, const PlantParams& p) {
  const T ramp = (vx - p.kinematic_below) / (p.dynamic_above - p.kinematic_below);
  if (ramp <= 0.0) return T(0.0);
  if (ramp >= 1.0) return T(1.0);
  return ramp;
}

// d(vx)/dt must not push a stopped car backwards.
template <typename T>
T hold_at_standstill(const T& vx, const T& vx_rate) {
  return (vx <= 0.0 && vx_rate < 0.0) ? T(0.0) : vx_rate;
}

// Kabzan's dynamic model with linear tyres F_y = C alpha. Requires vx > 0.
template <typename T>
SingleTrackState<T> dynamic_rate(const SingleTrackState<T>& s, const Input<T>& u, const PlantParams& p) {
  using std::atan2;
  using std::cos;
  using std::sin;
  const T slip_front = u.delta - atan2(s.vy + p.front_axle_to_cog * s.yaw_rate, s.vx);
  const T slip_rear = -atan2(s.vy - p.rear_axle_to_cog * s.yaw_rate, s.vx);
  const T side_front = p.cornering_stiffness_front * slip_front;
  const T side_rear = p.cornering_stiffness_rear * slip_rear;
  const T cos_delta = cos(u.delta);
  return {s.vx * cos(s.yaw) - s.vy * sin(s.yaw),
          s.vx * sin(s.yaw) + s.vy * cos(s.yaw),
          s.yaw_rate,
          u.a - side_front * sin(u.delta) / p.mass + s.vy * s.yaw_rate,
          (side_rear + side_front * cos_delta) / p.mass - s.vx * s.yaw_rate,
          (p.front_axle_to_cog * side_front * cos_delta - p.rear_axle_to_cog * side_rear) / p.yaw_inertia};
}

// Kinematic bicycle in the same states: no tyre slip, regular at vx = 0.
template <typename T>
SingleTrackState<T> kinematic_rate(const SingleTrackState<T>& s, const Input<T>& u, const PlantParams& p) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T turn_per_metre = tan(u.delta) / p.wheelbase();  // 1 / R of the rear axle
  const T vx_rate = hold_at_standstill(s.vx, u.a);
  const T relax = 1.0 / p.kinematic_relaxation_time;
  const T no_slip_vy = p.rear_axle_to_cog * turn_per_metre * s.vx;
  const T no_slip_yaw_rate = turn_per_metre * s.vx;
  return {s.vx * cos(s.yaw) - s.vy * sin(s.yaw),
          s.vx * sin(s.yaw) + s.vy * cos(s.yaw),
          s.yaw_rate,
          vx_rate,
          p.rear_axle_to_cog * turn_per_metre * vx_rate + relax * (no_slip_vy - s.vy),
          turn_per_metre * vx_rate + relax * (no_slip_yaw_rate - s.yaw_rate)};
}

// The blended state derivative the plant integrates.
template <typename T>
SingleTrackState<T> plant_rate(const SingleTrackState<T>& s, const Input<T>& u, const PlantParams& p) {
  const T weight = dynamic_weight(s.vx, p);
  SingleTrackState<T> rate = kinematic_rate(s, u, p);
  if (weight > 0.0) rate = weight * dynamic_rate(s, u, p) + (1.0 - weight) * rate;
  rate.vx = hold_at_standstill(s.vx, rate.vx);
  return rate;
}

// The integration produced a non-finite state, or an input was non-finite.
class PlantDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Plant {
 public:
  using State = SingleTrackState<double>;

  explicit Plant(const PlantParams& params, const State& initial = {});

  // State with the centre of gravity at `centre` moving at ground speed `speed`,
  // its lateral velocity and yaw rate on the no-slip values of `steering` (0:
  // straight ahead).
  static State state_from_centre_pose(const Pose2& centre, double speed, const PlantParams& params,
                                      double steering = 0.0);
  // Same, placed by the rear axle (the reference point of the MPC's model).
  static State state_from_rear_axle_pose(const Pose2& rear_axle, double speed, const PlantParams& params,
                                         double steering = 0.0);

  // Integrates `dt` seconds with `input` held constant, in equal RK4 sub-steps no
  // longer than max_substep. Throws PlantDiverged on non-finite input or state.
  void advance(const Input<double>& input, double dt);

  const State& state() const { return state_; }
  void set_state(const State& s);
  const PlantParams& params() const { return params_; }
  double time() const { return time_; }

  // Poses carry the car's yaw as heading (not wrapped).
  Pose2 centre_pose() const { return {state_.x, state_.y, state_.yaw}; }
  // A point on the car's axis `ahead` metres in front of the centre of gravity
  // (negative: behind), e.g. the rear axle at -l_r or SUMO's front bumper.
  Pose2 pose_on_axis(double ahead) const;
  Pose2 rear_axle_pose() const { return pose_on_axis(-params_.rear_axle_to_cog); }

  // Ground speed of the centre of gravity [m/s].
  double speed() const { return std::hypot(state_.vx, state_.vy); }
  // Ground speed of the rear axle [m/s]: the MPC's v (its model has no rear slip).
  double rear_axle_speed() const;
  // Direction of the rear axle's velocity [rad]: the yaw plus the rear slip angle. The
  // MPC's kinematic model has no slip, so its mu is this direction (the way the rear
  // axle actually travels), not the yaw; the yaw at a standstill.
  double rear_axle_course() const;
  // Body slip angle at the centre of gravity [rad]; 0 at standstill.
  double slip_angle() const;
  // Acceleration of the centre of gravity in the body frame [m/s^2] under the last
  // applied input (zero before the first advance): longitudinal dvx/dt - vy r,
  // lateral dvy/dt + vx r (positive to the left).
  double longitudinal_acceleration() const { return long_accel_; }
  double lateral_acceleration() const { return lat_accel_; }
  double combined_acceleration() const { return std::hypot(long_accel_, lat_accel_); }

 private:
  void rk4_substep(const Input<double>& input, double h);
  void update_accelerations(const Input<double>& input);
  void require_finite(const Input<double>& input, const char* when) const;

  PlantParams params_;
  State state_;
  double time_ = 0.0;
  double long_accel_ = 0.0;
  double lat_accel_ = 0.0;
};

}  // namespace advroad
