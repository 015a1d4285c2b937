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
  EXPECT_THROW(parse_space("leader"), InputError);
}

TEST(FalsifyCaseFile, RoundTripsEveryBit) {
  FalsifyCase c;
  c.space = "reactive";
  c.reveal = RoadReveal::lookahead;
  c.start_d = 0.1 / 3.0;
  c.start_v = std::nextafter(7.0, 8.0);
  c.segments = {{RoadPiece::straight(30.0, 13.89)}, {RoadPiece::clothoid(1.0 / 3.0, 0.0, -0.05, 13.89), RoadPiece::arc(7.1, -0.05, 13.89)}};
  c.mpc_file = "/a/mpc.yaml";
  const FalsifyCase back = falsify_case_from_json(nlohmann::json::parse(to_json(c).dump()), "test");
  EXPECT_EQ(to_json(back), to_json(c));
  EXPECT_EQ(back.start_v, c.start_v);
  EXPECT_EQ(back.segments[1][0].length, c.segments[1][0].length);
  EXPECT_THROW(falsify_case_from_json(nlohmann::json::object(), "x.json"), InputError);
}

}  // namespace
}  // namespace advroad
