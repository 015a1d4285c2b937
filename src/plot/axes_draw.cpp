// Axes: drawing a laid-out panel (series, bands, rasters, colour bar, ticks, titles,
// header and legend).
#include "plot/figure.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "plot/primitives.hpp"

namespace advroad::plot {
using namespace detail;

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

}  // namespace advroad::plot
