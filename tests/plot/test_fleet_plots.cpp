// The fleet study's figures (plot/fleet_plots.hpp): the histograms of a run's trips
// and the lines over the share, checked by their pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "plot/fleet_plots.hpp"

namespace advroad {
namespace {

using namespace plot;

Color at(const cv::Mat& img, const Axes& ax, double x, double y) {
  const cv::Point2d p = ax.to_pixel(x, y);
  return pixel(img, static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
}

TEST(FleetPlots, TripHistogramsFillTheBinsOfEachGroup) {
  // Every fleet trip at 5 m/s and 2 s lost, every uncontrolled one at 10 m/s and 0 s.
  const TripGroup fleet{"fleet", {5, 5, 5, 5}, {2, 2, 2, 2}};
  const TripGroup others{"uncontrolled", {10, 10}, {0, 0}};
  Figure fig = fleet_trips_figure({fleet, others}, "trips");
  const cv::Mat& img = fig.render();
  const Axes& speed = fig.axes(0, 0);
  const Color fleet_bar = blend(colors::cycle(0), colors::white, 0.25);
  const Color others_bar = blend(colors::cycle(1), colors::white, 0.25);
  // 12 bins from 5 to 10 m/s: all of the fleet in the first (fraction 1), all the others in the last.
  EXPECT_LE(color_distance(at(img, speed, 5.2, 0.37), fleet_bar), 3);
  EXPECT_LE(color_distance(at(img, speed, 9.8, 0.37), others_bar), 3);
  EXPECT_EQ(at(img, speed, 7.3, 0.37), colors::white);  // no trip there
  EXPECT_NEAR(speed.yrange().lo, 0.0, 1e-12);
  EXPECT_GE(speed.yrange().hi, 1.0);
  const Axes& loss = fig.axes(0, 1);
  EXPECT_LE(color_distance(at(img, loss, 1.9, 0.37), fleet_bar), 3);
  EXPECT_LE(color_distance(at(img, loss, 0.1, 0.37), others_bar), 3);
}

TEST(FleetPlots, EmptyGroupsRender) {
  Figure fig = fleet_trips_figure({{"fleet", {}, {}}, {"uncontrolled", {7.0}, {1.0}}}, "share 0");
  const cv::Mat& img = fig.render();
  EXPECT_EQ(img.cols, fig.width());
}

TEST(FleetPlots, ShareLinesGoThroughTheirPoints) {
  const std::vector<double> shares = {0.0, 1.0};
  Figure fig = share_study_figure(shares, {{"all trips", {2.0, 4.0}}, {"fleet", {NAN, 3.0}}}, {{"all trips", {10.0, 8.0}}}, "study");
  const cv::Mat& img = fig.render();
  const Axes& loss = fig.axes(0, 0);
  EXPECT_LE(color_distance(at(img, loss, 0.55, 3.1), colors::cycle(0)), 60);  // halfway between (0, 2) and (1, 4)
  EXPECT_EQ(at(img, loss, 0.55, 1.1), colors::white);
  const Axes& speed = fig.axes(0, 1);
  EXPECT_LE(color_distance(at(img, speed, 0.55, 8.9), colors::cycle(0)), 60);
  EXPECT_NEAR(speed.yrange().lo, 0.0, 1e-12);  // from zero: a change reads at its true size
}

}  // namespace
}  // namespace advroad
