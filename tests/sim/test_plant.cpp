// The plant: kinematic/dynamic agreement, standstill regularity, straight-line
// kinematics, understeer sign, configuration and divergence guards.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "model/error.hpp"
#include "sim/plant.hpp"

using namespace advroad;

namespace {

constexpr double kPeriod = 0.05;  // the MPC's control period [s]

// A plant that stays kinematic up to 20 m/s.
PlantParams kinematic_params() {
  PlantParams p;
  p.kinematic_below = 20.0;
  p.dynamic_above = 25.0;
  return p;
}

struct Circle {
  double yaw_rate = 0, radius = 0, lateral_accel = 0;
};

// Drives with constant steering and a proportional speed hold for `duration` s and
// measures the steady state at the end: yaw rate, and the radius of the centre's
// path from the centroid of the last full turn.
Circle drive_circle(const PlantParams& p, double steering, double speed, double duration) {
  Plant plant(p, Plant::state_from_centre_pose({0, 0, 0}, speed, p, steering));
  std::vector<double> xs, ys;
  const double turn_time = 2.0 * std::numbers::pi * (1.0 / (std::tan(steering) / p.wheelbase())) / speed;
  for (double t = 0; t < duration; t += kPeriod) {
    plant.advance({steering, 2.0 * (speed - plant.state().vx)}, kPeriod);
    if (t > duration - turn_time) xs.push_back(plant.state().x), ys.push_back(plant.state().y);
  }
  double cx = 0, cy = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) cx += xs[i], cy += ys[i];
  cx /= xs.size(), cy /= ys.size();
  double radius = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) radius += std::hypot(xs[i] - cx, ys[i] - cy);
  return {plant.state().yaw_rate, radius / xs.size(), plant.lateral_acceleration()};
}

std::string write_temp_yaml(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST(Plant, KinematicAndDynamicAgreeOnGentleCircle) {
  const PlantParams dynamic;  // dynamic above 5 m/s
  const double radius = 100.0, speed = 10.0;  // a_y = 1 m/s^2
  const double steering = std::atan(dynamic.wheelbase() / radius);
  const Circle kin = drive_circle(kinematic_params(), steering, speed, 80.0);
  const Circle dyn = drive_circle(dynamic, steering, speed, 80.0);
  // The rear axle drives radius R, the centre sqrt(R^2 + l_r^2).
  const double centre_radius = std::hypot(radius, dynamic.rear_axle_to_cog);
  EXPECT_NEAR(kin.yaw_rate, speed / radius, 0.01 * speed / radius);
  EXPECT_NEAR(kin.radius, centre_radius, 0.01 * centre_radius);
  EXPECT_NEAR(dyn.yaw_rate, kin.yaw_rate, 0.03 * kin.yaw_rate);
  EXPECT_NEAR(dyn.radius, kin.radius, 0.03 * kin.radius);
  EXPECT_NEAR(dyn.lateral_accel, speed * speed / radius, 0.03 * speed * speed / radius);
}

TEST(Plant, ZeroInputAtRestStaysAtRest) {
  Plant plant(PlantParams{}, Plant::state_from_centre_pose({5, -3, 0.7}, 0.0, PlantParams{}));
  for (int k = 0; k < 200; ++k) plant.advance({0.0, 0.0}, kPeriod);
  const auto& s = plant.state();
  EXPECT_EQ(s.x, 5.0);
  EXPECT_EQ(s.y, -3.0);
  EXPECT_EQ(s.yaw, 0.7);
  EXPECT_EQ(s.vx, 0.0);
  EXPECT_EQ(s.vy, 0.0);
  EXPECT_EQ(s.yaw_rate, 0.0);
  // Braking and steering at standstill does not move the car either.
  for (int k = 0; k < 200; ++k) plant.advance({0.4, -1.6}, kPeriod);
  EXPECT_EQ(plant.state().x, 5.0);
  EXPECT_EQ(plant.state().vx, 0.0);
}

TEST(Plant, BrakingFromWalkingPaceStopsAndStays) {
  const PlantParams p;
  Plant plant(p, Plant::state_from_centre_pose({0, 0, 0}, 1.0, p, 0.2));
  double previous_x = 0;
  for (int k = 0; k < 200; ++k) {
    plant.advance({0.2, -1.6}, kPeriod);
    const auto& s = plant.state();
    ASSERT_TRUE(std::isfinite(s.x) && std::isfinite(s.vy) && std::isfinite(s.yaw_rate));
    ASSERT_GE(s.vx, 0.0);
    ASSERT_GE(s.x, previous_x - 1e-12) << "rolled backwards";
    previous_x = s.x;
  }
  const auto& s = plant.state();
  EXPECT_EQ(s.vx, 0.0);
  EXPECT_NEAR(s.vy, 0.0, 1e-12);
  EXPECT_NEAR(s.yaw_rate, 0.0, 1e-12);
  // Stopping distance v^2 / (2 a) = 0.3125 m along the arc.
  EXPECT_NEAR(std::hypot(s.x, s.y), 0.3125, 0.01);
  const Plant::State stopped = s;
  for (int k = 0; k < 100; ++k) plant.advance({0.2, -1.6}, kPeriod);
  EXPECT_NEAR(plant.state().x, stopped.x, 1e-12);
  EXPECT_NEAR(plant.state().y, stopped.y, 1e-12);
}

TEST(Plant, StraightLineAccelerationIsAT) {
  const PlantParams p;
  Plant plant(p, Plant::state_from_centre_pose({0, 0, 0.3}, 0.0, p));
  const double accel = 1.2;
  const int steps = 200;  // 10 s, through the kinematic, blended and dynamic regimes
  for (int k = 0; k < steps; ++k) plant.advance({0.0, accel}, kPeriod);
  const double t = steps * kPeriod;
  EXPECT_NEAR(plant.state().vx, accel * t, 1e-9);
  EXPECT_NEAR(plant.speed(), accel * t, 1e-9);
  EXPECT_NEAR(std::hypot(plant.state().x, plant.state().y), accel * t * t / 2, 1e-8);
  EXPECT_NEAR(plant.state().yaw, 0.3, 1e-15);
  EXPECT_NEAR(plant.longitudinal_acceleration(), accel, 1e-12);
  EXPECT_NEAR(plant.lateral_acceleration(), 0.0, 1e-12);
  EXPECT_NEAR(plant.time(), t, 1e-12);
}

// Linear theory: r / delta = v / (L + K v^2) (Rajamani ch. 3).
TEST(Plant, UndersteerSignFollowsTyreBalance) {
  const double speed = 20.0, steering = 0.01;
  auto steady_yaw_rate = [&](double front, double rear) {
    PlantParams p;
    p.cornering_stiffness_front = front;
    p.cornering_stiffness_rear = rear;
    const double r = drive_circle(p, steering, speed, 30.0).yaw_rate;
    const double theory = speed * steering / (p.wheelbase() + p.understeer_gradient() * speed * speed);
    EXPECT_NEAR(r, theory, 0.02 * theory) << "C_f " << front << ", C_r " << rear;
    return r;
  };
  const double kinematic = speed * std::tan(steering) / 2.68;
  const double neutral = steady_yaw_rate(117500, 117500);
  const double understeer = steady_yaw_rate(90000, 140000);
  const double oversteer = steady_yaw_rate(140000, 110000);
  EXPECT_NEAR(neutral, kinematic, 0.01 * kinematic);
  EXPECT_LT(understeer, 0.95 * kinematic);
  EXPECT_GT(oversteer, 1.05 * kinematic);
  EXPECT_EQ(PlantParams{}.understeer_gradient(), 0.0);
}

TEST(Plant, SteeringStepTurnsTheCarAtLowSpeed) {
  const PlantParams p;
  Plant plant(p, Plant::state_from_centre_pose({0, 0, 0}, 2.0, p));
  plant.advance({0.3, 0.0}, 2 * kPeriod);
  const double no_slip = 2.0 * std::tan(0.3) / p.wheelbase();
  EXPECT_NEAR(plant.state().yaw_rate, no_slip, 0.01 * no_slip);
}

TEST(Plant, BlendIsSmoothWhenSpeedingUpInACurve) {
  const PlantParams p;
  Plant plant(p, Plant::state_from_centre_pose({0, 0, 0}, 2.0, p, 0.05));
  double previous = plant.state().yaw_rate;
  while (plant.state().vx < 7.0) {
    plant.advance({0.05, 1.0}, kPeriod);
    const double r = plant.state().yaw_rate;
    // r ~ vx delta / L grows by about a dt delta / L = 0.001 rad/s per step.
    EXPECT_NEAR(r, previous, 0.002) << "at vx " << plant.state().vx;
    previous = r;
  }
}

TEST(Plant, RearAxlePoseRoundTrips) {
  const PlantParams p;
  const Pose2 rear{10.0, 20.0, 1.0};
  Plant plant(p, Plant::state_from_rear_axle_pose(rear, 8.0, p, 0.02));
  EXPECT_NEAR(plant.rear_axle_pose().x, rear.x, 1e-12);
  EXPECT_NEAR(plant.rear_axle_pose().y, rear.y, 1e-12);
  EXPECT_NEAR(plant.rear_axle_speed(), 8.0, 1e-12);
  EXPECT_NEAR(plant.state().vx, 8.0, 1e-12);
  EXPECT_GT(plant.slip_angle(), 0.0);
}

TEST(Plant, NonFiniteInputThrows) {
  Plant plant(PlantParams{}, Plant::state_from_centre_pose({0, 0, 0}, 10.0, PlantParams{}));
  EXPECT_THROW(plant.advance({std::nan(""), 0.0}, kPeriod), PlantDiverged);
  EXPECT_THROW(plant.advance({0.0, INFINITY}, kPeriod), PlantDiverged);
  EXPECT_THROW(plant.set_state({0, 0, 0, -1.0, 0, 0}), InputError);
}

TEST(PlantConfig, BundledFileHasTheDefaults) {
  const PlantParams p = load_plant(default_plant_file());
  const PlantParams d;
  EXPECT_EQ(p.mass, d.mass);
  EXPECT_EQ(p.yaw_inertia, d.yaw_inertia);
  EXPECT_EQ(p.front_axle_to_cog, 1.34);
  EXPECT_EQ(p.rear_axle_to_cog, 1.34);
  EXPECT_EQ(p.cornering_stiffness_front, d.cornering_stiffness_front);
  EXPECT_EQ(p.cornering_stiffness_rear, d.cornering_stiffness_rear);
  EXPECT_EQ(p.kinematic_below, 3.0);
  EXPECT_EQ(p.dynamic_above, 5.0);
  EXPECT_EQ(p.max_substep, d.max_substep);
}

TEST(PlantConfig, RejectsUnknownKeysAndBadValues) {
  EXPECT_THROW(load_plant(write_temp_yaml("plant_typo.yaml", "plant:\n  mas: 1000\n")), InputError);
  EXPECT_THROW(load_plant(write_temp_yaml("plant_top.yaml", "plant:\n  mass: 1000\nplnt: {}\n")), InputError);
  EXPECT_THROW(load_plant(write_temp_yaml("plant_neg.yaml", "plant:\n  mass: -1\n")), InputError);
  EXPECT_THROW(load_plant(write_temp_yaml("plant_ramp.yaml", "plant:\n  dynamic_above: 2.0\n")), InputError);
  EXPECT_THROW(load_plant(write_temp_yaml("plant_step.yaml", "plant:\n  max_substep: 0.05\n")), InputError);
  EXPECT_THROW(load_plant(write_temp_yaml("plant_none.yaml", "vehicle:\n  wheelbase: 2.68\n")), InputError);
  const PlantParams p = load_plant(write_temp_yaml("plant_ok.yaml", "vehicle: {}\nplant:\n  mass: 1500\n"));
  EXPECT_EQ(p.mass, 1500.0);
}
