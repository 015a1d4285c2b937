// The plotting layer: transforms, ticks, pixel checks of lines, bands, legends,
// cells and kernel slices, and the files of the run plots.
#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "model/error.hpp"
#include "model/road_constraint.hpp"
#include "plot/figure.hpp"
#include "plot/kernel_plots.hpp"
#include "plot/run_plots.hpp"
#include "safeset/discriminating_domain.hpp"
#include "safeset/kernel_grid.hpp"
#include "safeset/kernel_io.hpp"

namespace advroad {
namespace {

using namespace plot;
namespace fs = std::filesystem;

cv::Point at(cv::Point2d p) { return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))}; }
Color px(const cv::Mat& img, cv::Point p) { return pixel(img, p.x, p.y); }

// Pixels in r differing from white by more than 60 on some channel.
int ink(const cv::Mat& img, cv::Rect r) {
  r &= cv::Rect(0, 0, img.cols, img.rows);
  int n = 0;
  for (int y = r.y; y < r.br().y; ++y)
    for (int x = r.x; x < r.br().x; ++x) n += color_distance(pixel(img, x, y), colors::white) > 60;
  return n;
}

fs::path scratch_root() { return fs::temp_directory_path() / ("advroad_plot_test_" + std::to_string(::getpid())); }

fs::path scratch(const std::string& name) {
  const fs::path p = scratch_root() / name;
  fs::create_directories(p);
  return p;
}

// Removes the scratch folder at the end (ADVROAD_PLOT_KEEP=1 keeps the PNGs to look at).
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (std::getenv("ADVROAD_PLOT_KEEP")) return;
    std::error_code ec;
    fs::remove_all(scratch_root(), ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

TEST(Ticks, NiceSteps) {
  EXPECT_DOUBLE_EQ(nice_step(10, 5), 2);
  EXPECT_DOUBLE_EQ(nice_step(1, 4), 0.25);
  EXPECT_DOUBLE_EQ(nice_step(0.007, 7), 0.001);
  const std::vector<double> t = nice_ticks(-0.3415, 0.3415, 6);
  ASSERT_FALSE(t.empty());
  EXPECT_GE(t.front(), -0.3415);
  EXPECT_LE(t.back(), 0.3415);
  EXPECT_NE(std::find(t.begin(), t.end(), 0.0), t.end());
  EXPECT_EQ(format_tick(2.5, 0.5), "2.5");
  EXPECT_EQ(format_tick(0.0035, 0.0005), "0.0035");
  EXPECT_EQ(format_tick(-1e-17, 0.1), "0.0");
  EXPECT_EQ(format_tick(20, 5), "20");
}

TEST(Ticks, AutoscaleHandlesConstantAndEmptyData) {
  const Range c = autoscale_range(1, 1, 0.05);
  EXPECT_LT(c.lo, 1);
  EXPECT_GT(c.hi, 1);
  const Range z = autoscale_range(0, 0, 0.05);
  EXPECT_GT(z.span(), 0);
  const Range e = autoscale_range(kAuto, kAuto, 0.05);
  EXPECT_GT(e.span(), 0);
}

TEST(Figure, HorizontalLineAtItsRowInItsColour) {
  Figure fig(800, 400);
  Axes& ax = fig.axes();
  ax.grid(false).ylim(0, 2);
  const int s = ax.plot({0, 5, 10}, {1, 1, 1}, {.color = colors::red, .label = "y = 1"});
  const cv::Mat& img = fig.render();
  const cv::Rect r = ax.plot_rect();
  // The mapping: y = 1 is half-way down the plot area.
  EXPECT_NEAR(ax.to_pixel(5, 1).y, r.y + (r.height - 1) / 2.0, 1e-9);
  EXPECT_NEAR(ax.to_pixel(ax.xrange().lo, 0).x, r.x, 1e-9);
  EXPECT_NEAR(ax.to_pixel(ax.xrange().hi, 0).x, r.br().x - 1, 1e-9);
  for (double x : {1.0, 5.0, 9.0}) {
    const cv::Point p = at(ax.to_pixel(x, 1));
    EXPECT_LE(color_distance(px(img, p), colors::red), 40) << "x = " << x;
    EXPECT_EQ(px(img, p + cv::Point(0, -6)), colors::white);
    EXPECT_EQ(px(img, p + cv::Point(0, 6)), colors::white);
  }
  EXPECT_EQ(ax.series_color(s), colors::red);
}

TEST(Figure, ConstantSeriesGetsANonDegenerateRange) {
  Figure fig(600, 300);
  Axes& ax = fig.axes();
  ax.plot({0, 1, 2}, {1, 1, 1}, {.color = colors::blue});
  const cv::Mat& img = fig.render();
  EXPECT_LT(ax.yrange().lo, 1);
  EXPECT_GT(ax.yrange().hi, 1);
  EXPECT_LE(color_distance(px(img, at(ax.to_pixel(1, 1))), colors::blue), 40);
}

TEST(Figure, NaNBreaksTheLine) {
  Figure fig(800, 400);
  Axes& ax = fig.axes();
  ax.grid(false).ylim(0, 2).xlim(0, 4);
  ax.plot({0, 1, 2, 3, 4}, {1, 1, std::nan(""), 1, 1}, {.color = colors::green});
  const cv::Mat& img = fig.render();
  EXPECT_LE(color_distance(px(img, at(ax.to_pixel(0.5, 1))), colors::green), 40);
  EXPECT_LE(color_distance(px(img, at(ax.to_pixel(3.5, 1))), colors::green), 40);
  EXPECT_EQ(px(img, at(ax.to_pixel(2.0, 1))), colors::white);
}

TEST(Figure, DashedAndDottedLinesHaveGaps) {
  for (LineStyle style : {LineStyle::dashed, LineStyle::dotted}) {
    Figure fig(800, 400);
    Axes& ax = fig.axes();
    ax.grid(false).ylim(0, 2).xlim(0, 10);
    ax.plot({0, 10}, {1, 1}, {.color = colors::purple, .line = style});
    const cv::Mat& img = fig.render();
    const int row = at(ax.to_pixel(0, 1)).y;
    int on = 0, off = 0;
    for (int x = ax.plot_rect().x + 5; x < ax.plot_rect().br().x - 5; ++x)
      (color_distance(pixel(img, x, row), colors::white) > 60 ? on : off)++;
    EXPECT_GT(on, 20) << int(style);
    EXPECT_GT(off, 20) << int(style);
  }
}

TEST(Figure, BandInteriorHasTheBandColour) {
  Figure fig(800, 400);
  Axes& ax = fig.axes();
  ax.grid(false).ylim(-1, 3).xlim(0, 10);
  ax.fill_between({0, 10}, {0, 0}, {2, 2}, colors::green, 0.3, "band");
  ax.fill_between({0, 5, 10}, {2.5, 2.5, 2.5}, {kInf, kInf, kInf}, colors::red, 0.5);  // to the top edge
  const cv::Mat& img = fig.render();
  const Color band = blend(colors::green, colors::white, 0.3);
  for (double x : {1.0, 3.0, 7.0})
    for (double y : {0.2, 1.0, 1.8}) EXPECT_LE(color_distance(px(img, at(ax.to_pixel(x, y))), band), 3) << x << ", " << y;
  EXPECT_EQ(px(img, at(ax.to_pixel(5, -0.5))), colors::white);
  EXPECT_EQ(px(img, at(ax.to_pixel(5, 2.3))), colors::white);
  EXPECT_LE(color_distance(px(img, at(ax.to_pixel(5, 2.99))), blend(colors::red, colors::white, 0.5)), 3);
}

TEST(Figure, LegendAndTickLabelsAreDrawn) {
  Figure fig(900, 450);
  Axes& ax = fig.axes();
  ax.xlabel("x [m]").ylabel("y [m/s]").title("panel");
  // Data crowd the upper-right corner: the legend goes elsewhere.
  ax.plot({0, 8, 9, 10}, {0, 9, 9.5, 10}, {.label = "rising"});
  ax.plot({0, 10}, {0.5, 0.5}, {.line = LineStyle::dashed, .label = "flat"});
  const cv::Mat& img = fig.render();
  const cv::Rect lr = ax.legend_rect();
  ASSERT_FALSE(lr.empty());
  EXPECT_TRUE((ax.plot_rect() & lr) == lr);
  EXPECT_GT(ink(img, lr), 100);
  EXPECT_FALSE(lr.contains(at(ax.to_pixel(9.5, 9.75))));
  // The first entry's sample line is in the first series' colour.
  bool sample = false;
  for (int y = lr.y; y < lr.y + 25; ++y)
    for (int x = lr.x; x < lr.x + 40; ++x) sample = sample || color_distance(pixel(img, x, y), ax.series_color(0)) < 40;
  EXPECT_TRUE(sample);
  ASSERT_GE(ax.tick_label_rects().size(), 6u);
  for (const cv::Rect& t : ax.tick_label_rects()) {
    EXPECT_FALSE(t.empty());
    EXPECT_GT(ink(img, t), 5) << t;
    EXPECT_EQ(t & ax.plot_rect(), cv::Rect()) << "tick labels sit outside the plot area";
  }
}

TEST(Figure, LegendAboveAndNoteStayOutOfThePlot) {
  Figure fig(900, 450);
  Axes& ax = fig.axes();
  ax.legend(LegendLoc::above).title("t");
  for (int i = 0; i < 6; ++i) ax.plot({0, 1}, {double(i), double(i)}, {.label = "series number " + std::to_string(i)});
  ax.note("a note");
  const cv::Mat& img = fig.render();
  const cv::Rect lr = ax.legend_rect();
  ASSERT_FALSE(lr.empty());
  EXPECT_LE(lr.br().y, ax.plot_rect().y);
  EXPECT_GT(ink(img, lr), 200);
  EXPECT_GT(lr.height, 30) << "six long entries wrap onto two rows";
  EXPECT_GT(ink(img, cv::Rect(ax.plot_rect().x, lr.y - 24, 60, lr.height + 24)), 20) << "the note";
  if (std::getenv("ADVROAD_PLOT_KEEP")) cv::imwrite("legend_above.png", img);
}

TEST(Figure, EmptyPanelsAndNaNOnlyDataRender) {
  Figure fig(600, 600, 2, 1);
  fig.axes(0, 0).plot({}, {});
  fig.axes(1, 0).plot({1, 2}, {std::nan(""), std::nan("")});
  const cv::Mat& img = fig.render();
  EXPECT_EQ(img.cols, 600);
  EXPECT_EQ(img.rows, 600);
  // "no data" is written in the middle of each panel.
  for (int r = 0; r < 2; ++r) {
    const cv::Rect p = fig.axes(r, 0).plot_rect();
    EXPECT_GT(ink(img, cv::Rect(p.x + p.width / 2 - 40, p.y + p.height / 2 - 15, 80, 30)), 10);
  }
}

TEST(Figure, CellsAreFilledWithTheirCategoryColour) {
  Figure fig(700, 500);
  Axes& ax = fig.axes();
  cv::Mat1b idx(3, 4);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) idx(r, c) = static_cast<uchar>((r + c) % 2);
  const std::vector<Category> cats = {{colors::light_grey, "no"}, {colors::blue, "yes"}};
  ax.legend(LegendLoc::outside_right);
  ax.cells(idx, {0, 3, 10, 30}, cats);  // x in {0,1,2,3}, y in {10,20,30}
  const cv::Mat& img = fig.render();
  EXPECT_DOUBLE_EQ(ax.xrange().lo, -0.5);
  EXPECT_DOUBLE_EQ(ax.yrange().hi, 35);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(px(img, at(ax.to_pixel(c, 10 + 10 * r))), cats[static_cast<std::size_t>((r + c) % 2)].color) << r << "," << c;
  EXPECT_FALSE(ax.legend_rect().empty());
  EXPECT_GE(ax.legend_rect().x, ax.plot_rect().br().x);
}

TEST(Figure, HeatmapHasAColourBar) {
  Figure fig(700, 400);
  Axes& ax = fig.axes();
  cv::Mat1d v(2, 2);
  v << 0.0, 1.0, 0.5, std::nan("");
  ax.heatmap(v, {0, 1, 0, 1}, 0, 1, "h_nn");
  const cv::Mat& img = fig.render();
  const Color lo = px(img, at(ax.to_pixel(0, 0))), hi = px(img, at(ax.to_pixel(1, 0)));
  EXPECT_GT(color_distance(lo, hi), 100);
  EXPECT_EQ(px(img, at(ax.to_pixel(1, 1))), colors::white);  // NaN: blank
  // The bar right of the plot shows the top colour at its top.
  const cv::Point bar_top(ax.plot_rect().br().x + 25, ax.plot_rect().y + 1);
  EXPECT_LE(color_distance(px(img, bar_top), hi), 10);
}

TEST(Figure, SaveWritesAPngOfTheFigureSize) {
  Figure fig(640, 320);
  fig.axes().plot({0, 1}, {0, 1});
  const fs::path out = scratch("save") / "f.png";
  fig.save(out.string());
  const cv::Mat back = cv::imread(out.string());
  EXPECT_EQ(back.cols, 640);
  EXPECT_EQ(back.rows, 320);
}

TEST(Figure, SaveNamesTheFileOnError) {
  Figure fig(100, 100);
  try {
    fig.save("/nonexistent-folder/x.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/x.png"), std::string::npos);
  }
  EXPECT_THROW(fig.save((scratch("save") / "x.jpg").string()), InputError);
}

// ---------------------------------------------------------------------------------
// Run plots.

std::vector<StepRecord> synthetic_run(int n = 300, double lane = 1.6) {
  std::vector<StepRecord> rs;
  for (int i = 0; i < n; ++i) {
    StepRecord r;
    r.t = 0.05 * i;
    r.s = 0.5 * i;
    r.v = 8 + 2 * std::sin(0.02 * i);
    r.d = 0.3 * std::sin(r.s / 15);
    r.mu = 0.08 * std::cos(r.s / 15);
    r.delta = 0.02 * std::sin(0.05 * i);
    r.a = 0.5 * std::cos(0.02 * i);
    r.a_lat = 0.8 * std::sin(0.05 * i);
    r.a_long = r.a;
    r.kappa = 0.01 * std::sin(r.s / 30);
    r.kmax_ahead = 0.012;
    r.kmax_used = i < 100 ? 0.01 : 0.013;
    r.speed_limit = i < 150 ? 13.9 : 22.2;
    r.lane_left = r.lane_right = lane;
    r.edge_margin = 0.2;
    r.solve_time_s = 0.02 + 0.005 * (i % 7);
    r.fallback = i == 50 ? Fallback::plan_backup : Fallback::none;
    rs.push_back(r);
  }
  return rs;
}

TEST(RunPlots, RoadBoundsAreWhereTheConstraintIsActive) {
  const VehicleParams car;
  for (double mu : {-0.2, -0.05, 0.0, 0.1, 0.2}) {
    const double up = road_bound_upper(mu, 1.6, car), lo = road_bound_lower(mu, 1.4, car);
    const auto gu = road_constraints(up, mu, car, 1.6, 1.4), gl = road_constraints(lo, mu, car, 1.6, 1.4);
    EXPECT_NEAR(*std::max_element(gu.begin(), gu.end()), 0.0, 1e-12) << mu;
    EXPECT_NEAR(*std::max_element(gl.begin(), gl.end()), 0.0, 1e-12) << mu;
  }
  EXPECT_NEAR(road_bound_upper(0, 1.25, car), 1.25 - car.width / 2, 1e-12);
}

TEST(RunPlots, LateralPlotShadesOutsideTheBounds) {
  const VehicleParams car;
  const std::vector<StepRecord> rs = synthetic_run();
  auto figs = run_figures(rs, car, "test");
  ASSERT_EQ(figs.size(), 5u);
  Figure& lateral = figs[1].second;
  ASSERT_EQ(figs[1].first, "lateral.png");
  const cv::Mat& img = lateral.render();
  Axes& ax = lateral.axes();
  const StepRecord& r = rs[150];
  const double up = road_bound_upper(r.mu, r.lane_left, car), lo = road_bound_lower(r.mu, r.lane_right, car);
  auto reddish = [](Color c) { return c.r > c.g + 25 && c.r > c.b + 25; };
  EXPECT_TRUE(reddish(px(img, at(ax.to_pixel(r.s, up + 0.05))))) << "above the upper bound";
  EXPECT_TRUE(reddish(px(img, at(ax.to_pixel(r.s, lo - 0.05))))) << "below the lower bound";
  EXPECT_FALSE(reddish(px(img, at(ax.to_pixel(r.s, 0.5 * (up + r.d)))))) << "inside the road";
  EXPECT_LE(color_distance(px(img, at(ax.to_pixel(r.s, r.d))), colors::blue), 60);
}

TEST(RunPlots, SpeedPlotShowsSpeedAndLimit) {
  const std::vector<StepRecord> rs = synthetic_run();
  auto figs = run_figures(rs, VehicleParams{}, "");
  Figure& speed = figs[0].second;
  const cv::Mat& img = speed.render();
  Axes& ax = speed.axes();
  EXPECT_DOUBLE_EQ(ax.yrange().lo, 0.0);
  EXPECT_LE(color_distance(px(img, at(ax.to_pixel(rs[40].s, rs[40].v))), colors::blue), 60);
  EXPECT_GE(ax.yrange().hi, 22.2);
}

// The steps outside the guarantee are marked on the speed profile: relaxed terminal
// sets (orange triangles) and candidate-infeasible steps (red crosses).
TEST(RunPlots, SpeedPlotMarksRelaxedAndCandidateInfeasibleSteps) {
  std::vector<StepRecord> rs = synthetic_run();
  rs[40].terminal_relaxed = 1;
  rs[80].candidate = "terminal:envelope-row";
  auto figs = run_figures(rs, VehicleParams{}, "");
  Figure& speed = figs[0].second;
  const cv::Mat& img = speed.render();
  Axes& ax = speed.axes();
  EXPECT_LE(color_distance(px(img, at(ax.to_pixel(rs[40].s, rs[40].v))), colors::orange), 60);
  EXPECT_LE(color_distance(px(img, at(ax.to_pixel(rs[80].s, rs[80].v))), colors::red), 60);
  EXPECT_LE(color_distance(px(img, at(ax.to_pixel(rs[60].s, rs[60].v))), colors::blue), 60);  // unmarked
}

TEST(RunPlots, WritesAllFilesWithTheirSizes) {
  const fs::path dir = scratch("run") / "plots";
  const auto paths = write_run_plots(synthetic_run(), VehicleParams{}, dir.string(), "synthetic");
  ASSERT_EQ(paths.size(), 5u);
  for (const std::string& p : paths) {
    ASSERT_TRUE(fs::exists(p)) << p;
    const cv::Mat img = cv::imread(p);
    EXPECT_EQ(img.cols, 1200) << p;
    EXPECT_GE(img.rows, 500) << p;
  }
  EXPECT_EQ(cv::imread((dir / "inputs.png").string()).rows, 960);
  // An empty run still plots ("no data").
  EXPECT_EQ(write_run_plots({}, VehicleParams{}, (scratch("run") / "empty").string(), "").size(), 5u);
  EXPECT_THROW(write_run_plots({}, VehicleParams{}, "/nonexistent-folder/plots", ""), InputError);
}

// With a vehicle ahead at some steps, a sixth figure: the gap (blue) over time, with
// the cut-in steps marked (red), and the ego's speed beside the leader's.
TEST(RunPlots, LeaderPlotShowsTheGapAndBothSpeeds) {
  std::vector<StepRecord> rs = synthetic_run();
  for (std::size_t i = 60; i < 160; ++i) {
    rs[i].leader_id = "car";
    rs[i].leader_gap = 20.0 + 0.1 * static_cast<double>(i);
    rs[i].leader_speed = 4.0;
    rs[i].cut_in = i >= 100 && i < 110;
  }
  auto figs = run_figures(rs, VehicleParams{}, "");
  ASSERT_EQ(figs.size(), 6u);
  ASSERT_EQ(figs[5].first, "leader.png");
  Figure& fig = figs[5].second;
  const cv::Mat& img = fig.render();
  Axes& gap = fig.axes(0, 0);
  Axes& speed = fig.axes(1, 0);
  EXPECT_LE(color_distance(px(img, at(gap.to_pixel(rs[80].t, rs[80].leader_gap))), colors::blue), 60);
  EXPECT_LE(color_distance(px(img, at(gap.to_pixel(rs[105].t, rs[105].leader_gap))), colors::red), 60);
  EXPECT_LE(color_distance(px(img, at(speed.to_pixel(rs[30].t, rs[30].v))), colors::blue), 60);
  EXPECT_LE(color_distance(px(img, at(speed.to_pixel(rs[130].t, 4.0))), colors::orange), 60);
}

TEST(RunPlots, OverlayLabelsEveryRun) {
  std::vector<LabelledRun> runs{{"dd-adaptive @ 2 s", synthetic_run()}, {"zero-velocity @ 2 s", synthetic_run(200)}};
  for (StepRecord& r : runs[1].records) r.v *= 0.5;
  auto figs = overlay_figures(runs, VehicleParams{}, "compare");
  ASSERT_EQ(figs.size(), 2u);
  Figure& speed = figs[0].second;
  const cv::Mat& img = speed.render();
  Axes& ax = speed.axes();
  EXPECT_GT(ink(img, ax.legend_rect()), 200);
  const StepRecord& a = runs[0].records[40];
  EXPECT_LE(color_distance(px(img, at(ax.to_pixel(a.s, a.v))), colors::cycle(0)), 60);
  const fs::path prefix = scratch("overlay") / "cmp";
  const auto paths = write_run_overlay(runs, VehicleParams{}, prefix.string(), "");
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_TRUE(fs::exists(prefix.string() + "_speed.png"));
  EXPECT_TRUE(fs::exists(prefix.string() + "_lateral.png"));
}

// ---------------------------------------------------------------------------------
// Kernel plots.

// A synthetic kernel: safe iff inside K^0 and v below a d-dependent bound.
Kernel synthetic_kernel() {
  Kernel k;
  k.spec = paper_spec(VehicleParams{}, {1.25, 1.25}, 0.05, 21, 17, 15);
  const KernelSpec& s = k.spec;
  k.safe.assign(static_cast<std::size_t>(s.cell_count()), 0);
  for (int iv = 0; iv < s.v.n; ++iv)
    for (int imu = 0; imu < s.mu.n; ++imu)
      for (int id = 0; id < s.d.n; ++id) {
        const double d = s.d.value(id), mu = s.mu.value(imu), v = s.v.value(iv);
        k.safe[static_cast<std::size_t>(s.index(id, imu, iv))] = s.in_constraint_set(d, mu) && v < 4.0 - 5 * std::abs(d) - 10 * std::abs(mu);
      }
  return k;
}

TEST(KernelPlots, SliceCategories) {
  const Kernel k = synthetic_kernel();
  const KernelSpec& s = k.spec;
  const KernelSlice sl = kernel_slice(k, SlicePlane::d_mu, 1.0);
  EXPECT_NEAR(sl.fixed, s.v.value(s.v.nearest(1.0)), 1e-12);
  ASSERT_EQ(sl.cells.cols, s.d.n);
  ASSERT_EQ(sl.cells.rows, s.mu.n);
  const int iv = s.v.nearest(1.0);
  for (int imu = 0; imu < s.mu.n; ++imu)
    for (int id = 0; id < s.d.n; ++id) {
      const bool safe = k.safe[static_cast<std::size_t>(s.index(id, imu, iv))];
      const bool road = s.in_constraint_set(s.d.value(id), s.mu.value(imu));
      EXPECT_EQ(sl.cells(imu, id), safe ? kSafe : road ? kRoadNotSafe : kOutsideRoad);
    }
  // Out-of-range slice values clamp to the axis.
  EXPECT_NEAR(kernel_slice(k, SlicePlane::d_mu, 1e6).fixed, s.v.end, 1e-12);
}

TEST(KernelPlots, SafeCellsHaveTheSafeColour) {
  const Kernel k = synthetic_kernel();
  const KernelSpec& s = k.spec;
  Figure fig = kernel_figure(k, 1.0, "synthetic kernel");
  const cv::Mat& img = fig.render();
  EXPECT_EQ(img.cols, 1900);
  const Color safe = kernel_categories()[kSafe].color, road = kernel_categories()[kRoadNotSafe].color;
  int safe_cells = 0;
  // d-v at mu = 0 (panel 0): every cell centre away from the dashed Z_DD line.
  Axes& dv = fig.axes(0, 0);
  const int imu0 = s.mu.nearest(0.0);
  for (int iv = 0; iv < s.v.n; ++iv)
    for (int id = 0; id < s.d.n; ++id) {
      const double d = s.d.value(id), v = s.v.value(iv);
      const double line = dv.to_pixel(d, dd_speed_bound(d, s.kappa_max, s.v.end, s.car)).y;
      if (std::abs(dv.to_pixel(d, v).y - line) < 5) continue;  // under the Z_DD line
      const Color c = px(img, at(dv.to_pixel(d, v)));
      const bool is_safe = k.safe[static_cast<std::size_t>(s.index(id, imu0, iv))];
      EXPECT_EQ(c, is_safe ? safe : road) << id << ", " << iv;
      safe_cells += is_safe;
    }
  EXPECT_GT(safe_cells, 10);
  // d-mu at v = 1 (panel 2).
  Axes& dm = fig.axes(0, 2);
  const int iv = s.v.nearest(1.0);
  for (int imu = 0; imu < s.mu.n; ++imu)
    for (int id = 0; id < s.d.n; ++id) {
      const bool is_safe = k.safe[static_cast<std::size_t>(s.index(id, imu, iv))];
      EXPECT_EQ(px(img, at(dm.to_pixel(s.d.value(id), s.mu.value(imu)))) == safe, is_safe) << id << ", " << imu;
    }
  EXPECT_GT(ink(img, fig.legend_rect()), 100);
  EXPECT_GE(fig.legend_rect().y, dm.plot_rect().br().y);
}

TEST(KernelPlots, CompareMarksDisagreements) {
  const Kernel k = synthetic_kernel();
  const KernelSpec& s = k.spec;
  // The "other" set: the kernel shifted to lower speed (so some cells are grid-only).
  const SetPredicate other = [&](double d, double mu, double v) { return kernel_contains(k, {d, mu, v + 1.0}); };
  Figure fig = compare_figure(k, other, "net", kAuto, "compare");
  const cv::Mat& img = fig.render();
  Axes& dv = fig.axes(1, 0);
  const int imu0 = s.mu.nearest(0.0);
  int fn = 0;
  for (int iv = 0; iv < s.v.n; ++iv)
    for (int id = 0; id < s.d.n; ++id) {
      const bool g = k.safe[static_cast<std::size_t>(s.index(id, imu0, iv))];
      const bool n = other(s.d.value(id), s.mu.value(imu0), s.v.value(iv));
      if (g && !n) {
        EXPECT_EQ(px(img, at(dv.to_pixel(s.d.value(id), s.v.value(iv)))), (Color{255, 170, 60}));
        ++fn;
      }
    }
  EXPECT_GT(fn, 0);
}

}  // namespace
}  // namespace advroad
