// dd-envelope (SPEC section 8.1): the braking envelope's backward pass on its own, its
// smooth under-approximation, its row's derivatives through the assembler and Ipopt's
// checker, closed loops that stop behind a fixed obstacle, and the look-ahead the
// plugin loads.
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

// The row v_{N+1}^2 - V_s^2(s_{N+1}) <= 0 through the assembler, on a stretch where V varies
// with s (braking for a bend), against central differences.
// dd-envelope's NLP of N stages through the generic assembler on `road`, lanes of 1.6 m
// left and 1.7 m right at every node, no terminal choice applied yet; `config` must
// outlive it.
struct EnvelopeNlp {
  std::unique_ptr<mpc::TerminalSet> set;
  Ipopt::SmartPtr<mpc::PathFollowingNlp> nlp;
};

EnvelopeNlp envelope_nlp(int N, const MpcConfig& config, const RoadView& road) {
  const VehicleParams car;
  EnvelopeNlp e;
  e.set = mpc::make_terminal_set("dd-envelope", {&config, car, planning_car(car, config), nullptr});
  e.nlp = new mpc::PathFollowingNlp(N, 0.05, car, config.weights, e.set->constraint_pieces(), nullptr);
  auto& data = e.nlp->data();
  data.road = &road;
  for (auto& lane : data.lanes) lane = {1.6, 1.7};
  return e;
}

TEST(EnvelopeTerminal, RowDerivativesMatchCentralDifferencesThroughTheAssembler) {
  constexpr int N = 3;
  MpcConfig config;
  const auto road = mpc_test::straight_then_bend(14.0, 10.0, 1.0, 100.0, 12.0);
  const EnvelopeNlp envelope = envelope_nlp(N, config, road);
  const auto& set = envelope.set;
  const auto& nlp = envelope.nlp;
  auto& data = nlp->data();
  mpc::TerminalContext ctx;
  ctx.measured = {5.0, 0.0, 0.0, 6.0};
  ctx.road = &road;
  set->apply(set->choose(ctx), data);
  Ipopt::Index n, m, nj, nh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp->get_nlp_info(n, m, nj, nh, style);
  const auto owner = nlp->row_owner(nlp->layout().num_rows() - 1);  // the full layout's last row (m: the rows Ipopt sees)
  ASSERT_GE(owner.piece, 0);
  EXPECT_STREQ(nlp->piece(owner.piece).name(), "envelope-row");

  std::vector<Ipopt::Index> jr(nj), jc(nj), hr(nh), hc(nh);
  nlp->eval_jac_g(n, nullptr, false, m, nj, jr.data(), jc.data(), nullptr);
  nlp->eval_h(n, nullptr, false, 1.0, m, nullptr, false, nh, hr.data(), hc.data(), nullptr);
  const auto& L = nlp->layout();
  const int s_col = L.var(N + 1, mpc::kS), v_col = L.var(N + 1, mpc::kV);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double s_end : {7.3, 8.9, 10.2, 11.55}) {
    std::vector<double> x(n);
    for (int k = 0; k <= N + 1; ++k) {
      x[L.var(k, mpc::kS)] = 5.0 + (s_end - 5.0) * k / (N + 1);
      x[L.var(k, mpc::kD)] = 0.3 * u(rng);
      x[L.var(k, mpc::kMu)] = 0.1 * u(rng);
      x[L.var(k, mpc::kV)] = 6.0 + u(rng);
      if (k <= N) x[L.var(k, mpc::kDelta)] = 0.1 * u(rng), x[L.var(k, mpc::kA)] = u(rng);
    }
    std::vector<double> lambda(m, 0.0);
    lambda[m - 1] = 0.7;
    auto row_value = [&](const std::vector<double>& at) {
      std::vector<double> g(m);
      nlp->eval_g(n, at.data(), true, m, g.data());
      return g[m - 1];
    };
    auto jacobian_row = [&](const std::vector<double>& at) {
      std::vector<double> values(nj), row(n, 0.0);
      nlp->eval_jac_g(n, at.data(), true, m, nj, nullptr, nullptr, values.data());
      for (int e = 0; e < nj; ++e)
        if (jr[e] == m - 1) row[jc[e]] += values[e];
      return row;
    };
    std::vector<double> hv(nh);
    nlp->eval_h(n, x.data(), true, 0.0, m, lambda.data(), true, nh, nullptr, nullptr, hv.data());
    double h_ss = 0.0;
    for (int e = 0; e < nh; ++e)
      if (hr[e] == s_col && hc[e] == s_col) h_ss += hv[e];
    const std::vector<double> row = jacobian_row(x);
    const double h = 1e-6;
    std::vector<double> xp = x, xm = x;
    xp[s_col] += h;
    xm[s_col] -= h;
    EXPECT_NEAR(row[s_col], (row_value(xp) - row_value(xm)) / (2 * h), 1e-6) << "s " << s_end;
    EXPECT_NEAR(row[v_col], 2.0 * x[v_col], 1e-12);
    EXPECT_NEAR(h_ss, lambda[m - 1] * (jacobian_row(xp)[s_col] - jacobian_row(xm)[s_col]) / (2 * h), 1e-4)
        << "s " << s_end;
    EXPECT_GT(row[s_col], 0.0) << "s " << s_end;  // V falls towards the bend: the row grows with s
  }
}

// The stop line of the inner nodes, v_{k+1}^2 - 2 b (stop_by - s_{k+1}) <= e_0
// (envelope_stop_piece.hpp), through the assembler near a road's end, where the
// screening keeps its rows: its Jacobian and Hessian against central differences, its
// bound e_0 for a measured state above the line, and its rows left out far from a stop.
TEST(EnvelopeTerminal, StopLineRowsMatchCentralDifferencesThroughTheAssembler) {
  constexpr int N = 10;
  MpcConfig config;
  config.envelope.inner_stop_line = true;
  const SegmentRoad road({{60.0, 0.0}}, 10.0, 12.0);
  const EnvelopeNlp envelope = envelope_nlp(N, config, road);
  const auto& set = envelope.set;
  const auto& nlp = envelope.nlp;
  auto& data = nlp->data();
  mpc::TerminalContext ctx;
  ctx.measured = {30.0, 0.0, 0.0, 8.0};
  ctx.road = &road;
  set->apply(set->choose(ctx), data);
  data.x0 = ctx.measured;
  const double b = config.feasibility_brake_fraction * planning_car(VehicleParams{}, config).a_comb_max;
  EXPECT_DOUBLE_EQ(data.stop_line_s, 60.0);
  EXPECT_DOUBLE_EQ(data.stop_line_brake, b);
  nlp->screen_envelope_stop_rows();
  Ipopt::Index n, m, nj, nh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp->get_nlp_info(n, m, nj, nh, style);
  // The stop rows Ipopt sees, by their index among the active rows, and their nodes.
  const auto& L = nlp->layout();
  std::vector<std::pair<int, int>> rows;  // (active row, node)
  for (int full = 0, active = 0; full < L.num_rows(); ++full) {
    if (!nlp->row_active(full)) continue;
    const auto owner = nlp->row_owner(full);
    if (std::string_view(nlp->piece(owner.piece).name()) == "envelope-stop") rows.push_back({active, owner.instance + 1});
    ++active;
  }
  ASSERT_EQ(static_cast<int>(rows.size()), N);  // nodes 1..N, not N+1

  std::vector<Ipopt::Index> jr(nj), jc(nj), hr(nh), hc(nh);
  nlp->eval_jac_g(n, nullptr, false, m, nj, jr.data(), jc.data(), nullptr);
  nlp->eval_h(n, nullptr, false, 1.0, m, nullptr, false, nh, hr.data(), hc.data(), nullptr);
  std::vector<double> g_lower(m), g_upper(m), x_lower(n), x_upper(n);
  nlp->get_bounds_info(n, x_lower.data(), x_upper.data(), m, g_lower.data(), g_upper.data());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(n);
  for (int k = 0; k <= N + 1; ++k) {
    x[L.var(k, mpc::kS)] = 30.0 + 0.45 * k + 0.1 * u(rng);
    x[L.var(k, mpc::kD)] = 0.3 * u(rng);
    x[L.var(k, mpc::kMu)] = 0.1 * u(rng);
    x[L.var(k, mpc::kV)] = 9.0 + u(rng);
    if (k <= N) x[L.var(k, mpc::kDelta)] = 0.1 * u(rng), x[L.var(k, mpc::kA)] = u(rng);
  }
  auto g_of = [&](const std::vector<double>& at) {
    std::vector<double> g(m);
    nlp->eval_g(n, at.data(), true, m, g.data());
    return g;
  };
  auto jacobian_of = [&](const std::vector<double>& at, int row) {
    std::vector<double> values(nj), out(n, 0.0);
    nlp->eval_jac_g(n, at.data(), true, m, nj, nullptr, nullptr, values.data());
    for (int e = 0; e < nj; ++e)
      if (jr[e] == row) out[jc[e]] += values[e];
    return out;
  };
  const std::vector<double> g = g_of(x);
  for (const auto& [row, node] : rows) {
    const int s_col = L.var(node, mpc::kS), v_col = L.var(node, mpc::kV);
    EXPECT_NEAR(g[row], x[v_col] * x[v_col] - 2.0 * b * (60.0 - x[s_col]), 1e-9) << "node " << node;
    EXPECT_EQ(g_upper[row], 0.0) << "node " << node;  // v_0^2 = 64 < 2 b 30: below the line
    const std::vector<double> jac = jacobian_of(x, row);
    for (int col : {s_col, v_col}) {
      std::vector<double> xp = x, xm = x;
      xp[col] += 1e-6;
      xm[col] -= 1e-6;
      EXPECT_NEAR(jac[col], (g_of(xp)[row] - g_of(xm)[row]) / 2e-6, 1e-6) << "node " << node << " col " << col;
      // The Hessian of lambda * row against differences of its Jacobian.
      std::vector<double> lambda(m, 0.0), hv(nh);
      lambda[row] = 0.6;
      nlp->eval_h(n, x.data(), true, 0.0, m, lambda.data(), true, nh, nullptr, nullptr, hv.data());
      for (int other : {s_col, v_col}) {
        double h = 0.0;
        for (int e = 0; e < nh; ++e)
          if ((hr[e] == std::max(col, other) && hc[e] == std::min(col, other))) h += hv[e];
        const double diff = 0.6 * (jacobian_of(xp, row)[other] - jacobian_of(xm, row)[other]) / 2e-6;
        EXPECT_NEAR(h, diff, 1e-5) << "node " << node << " (" << col << ", " << other << ")";
      }
    }
    EXPECT_NEAR(jac[s_col], 2.0 * b, 1e-12);
    EXPECT_NEAR(jac[v_col], 2.0 * x[v_col], 1e-12);
  }

  // Above the line (the plant's mismatch): the bound is the measured excess.
  data.x0 = {40.0, 0.0, 0.0, 9.0};
  nlp->get_bounds_info(n, x_lower.data(), x_upper.data(), m, g_lower.data(), g_upper.data());
  EXPECT_NEAR(g_upper[rows.front().first], 81.0 - 2.0 * b * 20.0, 1e-9);
  // Far from the stop every row is implied by the speed bound: none left in the NLP.
  data.x0 = {-2000.0, 0.0, 0.0, 9.0};
  nlp->screen_envelope_stop_rows();
  for (int full = 0; full < L.num_rows(); ++full) {
    if (std::string_view(nlp->piece(nlp->row_owner(full).piece).name()) == "envelope-stop") {
      EXPECT_FALSE(nlp->row_active(full));
    }
  }
}

TEST(EnvelopeTerminal, IpoptDerivativeCheckerReportsNoErrors) {
  const std::string report = mpc_test::ipopt_derivative_report(
      parse_terminal("dd-envelope"), mpc_test::straight_then_bend(10.0, 10.0, 1.2, 100.0, 12.0));
  EXPECT_NE(report.find("Starting derivative checker for second derivatives"), std::string::npos);
  EXPECT_NE(report.find("No errors detected by derivative checker"), std::string::npos) << report.substr(0, 4000);
}

struct StopRun {
  double s_max = 0.0, v_final = 0.0, plan_s_max = 0.0;
  int steps = 0, solved = 0, fallbacks = 0;
  // Steps whose candidate (the previous plan shifted, plus one backup step) violates
  // this step's NLP: with the model as the plant, none (recursive feasibility).
  int candidate_infeasible = 0;
  int iterations = 0;
  double solve_time_s = 0.0;
};

// The kinematic plant from `x` with a fixed obstacle at s_obstacle.
// `horizon_s`: the MPC's; `observe`: called with every measured state and its step.
StopRun drive_to_obstacle(const RoadView& road, PathState<double> x, double s_obstacle, int steps,
                          double horizon_s = 2.0,
                          const std::function<void(const PathState<double>&, const MpcStepResult&)>& observe = {},
                          bool inner_stop_line = false) {
  MpcConfig config;
  config.terminal = parse_terminal("dd-envelope");
  config.horizon_s = horizon_s;
  config.envelope.inner_stop_line = inner_stop_line;
  const VehicleParams car;
  MpcController controller(config, car);
  controller.set_obstacles({s_obstacle});
  Input<double> last{0.0, 0.0};
  StopRun run;
  for (int i = 0; i < steps; ++i) {
    const MpcStepResult r = controller.step(x, last, road);
    ++run.steps;
    run.solved += r.solved;
    run.fallbacks += r.fallback != Fallback::none;
    if (!r.candidate_violated.empty()) {
      ++run.candidate_infeasible;
      ADD_FAILURE() << "step " << i << " at s " << x.s << ", v " << x.v << ": candidate violates "
                    << r.candidate_violated << " by " << r.candidate_violation;
    }
    run.solve_time_s += r.solve_time_s;
    run.iterations += r.iterations;
    if (observe) observe(x, r);
    EXPECT_FALSE(r.terminal_relaxed);
    if (r.solved) {
      // mu_{N+1} = 0, except in the rest set (v_{N+1} = 0: the heading is frozen).
      if (r.plan_states.back().v > 0.0) {
        EXPECT_EQ(r.plan_states.back().mu, 0.0);
      }
      for (const PathState<double>& p : r.plan_states) run.plan_s_max = std::max(run.plan_s_max, p.s);
    }
    last = r.input;
    x = mpc_test::kinematic_plant(x, r.input, road, car.wheelbase, config.ts);
    run.s_max = std::max(run.s_max, x.s);
  }
  run.v_final = x.v;
  return run;
}

TEST(EnvelopeTerminal, StopsBehindAFixedObstacleOnAStraight) {
  const SegmentRoad road({{600.0, 0.0}}, 10.0, 15.0);
  const StopRun run = drive_to_obstacle(road, {0.0, 0.2, 0.0, 10.0}, 150.0, 500);
  std::printf("straight: s_max %.2f m (obstacle 150), v_final %.4f m/s, solved %d/%d, mean solve %.2f ms\n",
              run.s_max, run.v_final, run.solved, run.steps, 1e3 * run.solve_time_s / run.steps);
  EXPECT_EQ(run.fallbacks, 0);
  EXPECT_EQ(run.solved, run.steps);
  EXPECT_LE(run.s_max, 150.0 + 1e-4);
  EXPECT_LE(run.plan_s_max, 150.0 + 1e-4);  // Ipopt meets bounds within its tolerance
  EXPECT_GT(run.s_max, 140.0);  // it does drive up to it
  EXPECT_LT(run.v_final, 1e-3);
}

TEST(EnvelopeTerminal, StopsBehindAFixedObstacleInABend) {
  const auto road = mpc_test::straight_then_bend(60.0, 40.0, 1.2, 300.0, 15.0);
  const StopRun run = drive_to_obstacle(road, {0.0, -0.2, 0.0, 8.0}, 90.0, 400);
  std::printf("bend: s_max %.2f m (obstacle 90), v_final %.4f m/s, solved %d/%d, mean solve %.2f ms\n", run.s_max,
              run.v_final, run.solved, run.steps, 1e3 * run.solve_time_s / run.steps);
  EXPECT_EQ(run.fallbacks, 0);
  EXPECT_EQ(run.solved, run.steps);
  EXPECT_LE(run.s_max, 90.0 + 1e-4);
  EXPECT_LE(run.plan_s_max, 90.0 + 1e-4);
  EXPECT_GT(run.s_max, 80.0);
  EXPECT_LT(run.v_final, 1e-3);
}

// A stop from speed at a fixed obstacle (a red light's stop line, 8.2): 50 and 80 km/h
// on a straight, every step solved down to the standstill, and then held there.
TEST(EnvelopeTerminal, StopsFromSpeedAtAFixedObstacleWithoutFallbacks) {
  for (double v0 : {13.89, 22.22}) {
    const SegmentRoad road({{800.0, 0.0}}, 10.0, v0);
    const double obstacle = 40.0 + v0 * 2.0 + v0 * v0 / (2.0 * kAPlan);  // braking must begin after 2 s
    const StopRun run = drive_to_obstacle(road, {0.0, 0.1, 0.0, v0}, obstacle, 1000);
    std::printf("from %.2f m/s: s_max %.2f m (obstacle %.2f), v_final %.4f m/s, solved %d/%d, mean solve %.2f ms\n",
                v0, run.s_max, obstacle, run.v_final, run.solved, run.steps, 1e3 * run.solve_time_s / run.steps);
    EXPECT_EQ(run.fallbacks, 0) << "from " << v0;
    EXPECT_EQ(run.solved, run.steps) << "from " << v0;
    EXPECT_LE(run.s_max, obstacle + 1e-4);
    EXPECT_GT(run.s_max, obstacle - 5.0);
    EXPECT_LT(run.v_final, 1e-3);
  }
}

// The same stop more than a kilometre along the road (a red light on SUMO's Bologna
// network at s = 1179 m): the terminal bound s_{N+1} <= stop_by is active there, and
// Ipopt relaxes a bound by bound_relax_factor times its magnitude and at the end moves
// the point back inside it, off the dynamics by that much. At Ipopt's default 1e-8 that
// is 1.2e-5 m at 1200 m, above mpc.feasibility_tol: every converged solve of the
// approach refused, the car at rest short of the stop in the fail-safe policy.
TEST(EnvelopeTerminal, StopsAndHoldsAtAFixedObstacleFarAlongTheRoad) {
  const SegmentRoad road({{1500.0, 0.0}}, 10.0, 15.0);
  const double obstacle = 1200.0;
  int holds = 0;
  const StopRun run = drive_to_obstacle(road, {1150.0, 0.1, 0.0, 8.0}, obstacle, 400, 2.0,
                                        [&](const PathState<double>&, const MpcStepResult& r) {
                                          holds += r.status == "Hold_At_Rest";
                                        });
  std::printf("at 1.2 km: s_max %.4f m (obstacle %.0f), v_final %.4f m/s, solved %d/%d, %d holds, fallbacks %d\n",
              run.s_max, obstacle, run.v_final, run.solved, run.steps, holds, run.fallbacks);
  EXPECT_EQ(run.fallbacks, 0);
  EXPECT_EQ(run.solved, run.steps);
  EXPECT_LE(run.s_max, obstacle + 1e-4);
  EXPECT_GT(run.s_max, obstacle - 0.06);  // at the stop, not short of it
  EXPECT_LT(run.v_final, 1e-3);
  EXPECT_GT(holds, 100);  // standing there without solves
}

// Standing at a stop (SPEC 8.2: "held behind an obstacle for 30 s, then released"):
// once at rest at the stop, every step's plan is to stay put, taken without a solve;
// when the obstacle moves on, the car drives up to the new one, every step solved.
TEST(EnvelopeTerminal, HoldsAtRestBehindAnObstacleWithoutSolvesThenDrivesOn) {
  const SegmentRoad road({{600.0, 0.0}}, 10.0, 15.0);
  MpcConfig config;
  config.terminal = parse_terminal("dd-envelope");
  const VehicleParams car;
  MpcController controller(config, car);
  PathState<double> x{0.0, 0.1, 0.0, 8.0};
  Input<double> last{0.0, 0.0};
  int fallbacks = 0, holds = 0, held_iterations = 0;
  auto drive = [&](double obstacle, int steps) {
    controller.set_obstacles({obstacle});
    for (int i = 0; i < steps; ++i) {
      const MpcStepResult r = controller.step(x, last, road);
      fallbacks += r.fallback != Fallback::none;
      if (r.status == "Hold_At_Rest") {
        ++holds;
        held_iterations += r.iterations;
        EXPECT_TRUE(r.solved);
        EXPECT_EQ(r.plan_states.back().v, 0.0);
        EXPECT_LE(r.plan_states.back().s, obstacle + 1e-9);
      }
      last = r.input;
      x = mpc_test::kinematic_plant(x, r.input, road, car.wheelbase, config.ts);
      EXPECT_LE(x.s, obstacle + 1e-4);
    }
  };
  drive(80.0, 400 + 600);  // up to it and 30 s at rest there
  std::printf("held: %d steps, at s %.4f m (obstacle 80), v %.5f m/s, fallbacks %d\n", holds, x.s, x.v, fallbacks);
  EXPECT_GT(holds, 600);
  EXPECT_EQ(held_iterations, 0);
  EXPECT_GT(x.s, 80.0 - 0.06);
  const int held = holds;
  drive(160.0, 600);  // released
  std::printf("released: s %.2f m (obstacle 160), v %.5f m/s, fallbacks %d\n", x.s, x.v, fallbacks);
  EXPECT_EQ(fallbacks, 0);
  EXPECT_GT(x.s, 150.0);
  EXPECT_GT(holds, held);  // at rest at the new stop again
  EXPECT_EQ(controller.counters().holds, holds);
}

// Leaving a mild bend near its lateral limit while braking for a tight one, in closed
// loop with the model as the plant: every candidate feasible (drive_to_obstacle checks
// each step), no fallback.
TEST(EnvelopeTerminal, BrakesOutOfABendIntoATighterOneWithFeasibleCandidates) {
  const SegmentRoad road({{60.0, 0.0}, {150.0, -0.005}, {50.0, 0.0}, {60.0, 0.04}, {300.0, 0.0}}, 20.0, 20.0,
                         {1.5, 1.5});
  const StopRun run = drive_to_obstacle(road, {0.0, 0.0, 0.0, 16.0}, 1e9, 600);
  std::printf("bend exit: s %.1f m, solved %d/%d, mean solve %.2f ms\n", run.s_max, run.solved, run.steps,
              1e3 * run.solve_time_s / run.steps);
  EXPECT_EQ(run.fallbacks, 0);
  EXPECT_GT(run.s_max, 320.0);
}

// Without obstacles, on a known road: the whole way, every step solved, never relaxed.
TEST(EnvelopeTerminal, DrivesABendWithoutFallbacks) {
  const auto road = mpc_test::straight_then_bend(80.0, 30.0, 1.2, 400.0, 15.0);
  const StopRun run = drive_to_obstacle(road, {0.0, 0.2, 0.0, 5.0}, 1e9, 500);
  std::printf("bend, no obstacle: s %.1f m, solved %d/%d, mean solve %.2f ms\n", run.s_max, run.solved, run.steps,
              1e3 * run.solve_time_s / run.steps);
  EXPECT_EQ(run.fallbacks, 0);
  EXPECT_GT(run.s_max, 200.0);
}

// A road's end (the route's end in SUMO) at a long horizon (here 6 s), the model as the
// plant. By default only x_{N+1} is bound by V: the optimum cruises and then brakes for
// the stop at U(v)'s full planning a_max over the horizon, so the measured state runs
// above the envelope (which brakes at f a_plan), and a fallback's braking could not
// take over there (the country road's fallbacks at 9 s before the route's end,
// docs/design/guarantee.md). With mpc.envelope.inner_stop_line every node stays within
// braking at f a_plan of the end, and so does the car at every step whose plan is still
// moving (a plan that ends at rest, the rest set, is its own backup: the rows are off).
TEST(EnvelopeTerminal, InnerStopLineKeepsTheCarInsideTheEnvelopeBeforeTheRoadsEnd) {
  const double end = 330.0;
  const SegmentRoad road({{end, 0.0}}, 10.0, 22.22);
  const double b = MpcConfig{}.feasibility_brake_fraction * kAPlan;
  for (bool line : {false, true}) {
    double worst_excess = -1e9;  // max over the moving steps of v^2 - 2 b (end - s)
    const StopRun run = drive_to_obstacle(
        road, {0.0, 0.1, 0.0, 22.0}, 1e9, 700, 6.0,
        [&](const PathState<double>& x, const MpcStepResult& r) {
          if (r.plan_states.back().v > 0.0) worst_excess = std::max(worst_excess, x.v * x.v - 2.0 * b * (end - x.s));
        },
        line);
    std::printf("road end at 6 s, inner stop line %s: s_max %.2f m (end %.0f), v_final %.4f m/s, solved %d/%d, "
                "largest v^2 - 2 b (end - s) %.4f m^2/s^2, Ipopt iterations per step %.2f, mean solve %.2f ms\n",
                line ? "on" : "off", run.s_max, end, run.v_final, run.solved, run.steps, worst_excess,
                double(run.iterations) / run.steps, 1e3 * run.solve_time_s / run.steps);
    EXPECT_EQ(run.fallbacks, 0);
    EXPECT_EQ(run.solved, run.steps);
    EXPECT_LE(run.s_max, end + 1e-4);
    EXPECT_GT(run.s_max, end - 1.0);
    EXPECT_LT(run.v_final, 1e-3);
    if (line)
      EXPECT_LE(worst_excess, 1e-3);
    else
      EXPECT_GT(worst_excess, 10.0);  // braking at 1.44 instead of 1.152 m/s^2 for seconds
  }
}

TEST(EnvelopeTerminal, RefusesAKmaxUnknownAboveTheCarsSteeringBound) {
  MpcConfig config;
  config.terminal = parse_terminal("dd-envelope");
  config.envelope.beyond_known = BeyondKnown::adversarial_road;
  config.envelope.kmax_unknown = 0.2;
  VehicleParams car;
  car.delta_max = 0.4;  // tan(0.4) / (2.68 + 0.34 tan(0.4)) ~ 0.16
  try {
    MpcController controller(config, car);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mpc.envelope.kmax_unknown"), std::string::npos) << e.what();
  }
}

// The rest set's progress penalty w sum_{k=1..N+1} s_k (rest_progress_piece.hpp),
// through the assembler: on only in the rest set, the objective and its gradient
// against the same problem without it and against central differences, the Hessian
// unchanged (the term is linear), and the rows and their bounds unchanged (a cost term
// only).
TEST(EnvelopeTerminal, RestProgressPenaltyIsOnlyACostOfTheRestSet) {
  constexpr int N = 8;
  constexpr double w = 0.7;
  MpcConfig config;
  config.envelope.rest_progress_penalty = w;
  const SegmentRoad road({{60.0, 0.0}}, 10.0, 12.0);
  const EnvelopeNlp envelope = envelope_nlp(N, config, road);
  const auto& set = envelope.set;
  const auto& nlp = envelope.nlp;
  auto& data = nlp->data();
  mpc::TerminalContext ctx;
  ctx.measured = {55.0, 0.0, 0.0, 0.6};
  ctx.road = &road;
  mpc::TerminalChoice choice = set->choose(ctx);
  set->apply(choice, data);
  data.x0 = ctx.measured;
  EXPECT_EQ(data.rest_progress_penalty, 0.0) << choice.form;  // the moving set: off
  choice.form = "envelope-rest";
  data.clear_terminal();
  set->apply(choice, data);
  EXPECT_EQ(data.rest_progress_penalty, w);
  EXPECT_EQ(data.terminal_upper[mpc::kV], 0.0);

  Ipopt::Index n, m, nj, nh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp->get_nlp_info(n, m, nj, nh, style);
  const auto& L = nlp->layout();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(n);
  for (int k = 0; k <= N + 1; ++k) {
    x[L.var(k, mpc::kS)] = 55.0 + 0.02 * k + 0.01 * u(rng);
    x[L.var(k, mpc::kD)] = 0.3 * u(rng);
    x[L.var(k, mpc::kMu)] = 0.1 * u(rng);
    x[L.var(k, mpc::kV)] = 0.3 + 0.2 * u(rng);
    if (k <= N) x[L.var(k, mpc::kDelta)] = 0.1 * u(rng), x[L.var(k, mpc::kA)] = u(rng);
  }
  struct Eval {
    double f = 0.0;
    std::vector<double> grad, g, g_lower, g_upper, hessian;
  };
  auto evaluate = [&](const std::vector<double>& at) {
    Eval e;
    e.grad.resize(n), e.g.resize(m), e.g_lower.resize(m), e.g_upper.resize(m), e.hessian.resize(nh);
    std::vector<double> x_lower(n), x_upper(n), lambda(m, 0.3);
    nlp->eval_f(n, at.data(), true, e.f);
    nlp->eval_grad_f(n, at.data(), true, e.grad.data());
    nlp->eval_g(n, at.data(), true, m, e.g.data());
    nlp->get_bounds_info(n, x_lower.data(), x_upper.data(), m, e.g_lower.data(), e.g_upper.data());
    nlp->eval_h(n, at.data(), true, 1.0, m, lambda.data(), true, nh, nullptr, nullptr, e.hessian.data());
    return e;
  };
  const Eval on = evaluate(x);
  double sum_s = 0.0;
  for (int k = 1; k <= N + 1; ++k) sum_s += x[L.var(k, mpc::kS)];
  data.rest_progress_penalty = 0.0;
  const Eval off = evaluate(x);
  data.rest_progress_penalty = w;

  EXPECT_NEAR(on.f - off.f, w * sum_s, 1e-9);
  for (int i = 0; i < n; ++i) {
    const bool penalised = i % mpc::OcpLayout::kNodeVars == mpc::kS && i >= L.var(1, mpc::kS);
    EXPECT_NEAR(on.grad[i] - off.grad[i], penalised ? w : 0.0, 1e-12) << "variable " << i;
    std::vector<double> xp = x, xm = x;
    xp[i] += 1e-6;
    xm[i] -= 1e-6;
    EXPECT_NEAR(on.grad[i], (evaluate(xp).f - evaluate(xm).f) / 2e-6, 1e-5 * (1.0 + std::abs(on.grad[i])))
        << "variable " << i;
  }
  EXPECT_EQ(on.g, off.g);
  EXPECT_EQ(on.g_lower, off.g_lower);
  EXPECT_EQ(on.g_upper, off.g_upper);
  EXPECT_EQ(on.hessian, off.hessian);
}

}  // namespace
}  // namespace advroad
