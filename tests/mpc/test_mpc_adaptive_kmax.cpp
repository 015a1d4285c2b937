// Algorithm 1 (look-ahead window) and the kmax smoothing rules.
#include <gtest/gtest.h>

#include "mpc/adaptive_kmax.hpp"
#include "mpc_test_support.hpp"

namespace advroad {
namespace {

TEST(AdaptiveKmax, LookaheadWindowIsAlgorithmOne) {
  // t_stop = 10 / 1.6 = 6.25 s, s_stop = 0.5 * 1.6 * 6.25^2 + 10 * 6.25 = 93.75 m.
  const LookaheadWindow w = kmax_lookahead(100.0, 10.0, 1.6, 1.5);
  EXPECT_DOUBLE_EQ(w.begin, 100.0);
  EXPECT_DOUBLE_EQ(w.end, 100.0 + 1.5 * 93.75);
  const LookaheadWindow standstill = kmax_lookahead(5.0, 0.0, 1.6, 1.5);
  EXPECT_DOUBLE_EQ(standstill.end, 5.0);
}

TEST(AdaptiveKmax, ColdWindowCoversEveryReachableTerminalWindow) {
  const LookaheadWindow cold = kmax_lookahead_cold(0.0, 5.0, 2.0, 1.6, 35.0, 1.5);
  // Fastest terminal state: v = 5 + 3.2, s <= 8.2 * 2.
  const LookaheadWindow fastest = kmax_lookahead(8.2 * 2.0, 8.2, 1.6, 1.5);
  EXPECT_LE(cold.begin, 0.0);
  EXPECT_GE(cold.end, fastest.end - 1e-9);
}

TEST(AdaptiveKmax, OneSidedRisesAtOnceAndDecaysInQuanta) {
  AdaptiveKmaxConfig c;
  c.lambda = 0.1;
  c.decay_quantum = 0.05;
  KmaxFilter f(c);
  EXPECT_DOUBLE_EQ(f.update(0.01), 0.01);
  EXPECT_DOUBLE_EQ(f.update(0.03), 0.03);  // immediately
  double used = 0.03;
  int changes = 0;
  for (int i = 0; i < 200; ++i) {
    const double next = f.update(0.0);
    EXPECT_GE(next, f.smoothed() - 1e-15);  // never below the smoothed value
    EXPECT_LE(next, used + 1e-15);          // only decays
    if (next < used) {
      EXPECT_LT(next, 0.95 * used + 1e-15);  // in steps of at least the quantum
      ++changes;
    }
    used = next;
  }
  EXPECT_LT(used, 1e-4);
  EXPECT_GT(changes, 10);
}

TEST(AdaptiveKmax, PaperSmoothingRisesGradually) {
  AdaptiveKmaxConfig c;
  c.lambda = 0.1;
  c.smoothing = KmaxSmoothing::paper;
  c.decay_quantum = 0.0;
  KmaxFilter f(c);
  f.update(0.01);
  EXPECT_NEAR(f.update(0.03), 0.9 * 0.01 + 0.1 * 0.03, 1e-15);
}

TEST(AdaptiveKmax, MinSpeedLimitSeesZonesInTheWindow) {
  mpc_test::SegmentRoad road({{1000.0, 0.0}}, 10.0, 20.0);
  road.add_speed_zone(300.0, 12.0);
  road.add_speed_zone(320.0, 20.0);
  EXPECT_DOUBLE_EQ(min_speed_limit(road, {0.0, 250.0}, 1.0), 20.0);
  EXPECT_DOUBLE_EQ(min_speed_limit(road, {0.0, 310.0}, 1.0), 12.0);
  EXPECT_DOUBLE_EQ(min_speed_limit(road, {305.0, 306.0}, 1.0), 12.0);
}

}  // namespace
}  // namespace advroad
