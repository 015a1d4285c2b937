// Theorem 1 and the steering-rate proposition, checked on sampled states.
#include <gtest/gtest.h>

#include <random>

#include "model/curvilinear.hpp"
#include "model/error.hpp"
#include "safeset/discriminating_domain.hpp"

using namespace advroad;

namespace {

DiscriminatingDomain paper_domain(double kmax) {
  DiscriminatingDomain dd;
  dd.lane = {1.25, 1.25};
  dd.kmax = kmax;
  return dd;
}

PathState<double> trapezoid_from(const PathState<double>& x, const Input<double>& u, double kappa, double L, double ts) {
  // For a stationary (d, mu, v) the implicit step is explicit: s advances uniformly.
  const PathState<double> f = path_rate(x, u, kappa, L);
  return {x.s + ts * f.s, x.d, x.mu, x.v};
}

}  // namespace

TEST(DiscriminatingDomain, KmaxBoundIsAbout023) {
  const VehicleParams car;
  const double bound = dd_kmax_bound(car, {1.25, 1.25});
  EXPECT_NEAR(bound, std::tan(0.6) / (2.68 + 0.3415 * std::tan(0.6)), 1e-12);
  EXPECT_GT(bound, 0.22);
  EXPECT_LT(bound, 0.24);
}

TEST(DiscriminatingDomain, SteadyStatePolicyIsAdmissibleAndStationary) {
  const VehicleParams car;
  std::mt19937 rng(7);
  for (double kmax : {0.001, 0.01, 0.05, 0.1, 0.2}) {
    const DiscriminatingDomain dd = paper_domain(kmax);
    std::uniform_real_distribution<double> d_dist(dd.d_min(), dd.d_max()), unit(0.0, 1.0);
    for (int sample = 0; sample < 200; ++sample) {
      const double d = d_dist(rng);
      const ReducedState<double> z{d, 0.0, unit(rng) * dd.speed_bound(d)};
      ASSERT_TRUE(dd.contains(z));
      for (int k = 0; k <= 10; ++k) {
        const double kappa = -kmax + k * (2 * kmax) / 10;
        const Input<double> u = steady_state_policy(z.d, kappa, car);
        EXPECT_LE(std::abs(u.delta), car.delta_max + 1e-12);
        const double lat = lateral_accel(z.v, u.delta, car.wheelbase);
        EXPECT_LE(lat * lat + u.a * u.a, car.a_comb_max * car.a_comb_max * (1 + 1e-12)) << "kmax " << kmax << " v " << z.v;
        // Continuous dynamics stationary, hence both integrators keep the state.
        const ReducedState<double> rate = reduced_rate(z, u, kappa, car.wheelbase);
        EXPECT_NEAR(rate.d, 0.0, 1e-15);
        EXPECT_NEAR(rate.mu, 0.0, 1e-12);
        const ReducedState<double> next = rk4_step(z, u, kappa, car.wheelbase, 0.2);
        EXPECT_NEAR(next.d, z.d, 1e-12);
        EXPECT_NEAR(next.mu, 0.0, 1e-12);
        EXPECT_NEAR(next.v, z.v, 1e-12);
        const PathState<double> x{3.0, z.d, z.mu, z.v};
        const PathState<double> x_next = trapezoid_from(x, u, kappa, car.wheelbase, 0.05);
        const PathState<double> r = trapezoid_residual(x, x_next, u, kappa, kappa, car.wheelbase, 0.05);
        EXPECT_NEAR(r.d, 0.0, 1e-12);
        EXPECT_NEAR(r.mu, 0.0, 1e-12);
        EXPECT_NEAR(r.v, 0.0, 1e-12);
        EXPECT_NEAR(r.s, 0.0, 1e-12);
      }
    }
  }
}

TEST(DiscriminatingDomain, SpeedBoundMatchesLateralAccelerationLimit) {
  const VehicleParams car;
  const DiscriminatingDomain dd = paper_domain(0.02);
  // At the speed bound the policy for the worst curvature uses exactly a_max.
  for (double d : {dd.d_min(), 0.0, dd.d_max()}) {
    const double v = dd.speed_bound(d);
    const double worst = d > 0 ? dd.kmax : -dd.kmax;  // 1 - d kappa smallest
    const Input<double> u = steady_state_policy(d, worst, car);
    EXPECT_NEAR(std::abs(lateral_accel(v, u.delta, car.wheelbase)), car.a_comb_max, 1e-9);
  }
  EXPECT_DOUBLE_EQ(dd_speed_bound(0.1, 0.0, 22.0, car), 22.0);
  EXPECT_DOUBLE_EQ(dd_speed_bound(0.0, 0.001, 22.0, car), 22.0);
}

TEST(DiscriminatingDomain, SteeringRatePropositionHoldsOnSampledCurvatureSequences) {
  const VehicleParams car;
  const LaneWidths lane{1.25, 1.25};
  std::mt19937 rng(11);
  for (double kmax : {0.01, 0.05, 0.1}) {
    for (double d_delta : {0.005, 0.02, 0.05}) {
      const double rate = dd_curvature_rate_bound(d_delta, kmax, car, lane);
      const DiscriminatingDomain dd = paper_domain(kmax);
      std::uniform_real_distribution<double> d_dist(dd.d_min(), dd.d_max()), step(-rate, rate);
      for (int seq = 0; seq < 50; ++seq) {
        const double d = d_dist(rng);
        double kappa = std::uniform_real_distribution<double>(-kmax, kmax)(rng);
        double delta = steady_state_policy(d, kappa, car).delta;
        for (int k = 0; k < 200; ++k) {
          kappa = std::clamp(kappa + step(rng), -kmax, kmax);
          const double next = steady_state_policy(d, kappa, car).delta;
          ASSERT_LE(std::abs(next - delta), d_delta * (1 + 1e-9));
          delta = next;
        }
      }
    }
  }
}

TEST(DiscriminatingDomain, PrintedSteeringRateBoundCanBeExceeded) {
  // At the lane edge with kappa sweeping across the full range in steps of the
  // printed bound, the steering change exceeds d_delta: why we use the corrected one.
  const VehicleParams car;
  const LaneWidths lane{1.25, 1.25};
  const double kmax = 0.01, d_delta = 0.005, d = lane.left - car.half_width();
  const double printed = dd_curvature_rate_bound_as_printed(d_delta, kmax, car, lane);
  double worst = 0;
  for (double kappa = -kmax; kappa + printed <= kmax; kappa += printed / 7)
    worst = std::max(worst, steady_state_policy(d, kappa + printed, car).delta - steady_state_policy(d, kappa, car).delta);
  EXPECT_GT(worst, d_delta);
  EXPECT_LT(dd_curvature_rate_bound(d_delta, kmax, car, lane), printed);
}

TEST(DiscriminatingDomain, MembershipRejectsHeadingAndSpeed) {
  const DiscriminatingDomain dd = paper_domain(0.05);
  EXPECT_FALSE(dd.contains({0.0, 0.01, 1.0}));
  EXPECT_TRUE(dd.contains({0.0, 0.01, 1.0}, 0.02));
  EXPECT_FALSE(dd.contains({0.0, 0.0, dd.speed_bound(0.0) + 0.1}));
  EXPECT_FALSE(dd.contains({dd.d_max() + 0.01, 0.0, 1.0}));
  EXPECT_FALSE(dd.contains({0.0, 0.0, -0.1}));
}

TEST(DiscriminatingDomain, BadParametersAreRejected) {
  const VehicleParams car;
  EXPECT_THROW(check_dd_parameters(0.0, car, {1.25, 1.25}), InputError);
  EXPECT_THROW(check_dd_parameters(-0.1, car, {1.25, 1.25}), InputError);
  EXPECT_THROW(check_dd_parameters(0.3, car, {1.25, 1.25}), InputError);
  EXPECT_THROW(check_dd_parameters(0.1, car, {0.8, 1.25}), InputError);
  EXPECT_NO_THROW(check_dd_parameters(0.1, car, {1.25, 1.25}));
}
