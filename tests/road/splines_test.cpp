// Building blocks: B-spline blending polynomials, the curvature spline (C2,
// derivatives, exact maximum) and the step profile.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include "road/curvature_spline.hpp"
#include "road/road.hpp"
#include "road/step_profile.hpp"
#include "road/uniform_bspline.hpp"
#include "road_test_support.hpp"

namespace advroad {
namespace {

TEST(UniformBSpline, BlendingIsAPartitionOfUnityAndC4AcrossIntervals) {
  constexpr auto basis = bspline::blending_matrix<5>();
  for (double t = 0.0; t <= 1.0; t += 0.125) {
    const auto w = bspline::blend_weights<5>(basis, t);
    double sum = 0.0;
    for (double x : w) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-14);
  }
  // Continuity: control c_m enters interval k as b_{m-k} and interval k+1 as
  // b_{m-k-1}, so b_{j+1}(1) = b_j(0) (and b_0(1) = b_5(0) = 0), for derivatives 0..4.
  const auto at = [](const std::array<double, 6>& poly, double t) {
    double value = 0.0;
    for (int m = 5; m >= 0; --m) value = value * t + poly[m];
    return value;
  };
  for (int order = 0; order <= 4; ++order) {
    for (int j = -1; j < 6; ++j) {
      const double left = j + 1 <= 5 ? at(bspline::differentiate<5>(basis[j + 1], order), 1.0) : 0.0;
      const double right = j >= 0 && j <= 5 ? at(bspline::differentiate<5>(basis[j], order), 0.0) : 0.0;
      EXPECT_NEAR(left, right, 1e-12) << "order " << order << " j " << j;
    }
  }
}

// Curvature of a road with a rich profile (pieces with blends and a clothoid).
Road wiggly_road() {
  const std::vector<RoadPiece> pieces = {RoadPiece::straight(20, 10), RoadPiece::clothoid(30, 0, 0.05, 10),
                                         RoadPiece::arc(25, 0.05, 10), RoadPiece::arc(15, -0.08, 10),
                                         RoadPiece::straight(20, 10)};
  return Road::from_pieces({0, 0, 0}, pieces);
}

TEST(CurvatureSpline, DerivativesMatchCentralDifferences) {
  const Road road = wiggly_road();
  const double h = 1e-5;
  double worst_first = 0.0, worst_second = 0.0;
  for (double s = 0.3; s < road.length() - 0.3; s += 0.137) {
    const CurvatureSample k = road.curvature(s);
    const double first = (road.curvature(s + h).kappa - road.curvature(s - h).kappa) / (2 * h);
    const double second = (road.curvature(s + h).dkappa - road.curvature(s - h).dkappa) / (2 * h);
    worst_first = std::max(worst_first, std::abs(first - k.dkappa));
    worst_second = std::max(worst_second, std::abs(second - k.ddkappa));
  }
  std::cout << "finite differences: worst dkappa error " << worst_first << ", ddkappa " << worst_second << "\n";
  EXPECT_LT(worst_first, 1e-7);
  EXPECT_LT(worst_second, 1e-6);
}

TEST(CurvatureSpline, TwiceContinuousAtKnots) {
  const Road road = wiggly_road();
  const double spacing = road.options().knot_spacing;
  const double e = 1e-9;
  double jump[3] = {0, 0, 0};
  for (double knot = spacing; knot < road.length() - spacing; knot += spacing) {
    // Each side extrapolated to the other by its own Taylor series.
    const CurvatureSample a = road.curvature(knot - e), b = road.curvature(knot + e);
    jump[0] = std::max(jump[0], std::abs(a.kappa + 2 * e * a.dkappa - b.kappa));
    jump[1] = std::max(jump[1], std::abs(a.dkappa + 2 * e * a.ddkappa - b.dkappa));
    jump[2] = std::max(jump[2], std::abs(a.ddkappa - b.ddkappa));
  }
  std::cout << "largest jumps across knots: kappa " << jump[0] << ", dkappa " << jump[1] << ", ddkappa " << jump[2]
            << "\n";
  EXPECT_LT(jump[0], 1e-12);
  EXPECT_LT(jump[1], 1e-9);
  EXPECT_LT(jump[2], 1e-8);
}

TEST(CurvatureSpline, ConstantBeyondTheEnds) {
  const Road road = wiggly_road();
  const CurvatureSample before = road.curvature(-5.0), after = road.curvature(road.length() + 5.0);
  EXPECT_DOUBLE_EQ(before.kappa, road.curvature(0.0).kappa);
  EXPECT_DOUBLE_EQ(after.kappa, road.curvature(road.length()).kappa);
  EXPECT_EQ(before.dkappa, 0.0);
  EXPECT_EQ(after.ddkappa, 0.0);
  EXPECT_TRUE(std::isnan(road.curvature(NAN).kappa));
}

// The exact maximum is never below a dense sampling and exceeds it only by what
// the sampling misses between its points.
TEST(CurvatureSpline, MaxAbsCurvatureIsExact) {
  const Road road = wiggly_road();
  std::mt19937 random(11);
  std::uniform_real_distribution<double> where(-10.0, road.length() + 10.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double s0 = where(random), s1 = where(random);
    const double lo = std::clamp(std::min(s0, s1), 0.0, road.length());
    const double hi = std::clamp(std::max(s0, s1), 0.0, road.length());
    double sampled = std::abs(road.curvature(lo).kappa);
    for (double s = lo; s < hi; s += 1e-3) sampled = std::max(sampled, std::abs(road.curvature(s).kappa));
    sampled = std::max(sampled, std::abs(road.curvature(hi).kappa));
    const double exact = road.max_abs_curvature(s0, s1);
    ASSERT_GE(exact, sampled - 1e-15) << s0 << " " << s1;
    ASSERT_LE(exact, sampled + 1e-8) << s0 << " " << s1;
  }
  EXPECT_NEAR(road.max_abs_curvature(0, road.length()), 0.08, 0.08 * 0.02);
}

// Hot-path cost: curvature() and max_abs_curvature() over a long road.
TEST(CurvatureSpline, FastEnoughForTheController) {
  const auto points = test::circle_points(300.0, 5000.0, 2.0);
  const Road road = Road::from_polyline(points);
  constexpr int kCalls = 1'000'000;
  double sink = 0.0;
  auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kCalls; ++i) sink += road.curvature((i % 4999) * 1.0001).dkappa;
  const double per_curvature = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / kCalls;
  start = std::chrono::steady_clock::now();
  for (int i = 0; i < 10'000; ++i) sink += road.max_abs_curvature(i * 0.4, i * 0.4 + 300.0);
  const double per_max = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 10'000;
  std::cout << "curvature(): " << per_curvature * 1e9 << " ns, max_abs_curvature(300 m): " << per_max * 1e9
            << " ns (" << sink << ")\n";
#ifdef NDEBUG  // timings mean nothing in debug or sanitizer builds
  EXPECT_LT(per_curvature, 1e-6);  // generous: the build machine is shared
  EXPECT_LT(per_max, 2e-5);
#endif
}

TEST(StepProfile, HoldsEachValueFromItsStart) {
  StepProfile<double> profile;
  profile.set_from(0.0, 10.0);
  profile.set_from(5.0, 10.0);  // no change: not stored
  profile.set_from(8.0, 20.0);
  profile.set_from(8.0, 25.0);  // same start: the later wins
  profile.set_from(12.0, 30.0);
  EXPECT_EQ(profile.size(), 3u);
  EXPECT_EQ(profile.at(-1.0), 10.0);
  EXPECT_EQ(profile.at(7.99), 10.0);
  EXPECT_EQ(profile.at(8.0), 25.0);
  EXPECT_EQ(profile.at(100.0), 30.0);
  profile.drop_before(9.0);
  EXPECT_EQ(profile.size(), 2u);
  EXPECT_EQ(profile.at(9.0), 25.0);
  EXPECT_EQ(profile.at(12.0), 30.0);
}

}  // namespace
}  // namespace advroad
