// Reference path for coarse geometry (SPEC 8.4): a coarse circle polygon gets a
// near-constant curvature inside the band, the band and lane edges hold, and a
// smooth centre line is left exactly as it is.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model/error.hpp"
#include "road/area_room.hpp"
#include "road/band_smoother.hpp"
#include "road/road.hpp"
#include "road_test_support.hpp"

namespace advroad {
namespace {

// Vertices on a circle of radius R every `turn` radians over `turns` full turns:
// an OSM-like polygon with kinks of `turn` at every vertex.
std::vector<PathPoint> circle_polygon(double radius, double turn, double turns) {
  std::vector<PathPoint> points;
  const int count = static_cast<int>(std::round(turns * 2.0 * std::numbers::pi / turn));
  for (int i = 0; i <= count; ++i)
    points.push_back({radius * std::cos(i * turn), radius * std::sin(i * turn), 13.89, {1.75, 1.75}});
  return points;
}

struct KappaRange {
  double low = 1e9, high = -1e9;
};

KappaRange kappa_range(const Road& road, double from, double to) {
  KappaRange range;
  for (double s = from; s <= to; s += 0.1) {
    const double k = road.curvature(s).kappa;
    range.low = std::min(range.low, k);
    range.high = std::max(range.high, k);
  }
  return range;
}

constexpr double kRadius = 50.0;
constexpr double kTurn = 15.0 * std::numbers::pi / 180.0;  // 13 m chords

TEST(BandSmoother, CoarseCirclePolygonGetsNearConstantCurvature) {
  const std::vector<PathPoint> polygon = circle_polygon(kRadius, kTurn, 1.5);
  const BandOptions options{.e_max = 0.5, .car_width = 1.5};
  const BandPath band = smooth_in_band(polygon, options);
  ASSERT_TRUE(band.smoothed);
  for (double e : band.offsets) EXPECT_LE(std::abs(e), options.e_max + 1e-9);

  const Road centre = Road::from_polyline(polygon);
  const Road reference = Road::from_polyline(band.points);
  // Away from the open ends (the band is free there too, but the fit's ends are less certain).
  const double margin = 40.0;
  const KappaRange before = kappa_range(centre, margin, centre.length() - margin);
  const KappaRange after = kappa_range(reference, margin, reference.length() - margin);
  // The kinks make the centre fit's curvature swing far around 1/R ...
  EXPECT_GT(before.high - before.low, 0.5 / kRadius);
  // ... the reference stays within 5 % of it.
  EXPECT_GT(after.low, 0.95 / kRadius);
  EXPECT_LT(after.high, 1.05 / kRadius);
}

TEST(BandSmoother, ReferenceIsContinuousAndLaneEdgesStay) {
  const std::vector<PathPoint> polygon = circle_polygon(kRadius, kTurn, 1.0);
  const BandOptions options{.e_max = 0.5, .car_width = 1.5};
  const BandPath band = smooth_in_band(polygon, options);
  ASSERT_TRUE(band.smoothed);
  ASSERT_EQ(band.points.size(), band.offsets.size());
  ASSERT_EQ(band.points.size(), band.sources.size());
  for (std::size_t i = 1; i < band.points.size(); ++i) {
    const PathPoint &a = band.points[i - 1], &b = band.points[i];
    EXPECT_LE(std::hypot(b.x - a.x, b.y - a.y), options.spacing + 0.01);
    // No step in the offset at a kink (its slope changes there by the kink's angle).
    EXPECT_LT(std::abs(band.offsets[i] - band.offsets[i - 1]), kTurn * options.spacing);
    EXPECT_LE(band.sources[i - 1], band.sources[i]);
  }
  // Turn between consecutive chords of the reference: about spacing / R, never a kink.
  for (std::size_t i = 1; i + 1 < band.points.size(); ++i) {
    const PathPoint &a = band.points[i - 1], &b = band.points[i], &c = band.points[i + 1];
    const double turn = std::atan2((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x),
                                   (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y));
    EXPECT_LT(std::abs(turn), 0.03) << "at sample " << i;
  }
  // The lane edges are where the centre's are: w_l = w_l,centre - e, w_r = w_r,centre + e.
  for (std::size_t i = 0; i < band.points.size(); ++i) {
    EXPECT_NEAR(band.points[i].widths.left + band.offsets[i], 1.75, 1e-12);
    EXPECT_NEAR(band.points[i].widths.right - band.offsets[i], 1.75, 1e-12);
  }
}

TEST(BandSmoother, BandIsAQuarterOfTheFreeWidthAtMost) {
  const std::vector<PathPoint> polygon = circle_polygon(kRadius, kTurn, 1.0);
  const BandPath band = smooth_in_band(polygon, {.e_max = 0.5, .car_width = 2.9});  // (3.5 - 2.9) / 4
  ASSERT_TRUE(band.smoothed);
  double largest = 0.0;
  for (double e : band.offsets) largest = std::max(largest, std::abs(e));
  EXPECT_LE(largest, 0.15 + 1e-9);
  EXPECT_GT(largest, 0.1);  // the band is used
}

TEST(BandSmoother, SmoothCentreLineIsUnchanged) {
  // A bend of R = 25 m sampled every metre (2.3 degrees per vertex, as the bundled roads).
  const std::vector<PathPoint> smooth = test::circle_points(25.0, 120.0, 1.0);
  const BandPath band = smooth_in_band(smooth, {.e_max = 0.5, .car_width = 1.5});
  EXPECT_FALSE(band.smoothed);
  ASSERT_EQ(band.points.size(), smooth.size());
  for (std::size_t i = 0; i < smooth.size(); ++i) {
    EXPECT_EQ(band.points[i].x, smooth[i].x);
    EXPECT_EQ(band.points[i].y, smooth[i].y);
    EXPECT_EQ(band.offsets[i], 0.0);
  }
}

TEST(BandSmoother, OnlyTheKinkNeighbourhoodMoves) {
  // A straight, one 30-degree kink at 200 m, a straight: far from it e = 0.
  std::vector<PathPoint> points;
  for (int i = 0; i <= 20; ++i) points.push_back({10.0 * i, 0.0, 13.89, {1.75, 1.75}});
  const double turn = 30.0 * std::numbers::pi / 180.0;
  for (int i = 1; i <= 20; ++i) points.push_back({200.0 + 10.0 * i * std::cos(turn), 10.0 * i * std::sin(turn), 13.89, {1.75, 1.75}});
  const BandOptions options{.e_max = 0.5, .car_width = 1.5};
  const BandPath band = smooth_in_band(points, options);
  ASSERT_TRUE(band.smoothed);
  double largest = 0.0;
  for (std::size_t i = 0; i < band.points.size(); ++i) {
    const double distance = std::hypot(band.points[i].x - 200.0, band.points[i].y);
    if (distance > options.window + 1.0) {
      EXPECT_EQ(band.offsets[i], 0.0);
    }
    largest = std::max(largest, std::abs(band.offsets[i]));
  }
  EXPECT_NEAR(largest, options.e_max, 1e-9);  // the whole band is used (out, in, out)
  // The turn is spread over the band: far below the centre fit's spike.
  const Road centre = Road::from_polyline(points);
  const Road reference = Road::from_polyline(band.points);
  const double centre_peak = centre.max_abs_curvature(0.0, centre.length());
  const double reference_peak = reference.max_abs_curvature(0.0, reference.length());
  // (A 30-degree kink in a 1 m wide band: an arc of R = 2 e_max / (1 / cos 15deg - 1) = 28 m.)
  EXPECT_GT(centre_peak, 0.08);
  EXPECT_LT(reference_peak, 0.55 * centre_peak);
}

TEST(BandSmoother, BadOptionIsRefused) {
  const std::vector<PathPoint> polygon = circle_polygon(kRadius, kTurn, 1.0);
  EXPECT_THROW(smooth_in_band(polygon, {.e_max = -1.0}), InputError);
  EXPECT_THROW(smooth_in_band(polygon, {.spacing = 0.0}), InputError);
}

// A drivable area (a junction's outline, SPEC 8.4): the room across the road inside
// it with a clearance, and the reach to its outline.
TEST(AreaRoom, RoomKeepsTheClearanceAndReachEndsAtTheOutline) {
  const std::vector<Eigen::Vector2d> square{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const Eigen::Vector2d up(0, 1), down(0, -1);
  EXPECT_TRUE(inside_polygon(square, {5, 5}));
  EXPECT_FALSE(inside_polygon(square, {11, 5}));
  EXPECT_NEAR(distance_to_outline(square, {5, 2}), 2.0, 1e-12);
  EXPECT_NEAR(room_along(square, {5, 5}, up, 1.0, 10.0), 4.0, 0.05 + 1e-9);
  EXPECT_NEAR(room_along(square, {5, 5}, up, 1.0, 2.5), 2.5, 1e-12);  // capped
  EXPECT_EQ(room_along(square, {5, 0.5}, down, 1.0, 5.0), 0.0);      // too near the outline already
  EXPECT_NEAR(reach_along(square, {5, 2}, down), 2.0, 1e-12);
  EXPECT_NEAR(reach_along(square, {5, 2}, up), 8.0, 1e-12);
  EXPECT_EQ(reach_along(square, {-1, 2}, up), 0.0);
}

// A smooth (kink-free) turn of radius 3 m late in a 16 m square: alone it is left as
// it is; with the square as its area the reference turns wider, stays inside the
// square with the clearance, and its widths reach to the outline.
TEST(BandSmoother, AnAreaWidensASmoothTightTurnInsideItsOutline) {
  std::vector<PathPoint> turn;
  for (int i = 0; i <= 40; ++i) turn.push_back({-40.0 + i, 0.0, 13.89, {1.5, 1.5}});  // before the area
  for (int i = 1; i <= 8; ++i) turn.push_back({double(i), 0.0, 13.89, {1.5, 1.5}});
  for (int i = 1; i <= 24; ++i) {  // 3.75 degrees a vertex: no kink
    const double a = -std::numbers::pi / 2 + std::numbers::pi / 2 * i / 24;
    turn.push_back({8.0 + 3.0 * std::cos(a), 3.0 + 3.0 * std::sin(a), 13.89, {1.5, 1.5}});
  }
  for (int i = 1; i <= 5; ++i) turn.push_back({11.0, 3.0 + i, 13.89, {1.5, 1.5}});
  const std::size_t in_area = turn.size();
  for (int i = 1; i <= 40; ++i) turn.push_back({11.0, 8.0 + i, 13.89, {1.5, 1.5}});

  EXPECT_FALSE(smooth_in_band(turn, {.e_max = 0.5, .car_width = 1.8}).smoothed);  // no kink

  BandOptions options{.e_max = 0.5, .car_width = 1.8};
  options.areas.push_back({.polygon = {{0, -8}, {16, -8}, {16, 8}, {0, 8}}, .e_max = 2.0});
  options.area_of.assign(turn.size(), -1);
  for (std::size_t i = 40; i + 1 < in_area; ++i) options.area_of[i] = 0;  // the segments from (0, 0) to (11, 8)
  const BandPath band = smooth_in_band(turn, options);
  ASSERT_TRUE(band.smoothed);
  const Road centre = Road::from_polyline(turn), reference = Road::from_polyline(band.points);
  const KappaRange before = kappa_range(centre, 35.0, centre.length() - 35.0);
  const KappaRange after = kappa_range(reference, 35.0, reference.length() - 35.0);
  EXPECT_GT(before.high, 0.3);
  EXPECT_LT(after.high, 0.8 * before.high);
  bool reaches = false;
  for (std::size_t i = 0; i < band.points.size(); ++i) {
    const PathPoint& p = band.points[i];
    if (band.areas[i] < 0) {
      EXPECT_LE(std::abs(band.offsets[i]), 0.3 + 1e-9);  // (3 - 1.8) / 4 outside
      continue;
    }
    EXPECT_LE(std::abs(band.offsets[i]), 2.0 + 1e-9);
    const bool inside = p.x >= 0.0 && p.x <= 16.0 && p.y >= -8.0 && p.y <= 8.0;
    // Inside the area with the car's half width + 0.2 m, or within the lane rule's band.
    if (std::abs(band.offsets[i]) > 0.3 + 1e-9) {
      EXPECT_TRUE(inside && std::min({p.x, 16.0 - p.x, p.y + 8.0, 8.0 - p.y}) >= 1.1 - 1e-6) << i;
    }
    reaches = reaches || p.widths.right > 3.0;
  }
  EXPECT_TRUE(reaches);  // the widths reach past the lane's edge to the outline
}

TEST(BandSmoother, RejectsAnAreaIndexOutOfRange) {
  BandOptions options;
  options.area_of = {0, -1, 0};
  const std::vector<PathPoint> line{{0, 0, 13.89, {1.5, 1.5}}, {1, 0, 13.89, {1.5, 1.5}}, {2, 0, 13.89, {1.5, 1.5}}};
  EXPECT_THROW(smooth_in_band(line, options), InputError);
}

}  // namespace
}  // namespace advroad
