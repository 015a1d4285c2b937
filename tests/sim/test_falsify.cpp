// The falsifier's pieces that need no closed loop: the optimiser's budget, the
// spaces' decoding (the reactive adversary's sign rule) and the case file.
#include <gtest/gtest.h>

#include <cmath>

#include "model/error.hpp"
#include "sim/falsify_search.hpp"
#include "sim/falsify_space.hpp"

namespace advroad {
namespace {

TEST(FalsifySearch, SpendsExactlyItsBudgetAndFindsAQuadraticsMinimum) {
  for (const bool random_start : {false, true}) {
    int calls = 0;
    SearchSettings settings;
    settings.dimension = 3;
    settings.budget = 300;
    settings.seed = 7;
    settings.random_start = random_start;
    const std::vector<double> best = minimise_on_unit_cube(settings, [&](const std::vector<double>& x) {
      ++calls;
      return std::pow(x[0] - 0.2, 2) + std::pow(x[1] - 0.9, 2) + std::pow(x[2] - 0.5, 2);
    });
    EXPECT_EQ(calls, 300);
    ASSERT_EQ(best.size(), 3u);
    EXPECT_NEAR(best[0], 0.2, 0.02);
    EXPECT_NEAR(best[1], 0.9, 0.02);
    EXPECT_NEAR(best[2], 0.5, 0.02);
  }
}

TEST(FalsifySearch, SameSeedSamePoints) {
  std::vector<std::vector<double>> first, second;
  SearchSettings settings;
  settings.dimension = 4;
  settings.budget = 40;
  settings.seed = 11;
  minimise_on_unit_cube(settings, [&](const std::vector<double>& x) { first.push_back(x); return x[0] * x[1] - x[2] + x[3]; });
  minimise_on_unit_cube(settings, [&](const std::vector<double>& x) { second.push_back(x); return x[0] * x[1] - x[2] + x[3]; });
  EXPECT_EQ(first, second);
}

FalsifySpaceSpec reactive_spec() {
  FalsifySpaceSpec spec;
  spec.space = FalsifySpace::reactive;
  return spec;
}

TEST(FalsifySpace, ReactiveBendCarriesTheCarFurtherToItsSide) {
  const VehicleParams car;
  const FalsifySpaceSpec spec = reactive_spec();
  std::vector<double> x(space_dimension(spec), 0.5);
  x[4] = 1.0;  // first knot: |kappa| = kappa_max
  x[6] = 0.0;  // its sign from d alone
  // A car left of the centre (d > 0) gets a right-hand bend (kappa < 0), which
  // carries it further left; a car on the right a left-hand bend.
  for (const double d : {0.1, -0.1}) {
    const auto source = decode_source(spec, car, x);
    const RoadSegment knot = source->next({10.0, d, -0.02 * d / std::abs(d), 8.0, 0.03, 30.0});
    ASSERT_EQ(knot.size(), 2u);
    EXPECT_DOUBLE_EQ(knot.back().kappa_end, d > 0 ? -spec.kappa_max : spec.kappa_max);
    EXPECT_DOUBLE_EQ(knot.front().kappa_start, 0.03);  // from the known road's end curvature
  }
  x[6] = 1.0;  // from mu alone: heading left (mu > 0) gets a right-hand bend
  const auto source = decode_source(spec, car, x);
  EXPECT_DOUBLE_EQ(source->next({10.0, -0.1, 0.03, 8.0, 0.0, 30.0}).back().kappa_end, -spec.kappa_max);
}

TEST(FalsifySpace, RoadKnotsAndStartStayInTheirBounds) {
  const VehicleParams car;
  FalsifySpaceSpec spec;
  for (const double u : {0.0, 1.0}) {
    const std::vector<double> x(space_dimension(spec), u);
    const FalsifyCase c = decode_case(spec, car, x, FalsifyCase{});
    EXPECT_EQ(c.reveal, RoadReveal::whole);
    EXPECT_DOUBLE_EQ(c.segments.at(0).at(0).speed_limit, u == 0 ? spec.speed_limit_min : spec.speed_limit_max);
    EXPECT_NEAR(std::abs(c.start_mu), spec.start_mu_max, 1e-15);
    // Half the free room at most: the car starts inside the lane with margin.
    EXPECT_GT(edge_margin(c.start_d, c.start_mu, car, {spec.half_width, spec.half_width}), 0.1);
    const auto source = decode_source(spec, car, x);
    int knots = 0;
    for (RoadSegment s = source->next({}); !s.empty(); s = source->next({})) {
      ++knots;
      EXPECT_LE(std::abs(s.back().kappa_end), spec.kappa_max);
      EXPECT_DOUBLE_EQ(s.back().length, u == 0 ? spec.hold_min_m : spec.hold_max_m);
    }
    EXPECT_EQ(knots, spec.knots);
  }
}

TEST(FalsifySpace, BadSpecsAreInputErrors) {
  const VehicleParams car;
  FalsifySpaceSpec spec;
  spec.knots = 9;
  EXPECT_THROW(validate(spec, car), InputError);
  spec = {};
  spec.speed_limit_max = 30.0;
  EXPECT_THROW(validate(spec, car), InputError);
  EXPECT_THROW(parse_space("leaderboard"), InputError);
  spec = {};
  spec.space = FalsifySpace::leader;
  spec.leader_decel = 0.0;
  EXPECT_THROW(validate(spec, car), InputError);
  spec.leader_decel = 9.0;
  spec.brakings = 0;
  EXPECT_THROW(validate(spec, car), InputError);
}

TEST(FalsifySpace, LeaderScriptStaysWithinBL) {
  const VehicleParams car;
  FalsifySpaceSpec spec;
  spec.space = parse_space("leader");
  spec.brakings = 3;
  validate(spec, car);
  EXPECT_EQ(space_dimension(spec), 4 + 2 * spec.knots + 2 + 3 * 3);
  for (const double u : {0.0, 0.37, 1.0}) {
    const std::vector<double> x(static_cast<std::size_t>(space_dimension(spec)), u);
    const FalsifyCase c = decode_case(spec, car, x, FalsifyCase{});
    ASSERT_TRUE(c.leader.has_value());
    EXPECT_EQ(c.reveal, RoadReveal::whole);
    EXPECT_EQ(c.leader->brakings.size(), 3u);
    for (const LeaderBraking& b : c.leader->brakings) {
      EXPECT_GT(b.decel_mps2, 0.0);
      EXPECT_LE(b.decel_mps2, spec.leader_decel);
      EXPECT_GE(b.t_s, 0.0);
      EXPECT_LE(b.t_s, spec.braking_window_s);
    }
    // Outside the ego's stopping distance at the start (the premise of the guarantee).
    EXPECT_GT(c.leader->start_gap_m, spec.standstill_gap_m + c.start_v * c.start_v / (2 * car.a_comb_max));
    EXPECT_LE(c.leader->speed_mps, c.segments[0][0].speed_limit);
    // The road's knots are the road space's.
    FalsifySpaceSpec road = spec;
    road.space = FalsifySpace::road;
    const std::vector<double> xr(x.begin(), x.begin() + space_dimension(road));
    const RoadSegment a = decode_source(spec, car, x)->next({}), b = decode_source(road, car, xr)->next({});
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].length, b[i].length);
      EXPECT_EQ(a[i].kappa_end, b[i].kappa_end);
    }
    validate(*c.leader);
  }
}

TEST(FalsifyCaseFile, RoundTripsEveryBit) {
  FalsifyCase c;
  c.space = "reactive";
  c.reveal = RoadReveal::lookahead;
  c.start_d = 0.1 / 3.0;
  c.start_v = std::nextafter(7.0, 8.0);
  c.segments = {{RoadPiece::straight(30.0, 13.89)}, {RoadPiece::clothoid(1.0 / 3.0, 0.0, -0.05, 13.89), RoadPiece::arc(7.1, -0.05, 13.89)}};
  c.mpc_file = "/a/mpc.yaml";
  c.leader = ScriptedLeaderSpec{};
  c.leader->start_gap_m = 1.0 / 3.0;
  c.leader->brakings = {{1.0 / 7.0, 9.0, 2.5}};
  const FalsifyCase back = falsify_case_from_json(nlohmann::json::parse(to_json(c).dump()), "test");
  EXPECT_EQ(to_json(back), to_json(c));
  EXPECT_EQ(back.start_v, c.start_v);
  EXPECT_EQ(back.segments[1][0].length, c.segments[1][0].length);
  ASSERT_TRUE(back.leader.has_value());
  EXPECT_EQ(back.leader->brakings[0].t_s, c.leader->brakings[0].t_s);
  EXPECT_THROW(falsify_case_from_json(nlohmann::json::object(), "x.json"), InputError);
  nlohmann::json bad = to_json(c);
  bad["leader"]["brakings"][0]["decel_mps2"] = 10.0;  // above b_L
  EXPECT_THROW(falsify_case_from_json(bad, "x.json"), InputError);
}

}  // namespace
}  // namespace advroad
