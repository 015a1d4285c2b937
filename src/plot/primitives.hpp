#pragma once
// Internal to advroad_plot (not installed, not for includers of plot/figure.hpp):
// the raster primitives the Axes and the Figure draw with. Anti-aliased lines
// clipped to the image, a dash-pattern pen, markers, alpha fills, the viridis map,
// the axis exponent and the legend samples. The fonts and sizes of the layout are
// here too, so every part of a figure uses the same ones.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "plot/figure.hpp"

namespace advroad::plot::detail {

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

inline bool finite(double v) { return std::isfinite(v); }

// Liang-Barsky: clips the segment a-b to the box; false when nothing is left.
bool clip_segment(cv::Point2d& a, cv::Point2d& b, double x0, double y0, double x1, double y1);
// A point in cv::line's fixed-point units (kLineShift fractional bits).
cv::Point sub(cv::Point2d p);
// An anti-aliased line of at least 1 px between pixel positions a and b.
void aa_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, Color c, int width);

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

// A filled marker of "radius" r centred on p.
void draw_marker(cv::Mat& img, cv::Point2d p, Marker m, int r, Color c);
// px = alpha * c + (1 - alpha) * px.
void blend_pixel(cv::Vec3b& px, Color c, double alpha);

// Blends a filled rectangle (alpha) into the image.
void fill_rect(cv::Mat& img, cv::Rect r, Color c, double alpha);

// The 256 colours of OpenCV's viridis map, and the one at t in [0, 1] (clamped; NaN: 0).
const std::vector<Color>& viridis();
Color viridis_at(double t);

// Exponent shown beside an axis when its labels would be tiny or huge.
int axis_exponent(Range r);
// Its label, "x1e-5".
std::string exponent_text(int e);
// The height of a digit in the tick font.
int text_height();

// A legend entry with its sample starting at x, centred vertically on cy.
void draw_legend_item(cv::Mat& image, const LegendItem& e, int x, int cy);
// The width of that entry (sample and label).
int item_width(const LegendItem& e);

}  // namespace advroad::plot::detail
