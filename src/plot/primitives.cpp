// The raster primitives (plot/primitives.hpp) and the public colour, tick and text
// helpers of plot/figure.hpp.
#include "plot/primitives.hpp"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "plot/figure.hpp"

namespace advroad::plot {
namespace detail {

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

// Exponent shown beside an axis when its labels would be tiny or huge.
int axis_exponent(Range r) {
  const double m = std::max(std::abs(r.lo), std::abs(r.hi));
  if (!(m > 0) || !finite(m)) return 0;
  const int e = static_cast<int>(std::floor(std::log10(m)));
  return (e <= -4 || e >= 6) ? e : 0;
}

std::string exponent_text(int e) { return "x1e" + std::to_string(e); }

int text_height() { return text_size("0", kTickFont).height; }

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

}  // namespace detail

namespace {

int decimals_for(double step) {
  for (int d = 0; d <= 12; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) <= 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 12;
}

}  // namespace

using namespace detail;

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

}  // namespace advroad::plot
