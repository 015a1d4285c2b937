#include "plot/run_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "model/error.hpp"

namespace advroad {
namespace {

using namespace plot;
namespace fs = std::filesystem;

constexpr int kWidth = 1200;
constexpr int kPanelHeight = 500;
const Color kOutside{214, 39, 40};

std::vector<double> column(const std::vector<StepRecord>& rs, double StepRecord::*field) {
  std::vector<double> out;
  out.reserve(rs.size());
  for (const StepRecord& r : rs) out.push_back(r.*field);
  return out;
}

template <typename F>
std::vector<double> map(const std::vector<StepRecord>& rs, F f) {
  std::vector<double> out;
  out.reserve(rs.size());
  for (const StepRecord& r : rs) out.push_back(f(r));
  return out;
}

std::string heading(const std::string& title, const std::string& what) { return title.empty() ? what : title + ": " + what; }

Figure speed_figure(const std::vector<StepRecord>& rs, const std::string& title) {
  Figure fig(kWidth, kPanelHeight);
  fig.title(heading(title, "speed profile"));
  Axes& ax = fig.axes();
  ax.legend(LegendLoc::above);
  ax.xlabel("distance along the path s [m]").ylabel("speed [m/s]").ylim(0, kAuto);
  ax.plot(column(rs, &StepRecord::s), column(rs, &StepRecord::speed_limit),
          {.color = colors::red, .line = LineStyle::dashed, .label = "speed limit"});
  ax.plot(column(rs, &StepRecord::s), column(rs, &StepRecord::v), {.color = colors::blue, .label = "speed v"});
  // The steps the guarantee does not cover: a relaxed terminal set, a candidate that
  // violates the step's constraints.
  std::vector<double> relaxed_s, relaxed_v, broken_s, broken_v;
  for (const StepRecord& r : rs) {
    if (r.terminal_relaxed) relaxed_s.push_back(r.s), relaxed_v.push_back(r.v);
    if (r.candidate != "none" && r.candidate != "ok") broken_s.push_back(r.s), broken_v.push_back(r.v);
  }
  if (!relaxed_s.empty())
    ax.plot(relaxed_s, relaxed_v,
            {.color = colors::orange, .line = LineStyle::none, .marker = Marker::triangle, .label = "terminal set relaxed"});
  if (!broken_s.empty())
    ax.plot(broken_s, broken_v,
            {.color = colors::red, .line = LineStyle::none, .marker = Marker::cross, .marker_size = 5, .label = "candidate infeasible"});
  if (!rs.empty()) {
    double vmax = 0;
    for (const StepRecord& r : rs) vmax = std::max(vmax, r.v);
    ax.note(fmt::format("top speed {:.2f} m/s", vmax) + fmt::format(", {:.0f} m driven", rs.back().s - rs.front().s) +
            fmt::format(", {} relaxed terminal steps, {} candidate-infeasible steps", relaxed_s.size(), broken_s.size()));
  }
  return fig;
}

Figure lateral_figure(const std::vector<StepRecord>& rs, const VehicleParams& car, const std::string& title) {
  Figure fig(kWidth, kPanelHeight);
  fig.title(heading(title, "lateral offset and heading-dependent road bounds"));
  Axes& ax = fig.axes();
  ax.legend(LegendLoc::above);
  ax.xlabel("distance along the path s [m]").ylabel("lateral offset d [m]").padding(0.02, 0.12);
  const std::vector<double> s = column(rs, &StepRecord::s);
  const std::vector<double> up = map(rs, [&](const StepRecord& r) { return road_bound_upper(r.mu, r.lane_left, car); });
  const std::vector<double> lo = map(rs, [&](const StepRecord& r) { return road_bound_lower(r.mu, r.lane_right, car); });
  const std::vector<double> inf(rs.size(), kInf), minf(rs.size(), -kInf);
  ax.fill_between(s, up, inf, kOutside, 0.22, "car leaves the lane");
  ax.fill_between(s, minf, lo, kOutside, 0.22);
  ax.hline(0.0, {.color = colors::grey, .line = LineStyle::dotted, .width = 1});
  ax.plot(s, up, {.color = colors::black, .width = 1, .label = "road bounds at the logged mu"});
  ax.plot(s, lo, {.color = colors::black, .width = 1});
  ax.plot(s, column(rs, &StepRecord::d), {.color = colors::blue, .label = "lateral offset d"});
  if (!rs.empty()) {
    double margin = rs.front().edge_margin;
    for (const StepRecord& r : rs) margin = std::min(margin, r.edge_margin);
    ax.note(fmt::format("smallest corner-to-edge margin {:.3f} m", margin));
  }
  return fig;
}

Figure curvature_figure(const std::vector<StepRecord>& rs, const std::string& title) {
  Figure fig(kWidth, kPanelHeight);
  fig.title(heading(title, "path curvature and the adversary's bound kmax"));
  Axes& ax = fig.axes();
  ax.legend(LegendLoc::above);
  ax.xlabel("distance along the path s [m]").ylabel("curvature [1/m]").padding(0.02, 0.1);
  const std::vector<double> s = column(rs, &StepRecord::s);
  const std::vector<double> used = column(rs, &StepRecord::kmax_used), ahead = column(rs, &StepRecord::kmax_ahead);
  const std::vector<double> neg_used = map(rs, [](const StepRecord& r) { return -r.kmax_used; });
  const std::vector<double> neg_ahead = map(rs, [](const StepRecord& r) { return -r.kmax_ahead; });
  ax.fill_between(s, neg_used, used, colors::orange, 0.12, "adversary range [-kmax, kmax] used");
  // Where the smoothed kmax lags below the true maximum ahead.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> gap_lo(rs.size()), gap_hi(rs.size()), ngap_lo(rs.size()), ngap_hi(rs.size());
  bool any_gap = false;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const bool gap = rs[i].kmax_used < rs[i].kmax_ahead;
    any_gap = any_gap || gap;
    gap_lo[i] = gap ? rs[i].kmax_used : nan;
    gap_hi[i] = gap ? rs[i].kmax_ahead : nan;
    ngap_lo[i] = gap ? -rs[i].kmax_ahead : nan;
    ngap_hi[i] = gap ? -rs[i].kmax_used : nan;
  }
  if (any_gap) {
    ax.fill_between(s, gap_lo, gap_hi, colors::red, 0.45, "kmax used below the true max ahead");
    ax.fill_between(s, ngap_lo, ngap_hi, colors::red, 0.45);
  }
  ax.plot(s, used, {.color = colors::orange, .label = "kmax used (adaptive, smoothed)"});
  ax.plot(s, neg_used, {.color = colors::orange});
  ax.plot(s, ahead, {.color = colors::green, .line = LineStyle::dashed, .label = "true max |kappa| ahead"});
  ax.plot(s, neg_ahead, {.color = colors::green, .line = LineStyle::dashed});
  ax.plot(s, column(rs, &StepRecord::kappa), {.color = colors::blue, .label = "kappa(s) at the car"});
  return fig;
}

Figure inputs_figure(const std::vector<StepRecord>& rs, const VehicleParams& car, const std::string& title) {
  Figure fig(kWidth, 3 * 320, 3, 1);
  fig.title(heading(title, "inputs and accelerations")).share_x(true);
  const std::vector<double> t = column(rs, &StepRecord::t);
  Axes& steer = fig.axes(0, 0);
  steer.legend(LegendLoc::above);
  steer.ylabel("steering [rad]");
  steer.hline(0.0, {.color = colors::grey, .line = LineStyle::dotted, .width = 1});
  steer.plot(t, column(rs, &StepRecord::delta), {.color = colors::blue, .label = "steering delta"});
  Axes& acc = fig.axes(1, 0);
  acc.legend(LegendLoc::above);
  acc.ylabel("input a [m/s^2]").padding(0.02, 0.1);
  acc.hline(car.accel_max, {.color = colors::red, .line = LineStyle::dashed, .width = 1, .label = "input limits"});
  acc.hline(car.accel_min, {.color = colors::red, .line = LineStyle::dashed, .width = 1});
  acc.plot(t, column(rs, &StepRecord::a), {.color = colors::blue, .label = "acceleration input a"});
  Axes& comb = fig.axes(2, 0);
  comb.legend(LegendLoc::above);
  comb.xlabel("time t [s]").ylabel("combined [m/s^2]").ylim(0, kAuto).padding(0.02, 0.1);
  const std::vector<double> c = map(rs, [](const StepRecord& r) { return std::hypot(r.a_lat, r.a_long); });
  comb.hline(car.a_comb_max, {.color = colors::red, .line = LineStyle::dashed, .label = "a_max (friction circle)"});
  comb.plot(t, map(rs, [](const StepRecord& r) { return std::abs(r.a_lat); }),
            {.color = colors::green, .line = LineStyle::dotted, .width = 2, .label = "|lateral|"});
  comb.plot(t, c, {.color = colors::blue, .label = "combined sqrt(a_lat^2 + a_long^2)"});
  if (!rs.empty()) {
    const double mean = std::accumulate(c.begin(), c.end(), 0.0) / static_cast<double>(c.size());
    comb.note(fmt::format("mean combined {:.3f} m/s^2", mean) + fmt::format(", max {:.3f}", *std::max_element(c.begin(), c.end())));
  }
  return fig;
}

Figure solve_time_figure(const std::vector<StepRecord>& rs, const std::string& title) {
  Figure fig(kWidth, kPanelHeight);
  fig.title(heading(title, "MPC solve time per step"));
  Axes& ax = fig.axes();
  ax.legend(LegendLoc::above);
  ax.xlabel("time t [s]").ylabel("solve time [ms]").ylim(0, kAuto).padding(0.02, 0.1);
  const std::vector<double> t = column(rs, &StepRecord::t);
  const std::vector<double> ms = map(rs, [](const StepRecord& r) { return 1e3 * r.solve_time_s; });
  ax.plot(t, ms, {.color = colors::blue, .width = 1, .label = "solve time"});
  if (!rs.empty()) {
    const double mean = std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size());
    ax.hline(mean, {.color = colors::orange, .line = LineStyle::dashed, .label = fmt::format("mean {:.1f} ms", mean)});
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    const double p95 = sorted[static_cast<std::size_t>(std::ceil(0.95 * sorted.size())) - 1];
    int fallbacks = 0;
    std::vector<double> ft, fy, xt, xy;
    for (std::size_t i = 0; i < rs.size(); ++i) {
      if (rs[i].fallback == Fallback::plan_backup) ft.push_back(t[i]), fy.push_back(ms[i]);
      if (rs[i].fallback == Fallback::failsafe) xt.push_back(t[i]), xy.push_back(ms[i]);
      fallbacks += rs[i].fallback != Fallback::none;
    }
    if (!ft.empty())
      ax.plot(ft, fy, {.color = colors::red, .line = LineStyle::none, .marker = Marker::circle, .label = "fallback: plan backup"});
    if (!xt.empty())
      ax.plot(xt, xy, {.color = colors::black, .line = LineStyle::none, .marker = Marker::cross, .marker_size = 5, .label = "fallback: fail-safe"});
    ax.note(std::to_string(rs.size()) + " steps" + fmt::format(", p95 {:.1f} ms", p95) +
            fmt::format(", max {:.1f} ms", sorted.back()) + ", " + std::to_string(fallbacks) + " fallback steps");
  }
  return fig;
}

// The gap to the leader and the two speeds over time (SUMO runs with a vehicle ahead):
// NaN where there was none, so the lines break there.
Figure leader_figure(const std::vector<StepRecord>& rs, const std::string& title) {
  Figure fig(kWidth, 2 * 400, 2, 1);
  fig.title(heading(title, "the vehicle ahead: gap and speeds")).share_x(true);
  const std::vector<double> t = column(rs, &StepRecord::t);
  Axes& gap = fig.axes(0, 0);
  gap.legend(LegendLoc::above);
  gap.ylabel("gap [m]").ylim(0, kAuto);
  gap.plot(t, column(rs, &StepRecord::leader_gap), {.color = colors::blue, .label = "gap, front bumper to the leader's rear"});
  std::vector<double> cut_t, cut_gap;
  double min_gap = kInf;
  for (const StepRecord& r : rs) {
    if (r.cut_in) cut_t.push_back(r.t), cut_gap.push_back(r.leader_gap);
    if (std::isfinite(r.leader_gap)) min_gap = std::min(min_gap, r.leader_gap);
  }
  if (!cut_t.empty())
    gap.plot(cut_t, cut_gap, {.color = colors::red, .line = LineStyle::none, .marker = Marker::cross, .marker_size = 5,
                              .label = "braking for a cut-in"});
  gap.note(fmt::format("smallest gap {:.2f} m, {} cut-in steps", min_gap, cut_t.size()));
  Axes& speed = fig.axes(1, 0);
  speed.legend(LegendLoc::above);
  speed.xlabel("time t [s]").ylabel("speed [m/s]").ylim(0, kAuto);
  speed.plot(t, column(rs, &StepRecord::leader_speed), {.color = colors::orange, .line = LineStyle::dashed, .label = "leader"});
  speed.plot(t, column(rs, &StepRecord::v), {.color = colors::blue, .label = "ego"});
  return fig;
}

// The road in x-y as the car saw it, each step's reference point r and its left
// normal n recovered from the log: the rear axle is yaw's direction l_r behind the
// logged centre, at (d, mu) from r. Lane centre r - ref_offset n, edges
// r + lane_left n and r - lane_right n (SPEC 8.4).
Figure road_xy_figure(const std::vector<StepRecord>& rs, const VehicleParams& car, const std::string& title) {
  Figure fig(kWidth, 2 * kPanelHeight);
  fig.title(heading(title, "lane centre, reference path and lane edges"));
  Axes& ax = fig.axes();
  ax.legend(LegendLoc::above);
  ax.xlabel("x [m]").ylabel("y [m]");
  std::vector<double> ref_x, ref_y, centre_x, centre_y, left_x, left_y, right_x, right_y;
  for (const StepRecord& r : rs) {
    const double rear_x = r.x - car.rear_to_centre * std::cos(r.yaw), rear_y = r.y - car.rear_to_centre * std::sin(r.yaw);
    const double heading = r.yaw - r.mu, nx = -std::sin(heading), ny = std::cos(heading);
    const double px = rear_x - r.d * nx, py = rear_y - r.d * ny;
    ref_x.push_back(px), ref_y.push_back(py);
    centre_x.push_back(px - r.ref_offset * nx), centre_y.push_back(py - r.ref_offset * ny);
    left_x.push_back(px + r.lane_left * nx), left_y.push_back(py + r.lane_left * ny);
    right_x.push_back(px - r.lane_right * nx), right_y.push_back(py - r.lane_right * ny);
  }
  ax.plot(left_x, left_y, {.color = colors::black, .label = "lane edges"});
  ax.plot(right_x, right_y, {.color = colors::black});
  ax.plot(centre_x, centre_y, {.color = colors::green, .line = LineStyle::dashed, .label = "lane centre"});
  ax.plot(ref_x, ref_y, {.color = colors::blue, .label = "reference path"});
  double largest = 0.0;
  for (const StepRecord& r : rs) largest = std::max(largest, std::abs(r.ref_offset));
  ax.note(fmt::format("largest offset of the reference from the lane centre {:.3f} m", largest));
  return fig;
}

// Whether the reference left the lane centre anywhere (a kinked centre line).
bool had_ref_offset(const std::vector<StepRecord>& rs) {
  return std::any_of(rs.begin(), rs.end(), [](const StepRecord& r) { return std::abs(r.ref_offset) > 1e-4; });
}

bool had_leader(const std::vector<StepRecord>& rs) {
  return std::any_of(rs.begin(), rs.end(), [](const StepRecord& r) { return std::isfinite(r.leader_gap); });
}

void ensure_folder(const std::string& dir) {
  const fs::path p = fs::absolute(dir);
  if (fs::is_directory(p)) return;
  if (fs::exists(p)) throw InputError(dir + ": exists and is not a folder");
  if (!fs::is_directory(p.parent_path())) throw InputError(dir + ": folder " + p.parent_path().string() + " does not exist");
  std::error_code ec;
  fs::create_directory(p, ec);
  if (ec) throw InputError(dir + ": cannot be created (" + ec.message() + ")");
}

}  // namespace

double road_bound_upper(double mu, double w_left, const VehicleParams& car) {
  const double cw = car.half_width() * std::cos(mu) + car.half_length() * std::abs(std::sin(mu));
  return w_left - car.rear_to_centre * std::sin(mu) - cw;
}

double road_bound_lower(double mu, double w_right, const VehicleParams& car) {
  const double cw = car.half_width() * std::cos(mu) + car.half_length() * std::abs(std::sin(mu));
  return -w_right - car.rear_to_centre * std::sin(mu) + cw;
}

std::vector<std::pair<std::string, Figure>> run_figures(const std::vector<StepRecord>& records, const VehicleParams& car,
                                                       const std::string& title) {
  std::vector<std::pair<std::string, Figure>> out;
  out.emplace_back("speed.png", speed_figure(records, title));
  out.emplace_back("lateral.png", lateral_figure(records, car, title));
  out.emplace_back("curvature.png", curvature_figure(records, title));
  out.emplace_back("inputs.png", inputs_figure(records, car, title));
  out.emplace_back("solve_time.png", solve_time_figure(records, title));
  if (had_leader(records)) out.emplace_back("leader.png", leader_figure(records, title));
  if (had_ref_offset(records)) out.emplace_back("road_xy.png", road_xy_figure(records, car, title));
  return out;
}

std::vector<std::string> write_run_plots(const std::vector<StepRecord>& records, const VehicleParams& car, const std::string& out_dir,
                                         const std::string& title) {
  ensure_folder(out_dir);
  std::vector<std::string> paths;
  for (auto& [name, fig] : run_figures(records, car, title)) {
    const std::string path = (fs::path(out_dir) / name).string();
    fig.save(path);
    paths.push_back(path);
  }
  return paths;
}

std::vector<std::pair<std::string, Figure>> overlay_figures(const std::vector<LabelledRun>& runs, const VehicleParams& car,
                                                           const std::string& title) {
  const LineStyle styles[] = {LineStyle::solid, LineStyle::dashed, LineStyle::dotted};
  auto style = [&](std::size_t i, const std::string& label) {
    return Style{.color = colors::cycle(static_cast<int>(i)), .line = styles[i % 3], .width = 2, .label = label};
  };
  Figure speed(kWidth, kPanelHeight);
  speed.title(heading(title, "speed profiles"));
  Axes& sa = speed.axes();
  sa.legend(LegendLoc::above);
  sa.xlabel("distance along the path s [m]").ylabel("speed [m/s]").ylim(0, kAuto);
  Figure lateral(kWidth, kPanelHeight);
  lateral.title(heading(title, "lateral offset"));
  Axes& la = lateral.axes();
  la.legend(LegendLoc::above);
  la.xlabel("distance along the path s [m]").ylabel("lateral offset d [m]").padding(0.02, 0.12);
  if (!runs.empty()) {
    // The limit and the bounds of the run that got furthest (a run that left the road
    // early would cut them short).
    const auto reach = [](const LabelledRun& r) { return r.records.empty() ? -kInf : r.records.back().s; };
    const std::vector<StepRecord>& reference =
        std::max_element(runs.begin(), runs.end(), [&](const LabelledRun& a, const LabelledRun& b) { return reach(a) < reach(b); })
            ->records;
    const std::vector<double> s = column(reference, &StepRecord::s);
    sa.plot(s, column(reference, &StepRecord::speed_limit), {.color = colors::black, .line = LineStyle::dashed, .width = 1, .label = "speed limit"});
    // Bounds at mu = 0 (each run's heading differs; this is the lane less half the car).
    const std::vector<double> up = map(reference, [&](const StepRecord& r) { return road_bound_upper(0.0, r.lane_left, car); });
    const std::vector<double> lo = map(reference, [&](const StepRecord& r) { return road_bound_lower(0.0, r.lane_right, car); });
    la.fill_between(s, up, std::vector<double>(s.size(), kInf), kOutside, 0.22, "outside the road bounds at mu = 0");
    la.fill_between(s, std::vector<double>(s.size(), -kInf), lo, kOutside, 0.22);
    la.plot(s, up, {.color = colors::black, .width = 1});
    la.plot(s, lo, {.color = colors::black, .width = 1});
    la.hline(0.0, {.color = colors::grey, .line = LineStyle::dotted, .width = 1});
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::vector<StepRecord>& rs = runs[i].records;
    sa.plot(column(rs, &StepRecord::s), column(rs, &StepRecord::v), style(i, runs[i].label));
    la.plot(column(rs, &StepRecord::s), column(rs, &StepRecord::d), style(i, runs[i].label));
  }
  std::vector<std::pair<std::string, Figure>> out;
  out.emplace_back("speed", std::move(speed));
  out.emplace_back("lateral", std::move(lateral));
  return out;
}

std::vector<std::string> write_run_overlay(const std::vector<LabelledRun>& runs, const VehicleParams& car, const std::string& prefix,
                                           const std::string& title) {
  std::vector<std::string> paths;
  for (auto& [suffix, fig] : overlay_figures(runs, car, title)) {
    const std::string path = prefix + "_" + suffix + ".png";
    fig.save(path);
    paths.push_back(path);
  }
  return paths;
}

}  // namespace advroad
