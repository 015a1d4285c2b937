#include "plot/fleet_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace advroad {
namespace {

constexpr int kBins = 12;

struct Bins {
  double lo = 0.0, width = 1.0;
  int count = kBins;
};

// Bins spanning every group's finite values (one of width 1 when they are all equal).
Bins common_bins(const std::vector<const std::vector<double>*>& samples) {
  double lo = INFINITY, hi = -INFINITY;
  for (const std::vector<double>* s : samples)
    for (double v : *s)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) return {};
  if (hi - lo < 1e-9) return {lo - 0.5, 1.0, 1};
  return {lo, (hi - lo) / kBins, kBins};
}

// The fraction of `values` per bin, as the outline of the histogram's bars (x: bin
// edges, each twice).
void histogram(const std::vector<double>& values, const Bins& bins, std::vector<double>& x, std::vector<double>& y) {
  std::vector<int> counts(static_cast<std::size_t>(bins.count), 0);
  int total = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    const int i = std::clamp(static_cast<int>(std::floor((v - bins.lo) / bins.width)), 0, bins.count - 1);
    ++counts[static_cast<std::size_t>(i)];
    ++total;
  }
  x.clear();
  y.clear();
  for (int i = 0; i < bins.count; ++i) {
    const double fraction = total > 0 ? counts[static_cast<std::size_t>(i)] / static_cast<double>(total) : 0.0;
    const double left = bins.lo + i * bins.width;
    x.insert(x.end(), {left, left, left + bins.width, left + bins.width});
    y.insert(y.end(), {0.0, fraction, fraction, 0.0});
  }
}

double mean(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++n;
  return n > 0 ? sum / n : NAN;
}

void distribution_panel(plot::Axes& ax, const std::vector<TripGroup>& groups, std::vector<double> TripGroup::*field,
                        const std::string& what, const char* unit) {
  ax.xlabel(what + " [" + unit + "]").ylabel("fraction of the group's trips").ylim(0, plot::kAuto).legend(plot::LegendLoc::above);
  std::vector<const std::vector<double>*> samples;
  for (const TripGroup& g : groups) samples.push_back(&(g.*field));
  const Bins bins = common_bins(samples);
  std::vector<double> x, y;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const std::vector<double>& values = groups[i].*field;
    const plot::Color color = plot::colors::cycle(static_cast<int>(i));
    histogram(values, bins, x, y);
    for (std::size_t bar = 0; bar + 3 < x.size(); bar += 4)  // a band per bar: the outline's x repeat at the edges
      if (y[bar + 1] > 0) ax.fill_between({x[bar], x[bar + 2]}, {0.0, 0.0}, {y[bar + 1], y[bar + 1]}, color, 0.25);
    const double m = mean(values);
    const std::string label = std::isfinite(m) ? fmt::format("{} ({} trips, mean {:.2f} {})", groups[i].label, values.size(), m, unit)
                                               : fmt::format("{} (no trips)", groups[i].label);
    ax.plot(x, y, {.color = color, .width = 2.0, .label = label});
  }
}

}  // namespace

plot::Figure fleet_trips_figure(const std::vector<TripGroup>& groups, const std::string& title) {
  plot::Figure fig(1400, 560, 1, 2);
  fig.title(title);
  distribution_panel(fig.axes(0, 0).title("average speed of the trips"), groups, &TripGroup::mean_speed_mps, "average speed", "m/s");
  distribution_panel(fig.axes(0, 1).title("time loss of the trips"), groups, &TripGroup::time_loss_s, "time loss", "s");
  return fig;
}

plot::Figure share_study_figure(const std::vector<double>& shares, const std::vector<ShareSeries>& time_loss,
                                const std::vector<ShareSeries>& speed, const std::string& title) {
  plot::Figure fig(1400, 560, 1, 2);
  fig.title(title);
  const plot::LineStyle styles[] = {plot::LineStyle::solid, plot::LineStyle::dashed, plot::LineStyle::dotted};
  const plot::Marker markers[] = {plot::Marker::circle, plot::Marker::square, plot::Marker::triangle};
  auto panel = [&](plot::Axes& ax, const std::vector<ShareSeries>& series, const std::string& ylabel) {
    ax.xlabel("share of the cars driven by the controller").ylabel(ylabel).xlim(-0.05, 1.05).ylim(0, plot::kAuto);
    ax.legend(plot::LegendLoc::above);
    for (std::size_t i = 0; i < series.size(); ++i)
      ax.plot(shares, series[i].values,
              {.color = plot::colors::cycle(static_cast<int>(i)), .line = styles[i % 3], .width = 2.0, .marker = markers[i % 3],
               .marker_size = 5, .label = series[i].label});
  };
  panel(fig.axes(0, 0).title("mean time loss"), time_loss, "mean time loss [s]");
  panel(fig.axes(0, 1).title("mean speed"), speed, "mean speed [m/s]");
  return fig;
}

}  // namespace advroad
