#include "plot/falsify_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace advroad {

plot::Figure falsify_progress_figure(const std::vector<double>& objective, const std::vector<bool>& valid,
                                     const std::vector<double>& best_so_far, const std::string& title) {
  plot::Figure fig(1100, 600);
  fig.title(title);
  plot::Axes& ax = fig.axes();
  ax.xlabel("evaluation").ylabel("smallest edge margin [m]").legend(plot::LegendLoc::upper_right);
  std::vector<double> xs, ys, bx, by;
  for (std::size_t i = 0; i < objective.size(); ++i) {
    if (valid[i]) {
      xs.push_back(static_cast<double>(i));
      ys.push_back(objective[i]);
    }
    if (std::isfinite(best_so_far[i])) {
      bx.push_back(static_cast<double>(i));
      by.push_back(best_so_far[i]);
    }
  }
  ax.plot(xs, ys, {.color = plot::colors::grey, .line = plot::LineStyle::none, .marker = plot::Marker::circle,
                   .marker_size = 3, .label = "evaluation"});
  ax.plot(bx, by, {.color = plot::colors::red, .label = "best so far"});
  ax.hline(0.0, {.color = plot::colors::black, .line = plot::LineStyle::dashed, .width = 1.0, .label = "lane edge"});
  return fig;
}

plot::Figure falsify_road_figure(const Road& road, const std::vector<StepRecord>& records, const std::string& title) {
  plot::Figure fig(1100, 900);
  fig.title(title);
  plot::Axes& ax = fig.axes();
  ax.xlabel("x [m]").ylabel("y [m]").legend(plot::LegendLoc::best);
  std::vector<double> cx, cy, lx, ly, rx, ry;
  for (double s = road.start(); s <= road.length(); s += 0.5) {
    const Pose2 p = road.pose(s);
    const LaneWidths w = road.widths(s);
    const double nx = -std::sin(p.heading), ny = std::cos(p.heading);
    cx.push_back(p.x);
    cy.push_back(p.y);
    lx.push_back(p.x + w.left * nx);
    ly.push_back(p.y + w.left * ny);
    rx.push_back(p.x - w.right * nx);
    ry.push_back(p.y - w.right * ny);
  }
  ax.plot(cx, cy, {.color = plot::colors::grey, .line = plot::LineStyle::dashed, .width = 1.0, .label = "centreline"});
  ax.plot(lx, ly, {.color = plot::colors::black, .width = 1.0, .label = "lane edges"});
  ax.plot(rx, ry, {.color = plot::colors::black, .width = 1.0});
  std::vector<double> px, py;
  for (const StepRecord& r : records) {
    px.push_back(r.x);
    py.push_back(r.y);
  }
  ax.plot(px, py, {.color = plot::colors::blue, .label = "car (centre)"});
  if (!records.empty()) {
    const auto worst = std::min_element(records.begin(), records.end(),
                                        [](const StepRecord& a, const StepRecord& b) { return a.edge_margin < b.edge_margin; });
    ax.plot({worst->x}, {worst->y}, {.color = plot::colors::red, .line = plot::LineStyle::none, .marker = plot::Marker::cross,
                                     .marker_size = 8, .label = fmt::format("smallest margin {:.3f} m", worst->edge_margin)});
  }
  return fig;
}

}  // namespace advroad
