// Axes: the content a panel collects and its layout (limits, ticks, margins, the
// header and legend sizes). Its drawing is in axes_draw.cpp.
#include "plot/figure.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "plot/primitives.hpp"

namespace advroad::plot {
using namespace detail;
namespace {

struct Extent {
  double lo = kInf, hi = -kInf;
  void add(double v) {
    if (!finite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

// Limits from the data extent and the fixed ends (NaN = automatic).
Range resolve(Extent e, double fixed_lo, double fixed_hi, double pad) {
  const bool flo = finite(fixed_lo), fhi = finite(fixed_hi);
  if (flo && fhi && fixed_hi > fixed_lo) return {fixed_lo, fixed_hi};
  if (flo) e.lo = fixed_lo, e.hi = std::max(e.empty() ? fixed_lo : e.hi, fixed_lo);
  if (fhi) e.hi = fixed_hi, e.lo = std::min(e.empty() ? fixed_hi : e.lo, fixed_hi);
  Range r = e.empty() ? Range{0, 1} : autoscale_range(e.lo, e.hi, pad);
  if (flo) r.lo = fixed_lo;
  if (fhi) r.hi = fixed_hi;
  if (!(r.hi > r.lo)) r.hi = r.lo + 1;
  return r;
}

}  // namespace

// ---------------------------------------------------------------------------------
// Axes: content.

Axes& Axes::title(std::string text) { return title_ = std::move(text), *this; }
Axes& Axes::xlabel(std::string text) { return xlabel_ = std::move(text), *this; }
Axes& Axes::ylabel(std::string text) { return ylabel_ = std::move(text), *this; }
Axes& Axes::xlim(double lo, double hi) { return xlo_ = lo, xhi_ = hi, *this; }
Axes& Axes::ylim(double lo, double hi) { return ylo_ = lo, yhi_ = hi, *this; }
Axes& Axes::padding(double xf, double yf) { return xpad_ = xf, ypad_ = yf, *this; }
Axes& Axes::legend(LegendLoc loc) { return legend_loc_ = loc, *this; }
Axes& Axes::grid(bool on) { return grid_ = on, *this; }

int Axes::plot(std::vector<double> x, std::vector<double> y, Style style) {
  const std::size_t n = std::min(x.size(), y.size());
  x.resize(n), y.resize(n);
  Series s{std::move(x), std::move(y), style, style.color ? *style.color : colors::cycle(next_color_++)};
  series_.push_back(std::move(s));
  return static_cast<int>(series_.size()) - 1;
}

int Axes::hline(double y, Style style) {
  Series s{{}, {y}, style, style.color ? *style.color : colors::cycle(next_color_++), true};
  series_.push_back(std::move(s));
  return static_cast<int>(series_.size()) - 1;
}

void Axes::fill_between(std::vector<double> x, std::vector<double> lo, std::vector<double> hi, Color color, double alpha,
                        std::string label) {
  const std::size_t n = std::min({x.size(), lo.size(), hi.size()});
  x.resize(n), lo.resize(n), hi.resize(n);
  bands_.push_back({std::move(x), std::move(lo), std::move(hi), color, std::clamp(alpha, 0.0, 1.0), std::move(label)});
}

void Axes::cells(cv::Mat1b index, CellGrid grid, std::vector<Category> categories) {
  Raster r;
  r.index = index.clone();
  r.grid = grid;
  r.categories = std::move(categories);
  rasters_.push_back(std::move(r));
}

void Axes::heatmap(cv::Mat1d values, CellGrid grid, double vmin, double vmax, std::string bar_label) {
  Raster r;
  r.index = values.clone();
  r.grid = grid;
  r.vmin = vmin;
  r.vmax = vmax > vmin ? vmax : vmin + 1;
  r.bar_label = std::move(bar_label);
  r.continuous = true;
  rasters_.push_back(std::move(r));
}

void Axes::note(std::string text) { note_ = std::move(text); }

bool Axes::has_content() const {
  if (!rasters_.empty()) return true;
  for (const Series& s : series_)
    for (std::size_t i = 0; i < s.y.size(); ++i)
      if (finite(s.y[i]) && (s.horizontal || finite(s.x[i]))) return true;
  for (const Band& b : bands_)
    for (std::size_t i = 0; i < b.x.size(); ++i)
      if (finite(b.x[i]) && !std::isnan(b.lo[i]) && !std::isnan(b.hi[i])) return true;
  return false;
}

Range Axes::raster_x(const Raster& r) const {
  const int n = r.index.cols;
  const double dx = n > 1 ? (r.grid.x1 - r.grid.x0) / (n - 1) : 1.0;
  return {r.grid.x0 - dx / 2, r.grid.x1 + dx / 2};
}

Range Axes::raster_y(const Raster& r) const {
  const int n = r.index.rows;
  const double dy = n > 1 ? (r.grid.y1 - r.grid.y0) / (n - 1) : 1.0;
  return {r.grid.y0 - dy / 2, r.grid.y1 + dy / 2};
}

// ---------------------------------------------------------------------------------
// Axes: layout.

void Axes::resolve_limits() {
  Extent ex, ey;
  const bool fixed_x = finite(xlo_) || finite(xhi_);
  auto x_visible = [&](double x) { return !fixed_x || ((!finite(xlo_) || x >= xlo_) && (!finite(xhi_) || x <= xhi_)); };
  for (const Series& s : series_) {
    if (!s.style.autoscale) continue;
    if (s.horizontal) {
      ey.add(s.y[0]);
      continue;
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!finite(s.x[i]) || !finite(s.y[i])) continue;
      ex.add(s.x[i]);
      if (x_visible(s.x[i])) ey.add(s.y[i]);
    }
  }
  for (const Band& b : bands_) {
    for (std::size_t i = 0; i < b.x.size(); ++i) {
      if (!finite(b.x[i]) || (!finite(b.lo[i]) && !finite(b.hi[i]))) continue;
      ex.add(b.x[i]);
      if (x_visible(b.x[i])) ey.add(b.lo[i]), ey.add(b.hi[i]);
    }
  }
  double xpad = xpad_, ypad = ypad_;
  for (const Raster& r : rasters_) {
    const Range rx = raster_x(r), ry = raster_y(r);
    ex.add(rx.lo), ex.add(rx.hi), ey.add(ry.lo), ey.add(ry.hi);
    xpad = ypad = 0;
  }
  xr_ = resolve(ex, xlo_, xhi_, xpad);
  yr_ = resolve(ey, ylo_, yhi_, ypad);
  xticks_ = nice_ticks(xr_.lo, xr_.hi, 8);
  yticks_ = nice_ticks(yr_.lo, yr_.hi, 6);
  xstep_ = nice_step(xr_.span(), 8);
  ystep_ = nice_step(yr_.span(), 6);
  xexp_ = axis_exponent(xr_);
  yexp_ = axis_exponent(yr_);
}

std::vector<Axes::Entry> Axes::legend_entries() const {
  std::vector<Entry> entries;
  for (const Series& s : series_)
    if (!s.style.label.empty())
      entries.push_back({s.style.label, s.color, false, s.style.line, s.style.width, s.style.marker, s.style.marker_size, 1.0});
  for (const Band& b : bands_)
    if (!b.label.empty()) entries.push_back({.label = b.label, .color = b.color, .swatch = true, .alpha = b.alpha});
  for (const Raster& r : rasters_)
    for (const Category& c : r.categories)
      if (!c.label.empty()) entries.push_back({.label = c.label, .color = c.color, .swatch = true});
  return entries;
}

int Axes::legend_width() const {
  int w = 0;
  for (const Entry& e : legend_entries()) w = std::max(w, text_size(e.label, kTickFont).width);
  return w == 0 ? 0 : w + kSample + 8 + 2 * 8;
}

void Axes::layout_header(int plot_width) {
  header_rows_.clear();
  header_lines_ = 0;
  note_own_line_ = false;
  const std::vector<Entry> entries = legend_entries();
  const int avail = std::max(100, plot_width - 40);
  if (legend_loc_ == LegendLoc::above && !entries.empty()) {
    std::vector<int> row;
    int w = 0;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const int ew = kSample + 6 + text_size(entries[i].label, kTickFont).width;
      if (!row.empty() && w + kEntryGap + ew > avail) {
        header_rows_.push_back(row);
        row.clear();
        w = 0;
      }
      w += (row.empty() ? 0 : kEntryGap) + ew;
      row.push_back(static_cast<int>(i));
    }
    header_rows_.push_back(row);
  }
  header_lines_ = static_cast<int>(header_rows_.size());
  if (!note_.empty()) {
    if (header_rows_.empty()) {
      header_lines_ = 1;
    } else {
      int first = 0;
      for (int i : header_rows_[0]) first += kSample + 6 + text_size(entries[static_cast<std::size_t>(i)].label, kTickFont).width + kEntryGap;
      note_own_line_ = text_size(note_, kTickFont).width + 30 + first > avail;
      header_lines_ += note_own_line_ ? 1 : 0;
    }
  }
}

Axes::Margins Axes::measure(int cell_width) {
  const int th = text_height();
  Margins m;
  ytick_width_ = 0;
  const double ys = std::pow(10.0, -yexp_);
  for (double t : yticks_) ytick_width_ = std::max(ytick_width_, text_size(format_tick(t * ys, ystep_ * ys), kTickFont).width);
  m.left = 10 + (ylabel_.empty() ? 0 : text_size(ylabel_, kLabelFont).height + 14) + ytick_width_ + 6 + kTickLen;
  m.bottom = kTickLen + 6 + th + (xlabel_.empty() ? 0 : 14 + text_size(xlabel_, kLabelFont).height) + 12;
  m.right = 24;
  // The last x tick label may stick out of the plot.
  if (!xticks_.empty()) {
    const double xs = std::pow(10.0, -xexp_);
    m.right = std::max(m.right, text_size(format_tick(xticks_.back() * xs, xstep_ * xs), kTickFont).width / 2 + 8);
  }
  for (const Raster& r : rasters_) {
    if (!r.continuous) continue;
    int w = 0;
    const double step = nice_step(r.vmax - r.vmin, 5);
    for (double t : nice_ticks(r.vmin, r.vmax, 5)) w = std::max(w, text_size(format_tick(t, step), kTickFont).width);
    m.right = 16 + 18 + kTickLen + 4 + w + 10 + (r.bar_label.empty() ? 0 : text_size(r.bar_label, kLabelFont).height + 12);
    break;
  }
  if (legend_loc_ == LegendLoc::outside_right) m.right += legend_width() + 12;
  layout_header(cell_width - m.left - m.right);
  m.top = 12 + (title_.empty() ? 0 : text_size(title_, kTitleFont).height + 12) + header_lines_ * kHeaderRow +
          (header_lines_ > 0 ? 4 : 0) + (yexp_ && title_.empty() && header_lines_ == 0 ? th + 6 : 0);
  return m;
}

cv::Point2d Axes::to_pixel(double x, double y) const {
  const double u = (x - xr_.lo) / xr_.span() * (rect_.width - 1);
  const double v = (yr_.hi - y) / yr_.span() * (rect_.height - 1);
  return {rect_.x + u, rect_.y + v};
}

}  // namespace advroad::plot
