#include "plot/figure.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "model/error.hpp"

namespace advroad::plot {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_DUPLEX;
constexpr double kTickFont = 0.5;
constexpr double kLabelFont = 0.56;
constexpr double kTitleFont = 0.62;
constexpr double kFigureTitleFont = 0.72;
constexpr int kTickLen = 5;
constexpr int kSample = 34;     // legend sample width [px]
constexpr int kEntryGap = 22;   // between legend entries in a row
constexpr int kHeaderRow = 22;  // height of a header line (note, legend above)
constexpr int kLineShift = 3;  // sub-pixel bits for cv::line
constexpr double kSub = 1 << kLineShift;

bool finite(double v) { return std::isfinite(v); }

// Liang-Barsky: clips the segment a-b to the box; false when nothing is left.
bool clip_segment(cv::Point2d& a, cv::Point2d& b, double x0, double y0, double x1, double y1) {
  double t0 = 0, t1 = 1;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
    } else {
      const double r = q[i] / p[i];
      if (p[i] < 0) {
        if (r > t1) return false;
        t0 = std::max(t0, r);
      } else {
        if (r < t0) return false;
        t1 = std::min(t1, r);
      }
    }
  }
  const cv::Point2d a0 = a;
  a = a0 + t0 * cv::Point2d(dx, dy);
  b = a0 + t1 * cv::Point2d(dx, dy);
  return true;
}

cv::Point sub(cv::Point2d p) { return {static_cast<int>(std::lround(p.x * kSub)), static_cast<int>(std::lround(p.y * kSub))}; }

void aa_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, Color c, int width) {
  cv::line(img, sub(a), sub(b), c.bgr(), std::max(1, width), cv::LINE_AA, kLineShift);
}

// Draws a polyline (pixel coordinates of `img`) with a dash pattern, clipped to the image.
class PatternPen {
 public:
  PatternPen(cv::Mat& img, Color c, int width, LineStyle style) : img_(img), color_(c), width_(width), style_(style) {
    if (style == LineStyle::dashed) on_ = 10 + 2 * width, off_ = 6 + 2 * width;
    if (style == LineStyle::dotted) on_ = 0.5, off_ = 3.0 + 2.0 * width;
    remaining_ = on_;
  }
  void segment(cv::Point2d a, cv::Point2d b) {
    if (!clip_segment(a, b, -4, -4, img_.cols + 3, img_.rows + 3)) return;
    if (style_ == LineStyle::solid) {
      aa_line(img_, a, b, color_, width_);
      return;
    }
    const double len = cv::norm(b - a);
    if (len <= 0) return;
    const cv::Point2d dir = (b - a) / len;
    double t = 0;
    while (t < len) {
      const double step = std::min(remaining_, len - t);
      if (drawing_) aa_line(img_, a + dir * t, a + dir * (t + step), color_, width_);
      t += step;
      remaining_ -= step;
      if (remaining_ <= 1e-9) {
        drawing_ = !drawing_;
        remaining_ = drawing_ ? on_ : off_;
      }
    }
  }

 private:
  cv::Mat& img_;
  Color color_;
  int width_;
  LineStyle style_;
  double on_ = 1, off_ = 0, remaining_ = 1;
  bool drawing_ = true;
};

void draw_marker(cv::Mat& img, cv::Point2d p, Marker m, int r, Color c) {
  const cv::Scalar col = c.bgr();
  const cv::Point q = sub(p);
  const int R = static_cast<int>(r * kSub);
  switch (m) {
    case Marker::none:
      break;
    case Marker::circle:
      cv::circle(img, q, R, col, cv::FILLED, cv::LINE_AA, kLineShift);
      break;
    case Marker::square:
      cv::rectangle(img, q - cv::Point(R, R), q + cv::Point(R, R), col, cv::FILLED, cv::LINE_AA, kLineShift);
      break;
    case Marker::triangle: {
      std::vector<cv::Point> pts{q + cv::Point(0, -R - R / 4), q + cv::Point(R, R * 3 / 4), q + cv::Point(-R, R * 3 / 4)};
      cv::fillConvexPoly(img, pts, col, cv::LINE_AA, kLineShift);
      break;
    }
    case Marker::diamond: {
      std::vector<cv::Point> pts{q + cv::Point(0, -R - R / 3), q + cv::Point(R, 0), q + cv::Point(0, R + R / 3), q + cv::Point(-R, 0)};
      cv::fillConvexPoly(img, pts, col, cv::LINE_AA, kLineShift);
      break;
    }
    case Marker::cross:
      cv::line(img, q - cv::Point(R, R), q + cv::Point(R, R), col, 2, cv::LINE_AA, kLineShift);
      cv::line(img, q - cv::Point(R, -R), q + cv::Point(R, -R), col, 2, cv::LINE_AA, kLineShift);
      break;
  }
}

void blend_pixel(cv::Vec3b& px, Color c, double alpha) {
  const double col[3] = {double(c.b), double(c.g), double(c.r)};
  for (int k = 0; k < 3; ++k) px[k] = cv::saturate_cast<uchar>(alpha * col[k] + (1 - alpha) * px[k]);
}

// Blends a filled rectangle (alpha) into the image.
void fill_rect(cv::Mat& img, cv::Rect r, Color c, double alpha) {
  r &= cv::Rect(0, 0, img.cols, img.rows);
  if (r.empty()) return;
  cv::Mat roi = img(r);
  if (alpha >= 1) {
    roi.setTo(c.bgr());
    return;
  }
  for (int y = 0; y < roi.rows; ++y)
    for (int x = 0; x < roi.cols; ++x) blend_pixel(roi.at<cv::Vec3b>(y, x), c, alpha);
}

const std::vector<Color>& viridis() {
  static const std::vector<Color> lut = [] {
    cv::Mat ramp(256, 1, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<uchar>(i) = static_cast<uchar>(i);
    cv::Mat col;
    cv::applyColorMap(ramp, col, cv::COLORMAP_VIRIDIS);
    std::vector<Color> out(256);
    for (int i = 0; i < 256; ++i) {
      const cv::Vec3b v = col.at<cv::Vec3b>(i);
      out[i] = {v[2], v[1], v[0]};
    }
    return out;
  }();
  return lut;
}

Color viridis_at(double t) {
  if (!(t >= 0)) t = 0;
  if (t > 1) t = 1;
  return viridis()[static_cast<std::size_t>(std::lround(t * 255))];
}

int decimals_for(double step) {
  for (int d = 0; d <= 12; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) <= 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 12;
}

// Exponent shown beside an axis when its labels would be tiny or huge.
int axis_exponent(Range r) {
  const double m = std::max(std::abs(r.lo), std::abs(r.hi));
  if (!(m > 0) || !finite(m)) return 0;
  const int e = static_cast<int>(std::floor(std::log10(m)));
  return (e <= -4 || e >= 6) ? e : 0;
}

std::string exponent_text(int e) { return "x1e" + std::to_string(e); }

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

int text_height() { return text_size("0", kTickFont).height; }

}  // namespace

// ---------------------------------------------------------------------------------
// Colours, ticks, text.

Color blend(Color fg, Color bg, double alpha) {
  auto mix = [alpha](int f, int b) { return static_cast<int>(std::lround(alpha * f + (1 - alpha) * b)); };
  return {mix(fg.r, bg.r), mix(fg.g, bg.g), mix(fg.b, bg.b)};
}

Color pixel(const cv::Mat& image, int x, int y) {
  const cv::Vec3b v = image.at<cv::Vec3b>(y, x);
  return {v[2], v[1], v[0]};
}

int color_distance(Color a, Color b) { return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)}); }

Color colors::cycle(int i) {
  static const Color cyc[] = {blue, orange, green, red, purple, brown, pink, olive, cyan};
  constexpr int n = sizeof(cyc) / sizeof(cyc[0]);
  return cyc[((i % n) + n) % n];
}

double nice_step(double span, int target) {
  if (!(span > 0) || !finite(span)) return 1.0;
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f < 1.5 ? 1 : f < 2.25 ? 2 : f < 3.5 ? 2.5 : f < 7.5 ? 5 : 10;
  return nice * mag;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!finite(lo) || !finite(hi) || !(hi > lo)) return ticks;
  const double step = nice_step(hi - lo, target);
  const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
  for (double k = k0; k <= k1 && ticks.size() < 1000; k += 1) {
    double v = k * step;
    if (std::abs(v) < step * 1e-9) v = 0;
    ticks.push_back(v);
  }
  return ticks;
}

std::string format_tick(double value, double step) {
  std::string s = fmt::format("{:.{}f}", value, decimals_for(step));
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // "-0.0" -> "0.0"
  return s;
}

Range autoscale_range(double lo, double hi, double padding) {
  if (!finite(lo) || !finite(hi)) return {0, 1};
  if (hi < lo) std::swap(lo, hi);
  const double span = hi - lo;
  if (span <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double w = lo != 0 ? 0.1 * std::abs(lo) : 1.0;
    return {lo - w, hi + w};
  }
  return {lo - padding * span, hi + padding * span};
}

cv::Size text_size(const std::string& text, double scale, int* baseline) {
  int base = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, 1, &base);
  if (baseline) *baseline = base;
  return s;
}

cv::Rect put_text(cv::Mat& image, const std::string& text, cv::Point origin, double scale, Color color) {
  int base = 0;
  const cv::Size s = text_size(text, scale, &base);
  cv::putText(image, text, origin, kFont, scale, color.bgr(), 1, cv::LINE_AA);
  return {origin.x, origin.y - s.height, s.width, s.height + base};
}

void put_text_vertical(cv::Mat& image, const std::string& text, cv::Point centre, double scale, Color color) {
  int base = 0;
  const cv::Size s = text_size(text, scale, &base);
  cv::Mat tmp(s.height + base + 4, s.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(tmp, text, {2, s.height + 2}, kFont, scale, color.bgr(), 1, cv::LINE_AA);
  cv::Mat rot;
  cv::rotate(tmp, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(centre.x - rot.cols / 2, centre.y - rot.rows / 2, rot.cols, rot.rows);
  const cv::Rect clipped = dst & cv::Rect(0, 0, image.cols, image.rows);
  if (clipped.empty()) return;
  cv::Mat src = rot(cv::Rect(clipped.x - dst.x, clipped.y - dst.y, clipped.width, clipped.height));
  cv::Mat out = image(clipped);
  cv::min(out, src, out);  // dark text on a light background
}

namespace {

// A legend entry with its sample starting at x, centred vertically on cy.
void draw_legend_item(cv::Mat& image, const LegendItem& e, int x, int cy) {
  const int th = text_height();
  if (!e.swatch) {
    if (e.line != LineStyle::none) {
      PatternPen pen(image, e.color, static_cast<int>(std::lround(e.width)), e.line);
      pen.segment({double(x), double(cy)}, {double(x + kSample - 4), double(cy)});
    }
    if (e.marker != Marker::none) draw_marker(image, {x + (kSample - 4) / 2.0, double(cy)}, e.marker, e.marker_size, e.color);
  } else {
    const cv::Rect sw(x, cy - 6, kSample - 4, 13);
    fill_rect(image, sw, e.color, std::max(e.alpha, 0.0));
    cv::rectangle(image, sw, cv::Scalar(120, 120, 120), 1);
  }
  put_text(image, e.label, {x + kSample + 2, cy + th / 2}, kTickFont);
}

int item_width(const LegendItem& e) { return kSample + 6 + text_size(e.label, kTickFont).width; }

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

// ---------------------------------------------------------------------------------
// Axes: drawing.

void Axes::draw_series(cv::Mat& roi, const Series& s) const {
  const int width = static_cast<int>(std::lround(s.style.width));
  auto px = [&](double x, double y) {
    return cv::Point2d((x - xr_.lo) / xr_.span() * (roi.cols - 1), (yr_.hi - y) / yr_.span() * (roi.rows - 1));
  };
  if (s.horizontal) {
    if (!finite(s.y[0]) || s.style.line == LineStyle::none) return;
    PatternPen pen(roi, s.color, width, s.style.line);
    pen.segment(px(xr_.lo, s.y[0]), px(xr_.hi, s.y[0]));
    return;
  }
  if (s.style.line != LineStyle::none) {
    PatternPen pen(roi, s.color, width, s.style.line);
    bool have_prev = false;
    cv::Point2d prev;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!finite(s.x[i]) || !finite(s.y[i])) {
        have_prev = false;
        continue;
      }
      const cv::Point2d p = px(s.x[i], s.y[i]);
      if (have_prev) pen.segment(prev, p);
      prev = p;
      have_prev = true;
    }
  }
  if (s.style.marker != Marker::none) {
    const int every = std::max(1, s.style.marker_every);
    for (std::size_t i = 0; i < s.x.size(); i += static_cast<std::size_t>(every)) {
      if (!finite(s.x[i]) || !finite(s.y[i])) continue;
      const cv::Point2d p = px(s.x[i], s.y[i]);
      if (p.x < -10 || p.y < -10 || p.x > roi.cols + 10 || p.y > roi.rows + 10) continue;
      draw_marker(roi, p, s.style.marker, s.style.marker_size, s.color);
    }
  }
}

void Axes::draw_band(cv::Mat& roi, const Band& b) const {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < b.x.size(); ++i)
    if (finite(b.x[i])) order.push_back(i);
  if (order.size() < 2) return;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return b.x[i] < b.x[j]; });
  std::vector<double> xs(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) xs[k] = b.x[order[k]];
  auto interp = [](double a, double c, double t) {
    if (std::isnan(a) || std::isnan(c)) return std::numeric_limits<double>::quiet_NaN();
    if (std::isinf(a)) return a;
    if (std::isinf(c)) return c;
    return a + t * (c - a);
  };
  const double h1 = roi.rows - 1;
  for (int col = 0; col < roi.cols; ++col) {
    const double x = xr_.lo + col * xr_.span() / std::max(1, roi.cols - 1);
    if (x < xs.front() || x > xs.back()) continue;
    std::size_t k = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
    if (k >= xs.size()) k = xs.size() - 1;
    if (k == 0) k = 1;
    const std::size_t i = order[k - 1], j = order[k];
    const double dx = xs[k] - xs[k - 1];
    const double t = dx > 0 ? (x - xs[k - 1]) / dx : 0.0;
    const double lo = interp(b.lo[i], b.lo[j], t), hi = interp(b.hi[i], b.hi[j], t);
    if (std::isnan(lo) || std::isnan(hi)) continue;
    auto row = [&](double y) {
      if (y == kInf) return 0.0;
      if (y == -kInf) return h1;
      return std::clamp((yr_.hi - y) / yr_.span() * h1, -1.0, h1 + 1);
    };
    double r0 = row(hi), r1 = row(lo);
    if (r0 > r1) std::swap(r0, r1);
    const int a = std::max(0, static_cast<int>(std::lround(r0))), c = std::min(roi.rows - 1, static_cast<int>(std::lround(r1)));
    for (int r = a; r <= c; ++r) blend_pixel(roi.at<cv::Vec3b>(r, col), b.color, b.alpha);
  }
}

void Axes::draw_raster(cv::Mat& roi, const Raster& r) const {
  const int nx = r.index.cols, ny = r.index.rows;
  if (nx == 0 || ny == 0) return;
  const double dx = nx > 1 ? (r.grid.x1 - r.grid.x0) / (nx - 1) : 1.0;
  const double dy = ny > 1 ? (r.grid.y1 - r.grid.y0) / (ny - 1) : 1.0;
  std::vector<int> bx(nx + 1), by(ny + 1);
  for (int i = 0; i <= nx; ++i)
    bx[i] = static_cast<int>(std::lround((r.grid.x0 + (i - 0.5) * dx - xr_.lo) / xr_.span() * (roi.cols - 1)));
  for (int j = 0; j <= ny; ++j)
    by[j] = static_cast<int>(std::lround((yr_.hi - (r.grid.y0 + (j - 0.5) * dy)) / yr_.span() * (roi.rows - 1)));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      Color c;
      if (r.continuous) {
        const double v = r.index.at<double>(j, i);
        if (std::isnan(v)) continue;
        c = viridis_at((v - r.vmin) / (r.vmax - r.vmin));
      } else {
        const int k = r.index.at<uchar>(j, i);
        if (k >= static_cast<int>(r.categories.size())) continue;
        c = r.categories[static_cast<std::size_t>(k)].color;
      }
      cv::rectangle(roi, cv::Point(std::min(bx[i], bx[i + 1]), std::min(by[j], by[j + 1])),
                    cv::Point(std::max(bx[i], bx[i + 1]), std::max(by[j], by[j + 1])), c.bgr(), cv::FILLED);
    }
  }
}

void Axes::draw_colorbar(cv::Mat& image, const Raster& r, int x) const {
  const int w = 18;
  const cv::Rect bar(x, rect_.y, w, rect_.height);
  for (int row = 0; row < bar.height; ++row) {
    const double t = 1.0 - double(row) / std::max(1, bar.height - 1);
    cv::line(image, {bar.x, bar.y + row}, {bar.x + w - 1, bar.y + row}, viridis_at(t).bgr());
  }
  cv::rectangle(image, bar, colors::black.bgr());
  const double step = nice_step(r.vmax - r.vmin, 5);
  int label_w = 0;
  for (double t : nice_ticks(r.vmin, r.vmax, 5)) {
    const int y = bar.y + static_cast<int>(std::lround((r.vmax - t) / (r.vmax - r.vmin) * (bar.height - 1)));
    cv::line(image, {bar.x + w, y}, {bar.x + w + kTickLen, y}, colors::black.bgr());
    const std::string s = format_tick(t, step);
    const cv::Size ts = text_size(s, kTickFont);
    put_text(image, s, {bar.x + w + kTickLen + 4, y + ts.height / 2}, kTickFont);
    label_w = std::max(label_w, ts.width);
  }
  if (!r.bar_label.empty()) {
    const int lh = text_size(r.bar_label, kLabelFont).height;
    put_text_vertical(image, r.bar_label, {bar.x + w + kTickLen + 4 + label_w + 10 + lh / 2, rect_.y + rect_.height / 2}, kLabelFont);
  }
}

void Axes::draw_header(cv::Mat& image) {
  if (header_lines_ == 0) return;
  const int th = text_height();
  const int top = rect_.y - 6 - header_lines_ * kHeaderRow;
  auto centre = [&](int line) { return top + line * kHeaderRow + kHeaderRow / 2; };
  if (!note_.empty()) put_text(image, note_, {rect_.x, centre(0) + th / 2}, kTickFont, Color{60, 60, 60});
  if (header_rows_.empty()) return;
  const std::vector<Entry> entries = legend_entries();
  const int first = (!note_.empty() && note_own_line_) ? 1 : 0;
  cv::Rect box;
  for (std::size_t r = 0; r < header_rows_.size(); ++r) {
    int w = 0;
    for (int i : header_rows_[r]) w += (w ? kEntryGap : 0) + kSample + 6 + text_size(entries[static_cast<std::size_t>(i)].label, kTickFont).width;
    int x = rect_.br().x - w;
    const int cy = centre(first + static_cast<int>(r));
    const cv::Rect row(x, cy - kHeaderRow / 2, w, kHeaderRow);
    box = box.empty() ? row : (box | row);
    for (int i : header_rows_[r]) {
      const Entry& e = entries[static_cast<std::size_t>(i)];
      draw_legend_item(image, e, x, cy);
      x += kSample + 6 + text_size(e.label, kTickFont).width + kEntryGap;
    }
  }
  legend_rect_ = box;
}

void Axes::draw_legend(cv::Mat& image) {
  if (legend_loc_ == LegendLoc::none || legend_loc_ == LegendLoc::above) return;
  legend_rect_ = {};
  const std::vector<Entry> entries = legend_entries();
  if (entries.empty()) return;
  const int th = text_height();
  const int row_h = std::max(th + 10, 20), pad = 8;
  const cv::Size box(legend_width(), 2 * pad + row_h * static_cast<int>(entries.size()) - (row_h - th - 6));
  const int inset = 10;
  const cv::Rect& p = rect_;
  auto at = [&](LegendLoc loc) -> cv::Rect {
    switch (loc) {
      case LegendLoc::upper_left:
        return {p.x + inset, p.y + inset, box.width, box.height};
      case LegendLoc::lower_right:
        return {p.br().x - inset - box.width, p.br().y - inset - box.height, box.width, box.height};
      case LegendLoc::lower_left:
        return {p.x + inset, p.br().y - inset - box.height, box.width, box.height};
      case LegendLoc::outside_right:
        return {image.cols - 12 - box.width, p.y, box.width, box.height};
      default:
        return {p.br().x - inset - box.width, p.y + inset, box.width, box.height};
    }
  };
  LegendLoc loc = legend_loc_;
  if (loc == LegendLoc::best) {
    // The corner covering the fewest data points.
    const LegendLoc cand[] = {LegendLoc::upper_right, LegendLoc::upper_left, LegendLoc::lower_right, LegendLoc::lower_left};
    long best = -1;
    for (LegendLoc c : cand) {
      const cv::Rect r = at(c);
      long hits = 0;
      for (const Series& s : series_) {
        if (s.horizontal) {
          const double v = to_pixel(xr_.lo, s.y[0]).y;
          if (v >= r.y && v < r.br().y) hits += r.width / 4;
          continue;
        }
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          if (!finite(s.x[i]) || !finite(s.y[i])) continue;
          const cv::Point2d q = to_pixel(s.x[i], s.y[i]);
          if (q.x >= r.x && q.x < r.br().x && q.y >= r.y && q.y < r.br().y) ++hits;
        }
      }
      if (best < 0 || hits < best) best = hits, loc = c;
    }
  }
  const cv::Rect r = at(loc);
  fill_rect(image, r, colors::white, 0.88);
  cv::rectangle(image, r, cv::Scalar(160, 160, 160), 1);
  int y = r.y + pad;
  for (const Entry& e : entries) {
    draw_legend_item(image, e, r.x + pad, y + th / 2 + 2);
    y += row_h;
  }
  legend_rect_ = r;
}

void Axes::draw(cv::Mat& image, cv::Rect cell, const Margins& m) {
  const int th = text_height();
  rect_ = cv::Rect(cell.x + m.left, cell.y + m.top, std::max(10, cell.width - m.left - m.right),
                   std::max(10, cell.height - m.top - m.bottom));
  tick_label_rects_.clear();
  legend_rect_ = {};
  cv::Mat roi = image(rect_ & cv::Rect(0, 0, image.cols, image.rows));
  const double xs = std::pow(10.0, -xexp_), ys = std::pow(10.0, -yexp_);

  if (grid_ && rasters_.empty()) {
    for (double t : xticks_) {
      const int u = static_cast<int>(std::lround(to_pixel(t, 0).x)) - rect_.x;
      cv::line(roi, {u, 0}, {u, roi.rows - 1}, colors::light_grey.bgr());
    }
    for (double t : yticks_) {
      const int v = static_cast<int>(std::lround(to_pixel(0, t).y)) - rect_.y;
      cv::line(roi, {0, v}, {roi.cols - 1, v}, colors::light_grey.bgr());
    }
  }
  for (const Raster& r : rasters_) draw_raster(roi, r);
  for (const Band& b : bands_) draw_band(roi, b);
  for (const Series& s : series_) draw_series(roi, s);
  if (!has_content()) {
    const cv::Size s = text_size("no data", kTitleFont);
    put_text(image, "no data", {rect_.x + (rect_.width - s.width) / 2, rect_.y + (rect_.height + s.height) / 2}, kTitleFont, colors::grey);
  }
  cv::rectangle(image, cv::Rect(rect_.x - 1, rect_.y - 1, rect_.width + 2, rect_.height + 2), colors::black.bgr(), 1);

  // Ticks and labels.
  int last_right = -1000000;
  for (double t : xticks_) {
    const int u = static_cast<int>(std::lround(to_pixel(t, 0).x));
    cv::line(image, {u, rect_.br().y}, {u, rect_.br().y + kTickLen}, colors::black.bgr());
    const std::string s = format_tick(t * xs, xstep_ * xs);
    const cv::Size sz = text_size(s, kTickFont);
    const int x0 = u - sz.width / 2;
    if (x0 <= last_right + 6) continue;  // would overlap the previous label
    tick_label_rects_.push_back(put_text(image, s, {x0, rect_.br().y + kTickLen + 5 + th}, kTickFont));
    last_right = x0 + sz.width;
  }
  for (double t : yticks_) {
    const int v = static_cast<int>(std::lround(to_pixel(0, t).y));
    cv::line(image, {rect_.x - 1 - kTickLen, v}, {rect_.x - 1, v}, colors::black.bgr());
    const std::string s = format_tick(t * ys, ystep_ * ys);
    const cv::Size sz = text_size(s, kTickFont);
    tick_label_rects_.push_back(put_text(image, s, {rect_.x - kTickLen - 6 - sz.width, v + th / 2}, kTickFont));
  }
  if (xexp_) {
    const std::string e = exponent_text(xexp_);
    put_text(image, e, {rect_.br().x - text_size(e, kTickFont).width, rect_.br().y + kTickLen + 5 + 2 * th + 8}, kTickFont);
  }
  if (yexp_) put_text(image, exponent_text(yexp_), {rect_.x - kTickLen - 6 - ytick_width_, rect_.y - 8}, kTickFont);

  // Titles.
  if (!xlabel_.empty()) {
    const cv::Size s = text_size(xlabel_, kLabelFont);
    put_text(image, xlabel_, {rect_.x + (rect_.width - s.width) / 2, rect_.br().y + kTickLen + 6 + th + 14 + s.height}, kLabelFont);
  }
  if (!ylabel_.empty()) {
    const int h = text_size(ylabel_, kLabelFont).height;
    put_text_vertical(image, ylabel_, {cell.x + 10 + h / 2 + 2, rect_.y + rect_.height / 2}, kLabelFont);
  }
  if (!title_.empty()) {
    const cv::Size s = text_size(title_, kTitleFont);
    const int header = header_lines_ * kHeaderRow + (header_lines_ > 0 ? 4 : 0);
    put_text(image, title_, {rect_.x + (rect_.width - s.width) / 2, rect_.y - 10 - header}, kTitleFont);
  }
  for (const Raster& r : rasters_)
    if (r.continuous) {
      draw_colorbar(image, r, rect_.br().x + 16);
      break;
    }
  draw_header(image);
  draw_legend(image);
}

// ---------------------------------------------------------------------------------
// Figure.

Figure::Figure(int width, int height, int rows, int cols)
    : width_(std::max(64, width)), height_(std::max(64, height)), rows_(std::max(1, rows)), cols_(std::max(1, cols)) {
  axes_.resize(static_cast<std::size_t>(rows_ * cols_));
}

Axes& Figure::axes(int row, int col) {
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_) throw std::out_of_range("Figure::axes: no panel at that position");
  return axes_[static_cast<std::size_t>(row * cols_ + col)];
}

Figure& Figure::title(std::string text) { return title_ = std::move(text), *this; }
Figure& Figure::share_x(bool on) { return share_x_ = on, *this; }
Figure& Figure::legend(std::vector<LegendItem> items) { return legend_ = std::move(items), *this; }

const cv::Mat& Figure::render() {
  image_ = cv::Mat(height_, width_, CV_8UC3, colors::white.bgr());
  int top = 0;
  if (!title_.empty()) {
    const cv::Size s = text_size(title_, kFigureTitleFont);
    put_text(image_, title_, {(width_ - s.width) / 2, 14 + s.height}, kFigureTitleFont);
    top = s.height + 22;
  }
  // The figure legend: rows of entries, centred, at the bottom.
  std::vector<std::vector<const LegendItem*>> rows;
  {
    std::vector<const LegendItem*> row;
    int w = 0;
    for (const LegendItem& e : legend_) {
      if (!row.empty() && w + kEntryGap + item_width(e) > width_ - 40) rows.push_back(row), row.clear(), w = 0;
      w += (row.empty() ? 0 : kEntryGap) + item_width(e);
      row.push_back(&e);
    }
    if (!row.empty()) rows.push_back(row);
  }
  const int bottom = rows.empty() ? 0 : static_cast<int>(rows.size()) * kHeaderRow + 12;
  legend_rect_ = {};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int w = 0;
    for (const LegendItem* e : rows[r]) w += (w ? kEntryGap : 0) + item_width(*e);
    int x = (width_ - w) / 2;
    const int cy = height_ - bottom + 2 + static_cast<int>(r) * kHeaderRow + kHeaderRow / 2;
    const cv::Rect box(x, cy - kHeaderRow / 2, w, kHeaderRow);
    legend_rect_ = legend_rect_.empty() ? box : (legend_rect_ | box);
    for (const LegendItem* e : rows[r]) {
      draw_legend_item(image_, *e, x, cy);
      x += item_width(*e) + kEntryGap;
    }
  }
  for (Axes& a : axes_) a.resolve_limits();
  if (share_x_) {
    for (int c = 0; c < cols_; ++c) {
      Range u{kInf, -kInf};
      for (int r = 0; r < rows_; ++r) {
        const Range x = axes_[r * cols_ + c].xr_;
        u.lo = std::min(u.lo, x.lo), u.hi = std::max(u.hi, x.hi);
      }
      for (int r = 0; r < rows_; ++r) {
        Axes& a = axes_[r * cols_ + c];
        a.xlim(u.lo, u.hi);
        a.resolve_limits();
      }
    }
  }
  std::vector<Axes::Margins> m(axes_.size());
  const int cell_w = width_ / cols_;
  for (std::size_t i = 0; i < axes_.size(); ++i) m[i] = axes_[i].measure(cell_w);
  // Align panels: one left/right margin per column, one top/bottom per row.
  for (int c = 0; c < cols_; ++c) {
    int l = 0, rr = 0;
    for (int r = 0; r < rows_; ++r) l = std::max(l, m[r * cols_ + c].left), rr = std::max(rr, m[r * cols_ + c].right);
    for (int r = 0; r < rows_; ++r) m[r * cols_ + c].left = l, m[r * cols_ + c].right = rr;
  }
  for (int r = 0; r < rows_; ++r) {
    int t = 0, b = 0;
    for (int c = 0; c < cols_; ++c) t = std::max(t, m[r * cols_ + c].top), b = std::max(b, m[r * cols_ + c].bottom);
    for (int c = 0; c < cols_; ++c) m[r * cols_ + c].top = t, m[r * cols_ + c].bottom = b;
  }
  const int ch = (height_ - top - bottom) / rows_, cw = width_ / cols_;
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      const cv::Rect cell(c * cw, top + r * ch, cw, ch);
      // Draw into the cell's own view so an outside legend stays in its cell.
      cv::Mat view = image_(cell);
      Axes& a = axes_[r * cols_ + c];
      a.draw(view, cv::Rect(0, 0, cw, ch), m[r * cols_ + c]);
      // Report the layout in figure coordinates.
      a.rect_ += cell.tl();
      if (!a.legend_rect_.empty()) a.legend_rect_ += cell.tl();
      for (cv::Rect& t : a.tick_label_rects_) t += cell.tl();
    }
  return image_;
}

void Figure::save(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::absolute(path).parent_path();
  if (!fs::is_directory(parent)) throw InputError(path + ": folder " + parent.string() + " does not exist");
  const std::string ext = fs::path(path).extension().string();
  if (ext != ".png" && ext != ".PNG") throw InputError(path + ": plots are written as PNG (use a .png name)");
  render();
  bool ok = false;
  try {
    ok = cv::imwrite(path, image_, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot be written (" + e.msg + ")");
  }
  if (!ok) throw InputError(path + ": cannot be written");
}

}  // namespace advroad::plot
