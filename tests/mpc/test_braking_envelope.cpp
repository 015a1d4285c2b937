// dd-envelope (SPEC section 8.1): the braking envelope's backward pass on its own, its
// smooth under-approximation, and the look-ahead the plugin loads. Its rows in the NLP:
// test_envelope_nlp.cpp; closed loops that stop behind an obstacle:
// test_envelope_closed_loop.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <string_view>

#include "model/error.hpp"
#include "mpc/backup_tracker.hpp"
#include "mpc/braking_envelope.hpp"
#include "mpc/controller.hpp"
#include "mpc/lookahead.hpp"
#include "mpc/nlp.hpp"
#include "mpc/terminal_set.hpp"
#include "ipopt_derivative_report.hpp"
#include "mpc_test_support.hpp"
#include "road/road.hpp"  // RoadOptions

namespace advroad {
namespace {

using mpc::BrakingEnvelope;
using mpc::EnvelopeInput;
using mpc_test::SegmentRoad;

constexpr double kAPlan = 1.44;  // 0.9 * 1.6

EnvelopeInput input_on(const RoadView& road, double s_known, double d_max = 0.3) {
  EnvelopeInput in;
  in.road = &road;
  in.s_begin = 0.0;
  in.s_known = s_known;
  in.a_max = kAPlan;
  in.d_max = d_max;
  in.v_bar = 35.0;
  return in;
}

TEST(BrakingEnvelope, OnAStraightItIsTheStoppingProfile) {
  const SegmentRoad road({{500.0, 0.0}}, 10.0, 30.0);
  const BrakingEnvelope env = BrakingEnvelope::compute(input_on(road, 200.0));
  ASSERT_EQ(env.grid_points(), 201);
  for (int i = 0; i < env.grid_points(); ++i) {
    const double s = env.grid_s(i);
    EXPECT_NEAR(env.grid_value(i), std::min(30.0, std::sqrt(2.0 * kAPlan * (200.0 - s))), 1e-9) << "s " << s;
  }
  EXPECT_EQ(env.stop_by(), 200.0);
  // Braking from V itself ends at the known road's end.
  EXPECT_NEAR(env.stop_position(100.0, env.grid_value(100)), 200.0, 1e-6);
}

TEST(BrakingEnvelope, ABendCapsItAndBrakingForItStartsEarlier) {
  const double d_max = 0.3, k = 1.0 / 30.0;
  const auto road = mpc_test::straight_then_bend(100.0, 30.0, 1.2, 300.0, 30.0);
  const BrakingEnvelope env = BrakingEnvelope::compute(input_on(road, 400.0, d_max));
  const double cap = std::sqrt(kAPlan * (1.0 - d_max * k) / k);
  for (int i = 0; i < env.grid_points(); ++i) {
    const double s = env.grid_s(i);
    if (s >= 105.0 && s <= 131.0) {
      EXPECT_LE(env.grid_value(i), cap + 1e-12) << "s " << s;
    }
    // Before the bend (its curvature is full from 105 m): no faster than braking to the cap there.
    if (s <= 105.0) {
      EXPECT_LE(env.grid_value(i), std::sqrt(cap * cap + 2.0 * kAPlan * (105.0 - s)) + 1e-9);
    }
  }
  EXPECT_NEAR(env.grid_at(120.0), cap, 1e-9);  // inside the bend the cap itself
  EXPECT_GT(env.grid_at(0.0), 17.0);           // far before it much faster
}

TEST(BrakingEnvelope, AnObstacleZeroesItAndBoundsTheStop) {
  const SegmentRoad road({{500.0, 0.0}}, 10.0, 30.0);
  EnvelopeInput in = input_on(road, 400.0);
  const std::vector<double> obstacles{-20.0, 150.5, 300.0};  // the first is behind
  in.obstacles_s = obstacles;
  const BrakingEnvelope env = BrakingEnvelope::compute(in);
  EXPECT_EQ(env.stop_by(), 150.5);
  for (int i = 0; i < env.grid_points(); ++i)
    EXPECT_LE(env.grid_value(i), std::sqrt(2.0 * kAPlan * std::max(0.0, 150.5 - env.grid_s(i))) + 1e-9);
  EXPECT_EQ(env.smooth(150.0), 0.0);
  EXPECT_EQ(env.smooth(200.0), 0.0);
  EXPECT_GT(env.smooth(100.0), 10.0);
}

// The smooth envelope falls to 0 for good at rest_from, a little before the stop (the
// minimum over the spline's supports spreads the stop's V = 0 back): a terminal state
// beyond it must be at rest.
TEST(BrakingEnvelope, RestFromIsWhereTheSmoothEnvelopeStaysZero) {
  const SegmentRoad road({{500.0, 0.0}}, 10.0, 30.0);
  EnvelopeInput in = input_on(road, 400.0);
  const std::vector<double> obstacles{150.5};
  in.obstacles_s = obstacles;
  const BrakingEnvelope env = BrakingEnvelope::compute(in);
  EXPECT_LE(env.rest_from(), env.stop_by());
  EXPECT_GT(env.rest_from(), env.stop_by() - 3.0 * in.spacing);
  for (double ds = 0.0; ds <= 10.0; ds += 0.25) EXPECT_EQ(env.smooth_sq(env.rest_from() + ds), 0.0) << ds;
  EXPECT_GT(env.smooth_sq(env.rest_from() - 0.05), 0.0);

  in.obstacles_s = {};
  in.beyond = BeyondKnown::adversarial_road;
  EXPECT_TRUE(std::isinf(BrakingEnvelope::compute(in).rest_from()));
}

TEST(BrakingEnvelope, AdversarialRoadBeyondEndsAtTheZddSpeedOfKmaxUnknown) {
  const SegmentRoad road({{500.0, 0.0}}, 10.0, 30.0);
  EnvelopeInput in = input_on(road, 200.0);
  in.beyond = BeyondKnown::adversarial_road;
  in.kmax_unknown = 0.2;
  const BrakingEnvelope env = BrakingEnvelope::compute(in);
  const double v_end = std::sqrt(kAPlan * (1.0 - 0.3 * 0.2) / 0.2);
  EXPECT_NEAR(env.grid_value(env.grid_points() - 1), v_end, 1e-12);
  EXPECT_NEAR(env.grid_value(100), std::sqrt(v_end * v_end + 2.0 * kAPlan * 100.0), 1e-9);
  EXPECT_TRUE(std::isinf(env.stop_by()));
}

// Open beyond s_known (the inner nodes' bound of the bends and limits): nothing there
// binds, so V is the known road's caps and what braking for them needs, never a stop.
TEST(BrakingEnvelope, OpenBeyondIsTheCapsOfTheKnownRoadAlone) {
  const auto road = mpc_test::straight_then_bend(100.0, 25.0, 1.2, 300.0, 20.0);
  EnvelopeInput in = input_on(road, 120.0);
  in.beyond = BeyondKnown::open;
  in.kmax_unknown = 0.0;  // not read: an open road assumes no curvature
  const BrakingEnvelope env = BrakingEnvelope::compute(in);
  EXPECT_TRUE(std::isinf(env.stop_by()));
  EXPECT_TRUE(std::isinf(env.rest_from()));
  const double bend_cap = std::sqrt(kAPlan * (1.0 - 0.3 / 25.0) * 25.0);
  EXPECT_NEAR(env.grid_value(env.grid_points() - 1), bend_cap, 1e-9);
  // Before the bend: braking for it, below the limit, falling towards it.
  EXPECT_LT(env.grid_value(0), 20.0);
  for (int i = 1; i < env.grid_points(); ++i) EXPECT_LE(env.grid_value(i), env.grid_value(i - 1) + 1e-12) << i;

  const SegmentRoad straight({{500.0, 0.0}}, 10.0, 30.0);
  EnvelopeInput on_straight = input_on(straight, 200.0);
  on_straight.beyond = BeyondKnown::open;
  const BrakingEnvelope flat = BrakingEnvelope::compute(on_straight);
  for (int i = 0; i < flat.grid_points(); ++i) EXPECT_EQ(flat.grid_value(i), 30.0) << i;
}

// The smooth envelope never lies above the grid values: on [s_i, s_{i+1}] it is below
// both; on the approach to the bend (braking, V falls by < 0.5 m/s per metre) it lags
// them by about two grid spacings of braking.
TEST(BrakingEnvelope, SmoothEnvelopeNeverExceedsTheGridValues) {
  const auto road = mpc_test::straight_then_bend(100.0, 25.0, 1.2, 300.0, 20.0);
  for (double spacing : {1.0, 0.5, 0.37}) {
    EnvelopeInput in = input_on(road, 350.0);
    in.spacing = spacing;
    const std::vector<double> obstacles{260.0};
    in.obstacles_s = obstacles;
    const BrakingEnvelope env = BrakingEnvelope::compute(in);
    double worst_gap = 0.0;
    for (int i = 0; i + 1 < env.grid_points(); ++i) {
      const double bound = std::min(env.grid_value(i), env.grid_value(i + 1));
      for (double t = 0.0; t <= 1.0; t += 0.125) {
        const double s = env.grid_s(i) + t * spacing;
        EXPECT_LE(env.smooth(s), bound + 1e-12) << "spacing " << spacing << " s " << s;
        EXPECT_GE(env.smooth(s), -1e-12);
        if (env.grid_s(i) < 90.0) worst_gap = std::max(worst_gap, bound - env.smooth(s));
      }
    }
    EXPECT_LT(worst_gap, 0.5) << "spacing " << spacing;
  }
}

// The smooth envelope is one the backup can follow: braking at the rate U(v) leaves
// keeps v^2 below it, d(V_s^2)/ds >= -2 b (on a straight b = a_max), up to the stop.
TEST(BrakingEnvelope, SmoothEnvelopeCanBeFollowedByBraking) {
  const SegmentRoad road({{500.0, 0.0}}, 10.0, 20.0);
  EnvelopeInput in = input_on(road, 400.0);
  const std::vector<double> obstacles{180.3};
  in.obstacles_s = obstacles;
  const BrakingEnvelope env = BrakingEnvelope::compute(in);
  for (double s = 0.0; s < 185.0; s += 0.05) {
    const double slope = (env.smooth_sq(s + 1e-4) - env.smooth_sq(s - 1e-4)) / 2e-4;
    EXPECT_GE(slope, -2.0 * kAPlan - 1e-6) << "s " << s;
  }
  EXPECT_GT(env.smooth(175.0), 2.0);  // it reaches the stop within a few spacings
}

// The braking the envelope grants the backup at s and speed v: what U(v) leaves at the
// band's d_max, less the reserve (1 - f) a_max.
double backup_brake(const RoadView& road, double s, double v, const EnvelopeInput& in) {
  const double k = std::abs(road.curvature(s).kappa);
  const double a_lat = v * v * k / (1.0 - in.d_max * k);
  return mpc::envelope_backup_brake(a_lat, in.a_max, in.brake_fraction);
}

// The fallback's law brakes at least at the rate the envelope grants its backup, at
// every speed and curvature (at the same lateral acceleration; the envelope's is
// taken at the band's d_max >= |d|, which only lowers its rate further): the
// condition under which the envelope's argument covers the fallback.
TEST(BrakingEnvelope, TheFallbackBrakesAtLeastAtTheEnvelopesRate) {
  const VehicleParams car;
  const double a_plan = planning_car(car, MpcConfig{}).a_comb_max;
  for (double f : {0.5, 0.8, 1.0}) {
    const mpc::BackupTracker tracker(car, BackupConfig{}, a_plan, f, 0.05);
    for (double v = 0.0; v <= 30.0; v += 0.25) {
      for (double kappa = 0.0; kappa <= 0.2; kappa += 0.0025) {
        const PathState<double> x{0.0, 0.0, 0.0, v};
        const double a_lat = v * v * kappa;
        EXPECT_GE(tracker.braking(x, kappa), mpc::envelope_backup_brake(a_lat, a_plan, f) - 1e-12)
            << "f " << f << " v " << v << " kappa " << kappa;
      }
    }
  }
}

// The smooth envelope is one the backup can follow in bends as well: from v = V_s(s),
// braking at the rate the envelope grants at s keeps v^2 below it,
// d(V_s^2)/ds >= -2 b(s, V_s(s)).
// The hard case is braking for a tight bend while the car leaves a milder one at the
// lateral limit: there b grows quickly along s, and a smoothing that looks a few
// spacings ahead takes its slope from where more braking is left than at s.
TEST(BrakingEnvelope, SmoothEnvelopeCanBeFollowedByBrakingInBends) {
  // A bend of R = 333 m left at 80 km/h (near its lateral limit), then a straight and
  // the country road's tight turn.
  const SegmentRoad road({{100.0, 0.0}, {120.0, -0.003}, {70.0, 0.0}, {60.0, 0.04}, {200.0, 0.0}}, 20.0, 22.22, {1.5, 1.5});
  for (double fraction : {1.0, 0.8}) {
    EnvelopeInput in = input_on(road, 520.0, 0.5915);
    in.brake_fraction = fraction;
    const BrakingEnvelope env = BrakingEnvelope::compute(in);
    double worst = 0.0, worst_s = 0.0;
    for (double s = 1.0; s < 515.0; s += 0.05) {
      const double slope = (env.smooth_sq(s + 1e-5) - env.smooth_sq(s - 1e-5)) / 2e-5;
      const double shortfall = -2.0 * backup_brake(road, s, env.smooth(s), in) - slope;
      if (shortfall > worst) worst = shortfall, worst_s = s;
    }
    EXPECT_LE(worst, 1e-6) << "brake fraction " << fraction << ": at s " << worst_s;
  }
}

// Two consecutive steps of the controller on a road known to its end (the country road's
// case): the car 1.1 m further on, the known road's end 1.1 m further. The grids
// coincide (anchored at s = 0) and the new envelope is nowhere below the old one.
TEST(BrakingEnvelope, TheNextStepsEnvelopeIsNotLowerOnTheOverlap) {
  const SegmentRoad road({{100.0, 0.0}, {120.0, -0.003}, {70.0, 0.0}, {60.0, 0.04}, {800.0, 0.0}}, 20.0, 22.22, {1.5, 1.5});
  for (double s0 = 3.7; s0 < 300.0; s0 += 1.11) {
    EnvelopeInput now = input_on(road, s0 + 450.3, 0.5915), next = input_on(road, s0 + 1.11 + 450.3, 0.5915);
    now.s_begin = s0;
    next.s_begin = s0 + 1.11;
    now.brake_fraction = next.brake_fraction = 0.8;
    const BrakingEnvelope a = BrakingEnvelope::compute(now), b = BrakingEnvelope::compute(next);
    for (double s = next.s_begin + 5.0; s < a.grid_s(a.grid_points() - 1); s += 0.1)
      ASSERT_GE(b.smooth_sq(s), a.smooth_sq(s) - 1e-9) << "car at " << s0 << ", s " << s;
  }
}

// More known road never lowers the envelope (the grids coincide: anchored at s = 0).
TEST(BrakingEnvelope, MoreKnownRoadNeverLowersIt) {
  const auto road = mpc_test::straight_then_bend(150.0, 30.0, 1.0, 300.0, 25.0);
  EnvelopeInput near = input_on(road, 140.3), far = input_on(road, 260.8);
  near.s_begin = far.s_begin = 12.4;
  const BrakingEnvelope a = BrakingEnvelope::compute(near), b = BrakingEnvelope::compute(far);
  for (int i = 0; i < a.grid_points(); ++i) {
    ASSERT_EQ(a.grid_s(i), b.grid_s(i));
    EXPECT_LE(a.grid_value(i), b.grid_value(i) + 1e-12);
    EXPECT_LE(a.smooth(a.grid_s(i) + 0.3), b.smooth(a.grid_s(i) + 0.3) + 1e-12);
  }
}

// The look-ahead the plugin loads (with the planning a_max): the settled part always
// exceeds the horizon's reach plus the stopping distance at the top speed, and the
// known road Algorithm 1's window.
TEST(RoadLookahead, ExceedsTheReachPlusTheStoppingDistance) {
  const double a_plan = planning_car(VehicleParams{}, MpcConfig{}).a_comb_max;
  const double factor = MpcConfig{}.adaptive_kmax.stop_distance_factor;
  const double refit = RoadOptions{}.refit_length;
  for (double horizon : {2.0, 9.0, 14.0}) {
    for (double v = 0.0; v <= 35.0; v += 0.1) {
      const double ahead = road_lookahead_m(v, horizon, a_plan, factor);
      EXPECT_GT(ahead - refit, v * horizon + v * v / (2.0 * a_plan)) << "v " << v << " T " << horizon;
      EXPECT_GT(ahead, v * horizon + factor * 1.5 * v * v / a_plan) << "v " << v << " T " << horizon;
    }
  }
}

}  // namespace
}  // namespace advroad
