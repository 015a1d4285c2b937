#pragma once
// A small off-screen plotting layer on OpenCV drawing (imgproc + imgcodecs; no
// window). A Figure holds a grid of panels (Axes); each panel has autoscaled or
// fixed limits, "nice" ticks with numeric labels, axis titles, a legend, line
// series (solid, dashed, dotted; optional markers), shaded bands, categorical cell
// images (binary sets) and continuous heat maps with a colour bar.
//
// Data are in data coordinates; after Figure::render() each Axes knows its pixel
// transform (to_pixel), which tests use to check the picture.
#include <opencv2/core.hpp>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace advroad::plot {

constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();  // "choose from the data"
constexpr double kInf = std::numeric_limits<double>::infinity();    // band edge: to the axes' edge

struct Color {
  int r = 0, g = 0, b = 0;
  cv::Scalar bgr() const { return cv::Scalar(b, g, r); }
  cv::Vec3b vec() const { return cv::Vec3b(static_cast<uchar>(b), static_cast<uchar>(g), static_cast<uchar>(r)); }
  bool operator==(const Color&) const = default;
};

// alpha * fg + (1 - alpha) * bg, rounded (what a band of opacity alpha shows on bg).
Color blend(Color fg, Color bg, double alpha);
// The colour of an image pixel (BGR Mat) as a Color.
Color pixel(const cv::Mat& image, int x, int y);
// Largest per-channel difference.
int color_distance(Color a, Color b);

namespace colors {
inline constexpr Color white{255, 255, 255};
inline constexpr Color black{0, 0, 0};
inline constexpr Color grey{127, 127, 127};
inline constexpr Color light_grey{225, 225, 225};
inline constexpr Color blue{31, 119, 180};
inline constexpr Color orange{255, 127, 14};
inline constexpr Color green{44, 160, 44};
inline constexpr Color red{214, 39, 40};
inline constexpr Color purple{148, 103, 189};
inline constexpr Color brown{140, 86, 75};
inline constexpr Color pink{227, 119, 194};
inline constexpr Color olive{188, 189, 34};
inline constexpr Color cyan{23, 190, 207};
// The default series cycle (matplotlib's tab10 without its grey).
Color cycle(int i);
}  // namespace colors

enum class LineStyle { solid, dashed, dotted, none };
enum class Marker { none, circle, square, triangle, cross, diamond };
// best: the inside corner covering the fewest data points; above: rows of entries
// between the title and the plot (never covers data); outside_right: a column right
// of the plot.
enum class LegendLoc { best, upper_right, upper_left, lower_right, lower_left, above, outside_right, none };

struct Style {
  std::optional<Color> color = {};  // default: the next colour of the axes' cycle
  LineStyle line = LineStyle::solid;
  double width = 2.0;          // line width [px]
  Marker marker = Marker::none;
  int marker_size = 4;         // marker "radius" [px]
  int marker_every = 1;        // draw a marker at every n-th point
  std::string label = {};      // legend entry; empty: none
  bool autoscale = true;       // whether the data widen the autoscaled limits
};

struct Range {
  double lo = 0.0, hi = 1.0;
  double span() const { return hi - lo; }
};

// Tick step: 1, 2, 2.5 or 5 times a power of ten giving about `target` ticks.
double nice_step(double span, int target = 6);
// The multiples of nice_step(hi - lo) inside [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// A tick label with as many decimals as the step needs ("0", "2.5", "0.0035").
std::string format_tick(double value, double step);
// Limits for data in [lo, hi] (NaN when there are none): a degenerate range is
// widened, then `padding` (a fraction of the span) is added each side.
Range autoscale_range(double lo, double hi, double padding);

// Cell centres of a raster: column i at x0 + i (x1 - x0)/(cols - 1), row j (j = 0
// at the bottom) at y0 + j (y1 - y0)/(rows - 1).
struct CellGrid {
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
};

struct Category {
  Color color;
  std::string label;  // legend entry; empty: none
};

// One legend entry: a line sample (with its style and marker) or a filled swatch.
struct LegendItem {
  std::string label;
  Color color;
  bool swatch = false;
  LineStyle line = LineStyle::solid;
  double width = 2.0;
  Marker marker = Marker::none;
  int marker_size = 4;
  double alpha = 1.0;  // swatch opacity
};

class Figure;

class Axes {
 public:
  Axes& title(std::string text);
  Axes& xlabel(std::string text);
  Axes& ylabel(std::string text);
  // Fixed limits; kAuto for either end keeps that end automatic.
  Axes& xlim(double lo, double hi);
  Axes& ylim(double lo, double hi);
  Axes& padding(double x_fraction, double y_fraction);  // autoscale padding (default 0.02, 0.06)
  Axes& legend(LegendLoc loc);
  Axes& grid(bool on);

  // A line series; non-finite points break the line. Returns the series' index.
  int plot(std::vector<double> x, std::vector<double> y, Style style = {});
  // A horizontal line across the whole panel.
  int hline(double y, Style style = {});
  // Shades between lo(x) and hi(x) (x need not be sorted); +-kInf reaches the
  // panel's edge, NaN leaves a gap.
  void fill_between(std::vector<double> x, std::vector<double> lo, std::vector<double> hi, Color color, double alpha = 0.3,
                    std::string label = {});
  // A categorical raster: `index` (CV_8U, rows = y) selects a category per cell.
  void cells(cv::Mat1b index, CellGrid grid, std::vector<Category> categories);
  // A continuous raster (CV_64F, rows = y; NaN cells left blank) in viridis over
  // [vmin, vmax], with a colour bar titled `bar_label`.
  void heatmap(cv::Mat1d values, CellGrid grid, double vmin, double vmax, std::string bar_label);
  // A summary line above the plot's upper-left corner.
  void note(std::string text);

  // After Figure::render(): the transform and layout.
  cv::Point2d to_pixel(double x, double y) const;
  cv::Rect plot_rect() const { return rect_; }
  Range xrange() const { return xr_; }
  Range yrange() const { return yr_; }
  cv::Rect legend_rect() const { return legend_rect_; }  // empty without a legend
  const std::vector<cv::Rect>& tick_label_rects() const { return tick_label_rects_; }  // x labels, then y labels
  Color series_color(int index) const { return series_.at(static_cast<std::size_t>(index)).color; }

 private:
  friend class Figure;
  struct Series {
    std::vector<double> x, y;
    Style style;
    Color color;
    bool horizontal = false;  // hline: y[0] across the panel
  };
  struct Band {
    std::vector<double> x, lo, hi;
    Color color;
    double alpha;
    std::string label;
  };
  struct Raster {
    cv::Mat index;  // CV_8U categories or CV_64F values
    CellGrid grid;
    std::vector<Category> categories;
    double vmin = 0, vmax = 1;
    std::string bar_label;
    bool continuous = false;
  };
  struct Margins {
    int left = 0, right = 0, top = 0, bottom = 0;
  };

  void resolve_limits();
  using Entry = LegendItem;
  std::vector<Entry> legend_entries() const;
  // Lays out the header band (note and an "above" legend) for a plot this wide.
  void layout_header(int plot_width);
  Margins measure(int cell_width);
  void draw(cv::Mat& image, cv::Rect cell, const Margins& m);
  void draw_series(cv::Mat& roi, const Series& s) const;
  void draw_band(cv::Mat& roi, const Band& b) const;
  void draw_raster(cv::Mat& roi, const Raster& r) const;
  void draw_legend(cv::Mat& image);
  void draw_header(cv::Mat& image);
  void draw_colorbar(cv::Mat& image, const Raster& r, int x) const;
  bool has_content() const;
  int legend_width() const;
  Range raster_x(const Raster& r) const;
  Range raster_y(const Raster& r) const;

  std::string title_, xlabel_, ylabel_, note_;
  double xlo_ = kAuto, xhi_ = kAuto, ylo_ = kAuto, yhi_ = kAuto;
  double xpad_ = 0.02, ypad_ = 0.06;
  LegendLoc legend_loc_ = LegendLoc::best;
  bool grid_ = true;
  std::vector<Series> series_;
  std::vector<Band> bands_;
  std::vector<Raster> rasters_;
  int next_color_ = 0;

  // Layout (render).
  Range xr_, yr_;
  std::vector<double> xticks_, yticks_;
  double xstep_ = 1, ystep_ = 1;
  int xexp_ = 0, yexp_ = 0;  // labels shown times 10^exp when the values are tiny or huge
  cv::Rect rect_;
  cv::Rect legend_rect_;
  std::vector<std::vector<int>> header_rows_;  // "above" legend: entry indices per row
  int header_lines_ = 0;
  bool note_own_line_ = false;
  int ytick_width_ = 0;
  std::vector<cv::Rect> tick_label_rects_;
};

class Figure {
 public:
  // width x height pixels, panels in a rows x cols grid.
  Figure(int width, int height, int rows = 1, int cols = 1);
  Axes& axes(int row = 0, int col = 0);
  Figure& title(std::string text);
  // Panels in a column share the x limits (the union of their data).
  Figure& share_x(bool on);
  // A figure-wide legend: centred rows under the panels.
  Figure& legend(std::vector<LegendItem> items);
  cv::Rect legend_rect() const { return legend_rect_; }  // after render()

  const cv::Mat& render();
  // Renders and writes a PNG; InputError naming the file when it cannot.
  void save(const std::string& path);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_, rows_, cols_;
  std::string title_;
  bool share_x_ = false;
  std::vector<LegendItem> legend_;
  cv::Rect legend_rect_;
  std::vector<Axes> axes_;
  cv::Mat image_;
};

// Text helpers (Hershey DUPLEX, anti-aliased). `scale` is OpenCV's font scale.
cv::Size text_size(const std::string& text, double scale, int* baseline = nullptr);
// Draws text with its left end at x and its baseline at y; returns its bounding box.
cv::Rect put_text(cv::Mat& image, const std::string& text, cv::Point origin, double scale, Color color = colors::black);
// Draws text rotated by 90 degrees (reads bottom to top) centred on `centre`.
void put_text_vertical(cv::Mat& image, const std::string& text, cv::Point centre, double scale, Color color = colors::black);

}  // namespace advroad::plot
