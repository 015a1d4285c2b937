// Roads from analytic pieces: the smoothed curvature profile and the road built
// from it.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "model/error.hpp"
#include "road/road.hpp"
#include "road_test_support.hpp"

namespace advroad {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<RoadPiece> quarter_turn() {
  return {RoadPiece::straight(50.0, 13.9, {1.5, 1.5}), RoadPiece::arc(30.0 * kPi / 2.0, 1.0 / 30.0, 8.3, {1.75, 1.75}),
          RoadPiece::straight(50.0, 13.9, {2.0, 2.0})};
}

// The blends make the profile C2, keep the arc's own curvature over its middle
// and keep the integral (heading change) of every step.
TEST(SmoothedCurvatureProfile, C2KeepsPeakAndIntegral) {
  const SmoothedCurvatureProfile profile(quarter_turn(), 4.0);
  const double joint = 50.0;
  EXPECT_EQ(profile.kappa(joint - 2.0), 0.0);
  EXPECT_NEAR(profile.kappa(joint), 0.5 / 30.0, 1e-15);
  EXPECT_EQ(profile.kappa(joint + 2.0), 1.0 / 30.0);
  EXPECT_EQ(profile.kappa(joint + 20.0), 1.0 / 30.0);
  // Derivatives at the blend ends vanish (to first order in the offset).
  const double e = 1e-4;
  for (const double edge : {joint - 2.0, joint + 2.0}) {
    const double slope_in = (profile.kappa(edge + e) - profile.kappa(edge)) / e;
    const double slope_out = (profile.kappa(edge) - profile.kappa(edge - e)) / e;
    EXPECT_NEAR(slope_in, slope_out, 1e-9);
  }
  double integral = 0.0;
  const int steps = 200000;
  for (int i = 0; i < steps; ++i) integral += profile.kappa((i + 0.5) * profile.length() / steps);
  integral *= profile.length() / steps;
  EXPECT_NEAR(integral, kPi / 2.0, 1e-8);
}

// Straight 50 m + arc R = 30 m over 90 degrees + straight 50 m.
TEST(PiecesRoad, QuarterTurnKeepsPeakAndHeading) {
  const Road road = Road::from_pieces({10.0, 20.0, 0.5}, quarter_turn());
  const double peak = road.max_abs_curvature(0.0, road.length());
  const double turn = wrap_angle(road.pose(road.length()).heading - road.pose(0.0).heading);
  std::cout << "quarter turn: peak kappa " << peak << " (1/30 = " << 1.0 / 30.0 << ", error "
            << (peak * 30.0 - 1.0) * 100 << " %), heading change " << turn << " (error "
            << (turn / (kPi / 2) - 1.0) * 100 << " %), length " << road.length() << "\n";
  EXPECT_NEAR(peak * 30.0, 1.0, 0.02);
  EXPECT_GE(peak * 30.0, 1.0 - 1e-4);  // the smoothing does not lower the arc
  EXPECT_NEAR(road.curvature(50.0 + 7.5 * kPi).kappa * 30.0, 1.0, 1e-4);
  EXPECT_NEAR(turn / (kPi / 2.0), 1.0, 0.01);
  EXPECT_NEAR(road.length(), 100.0 + 15.0 * kPi, 0.01);
  const Pose2 start = road.pose(0.0);
  EXPECT_NEAR(start.x, 10.0, 1e-6);
  EXPECT_NEAR(start.y, 20.0, 1e-6);
  EXPECT_NEAR(start.heading, 0.5, 1e-6);
  // The arc's middle, in the global frame: the arc starts 50 m along the first
  // heading, its centre 30 m to the left of there. The 4 m blends shift the arc
  // by about dkappa T^2 / 80 = 7 mm (as a clothoid transition would).
  const double cx = 10.0 + 50.0 * std::cos(0.5) - 30.0 * std::sin(0.5);
  const double cy = 20.0 + 50.0 * std::sin(0.5) + 30.0 * std::cos(0.5);
  const Pose2 middle = road.pose(50.0 + 7.5 * kPi);
  EXPECT_NEAR(std::hypot(middle.x - cx, middle.y - cy), 30.0, 0.01);
  EXPECT_LT(test::worst_heading_mismatch(road, 50.0, 1.0), 0.01);
  // Attributes follow the pieces.
  EXPECT_DOUBLE_EQ(road.speed_limit(25.0), 13.9);
  EXPECT_DOUBLE_EQ(road.speed_limit(60.0), 8.3);
  EXPECT_DOUBLE_EQ(road.widths(60.0).left, 1.75);
  EXPECT_DOUBLE_EQ(road.widths(road.length() - 1.0).right, 2.0);
}

// A clothoid keeps its linear curvature ramp in the middle.
TEST(PiecesRoad, ClothoidRamp) {
  const std::vector<RoadPiece> pieces = {RoadPiece::straight(20, 10), RoadPiece::clothoid(40, 0.0, 0.04, 10),
                                         RoadPiece::arc(20, 0.04, 10)};
  const Road road = Road::from_pieces({0, 0, 0}, pieces);
  for (double s = 25.0; s <= 55.0; s += 1.0) EXPECT_NEAR(road.curvature(s).kappa, 0.001 * (s - 20.0), 2e-5);
  EXPECT_NEAR(road.curvature(50.0).dkappa, 0.001, 1e-5);
}

TEST(PiecesRoad, BadPiecesAreRejected) {
  const auto message_of = [](const std::vector<RoadPiece>& pieces) {
    try {
      (void)Road::from_pieces({0, 0, 0}, pieces);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message_of({}).find("empty"), std::string::npos);
  EXPECT_NE(message_of({RoadPiece::straight(10, 10), RoadPiece::straight(-1, 10)}).find("road piece 1: length"),
            std::string::npos);
  EXPECT_NE(message_of({RoadPiece::arc(10, NAN, 10)}).find("curvature must be finite"), std::string::npos);
  EXPECT_NE(message_of({RoadPiece::straight(10, 0)}).find("speed limit"), std::string::npos);
}

}  // namespace
}  // namespace advroad
