#include "plot/figure.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "model/error.hpp"
#include "plot/primitives.hpp"

namespace advroad::plot {
using namespace detail;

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
