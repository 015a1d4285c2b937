#include "plot/kernel_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "model/error.hpp"
#include "safeset/discriminating_domain.hpp"

namespace advroad {
namespace {

using namespace plot;

const Color kOutsideColor{215, 215, 215};
const Color kRoadColor{253, 219, 180};
const Color kSafeColor{31, 119, 180};
const Color kBothColor{31, 119, 180};
const Color kFalsePositive{214, 39, 40};
const Color kFalseNegative{255, 170, 60};

int nearest_clamped(const Axis& a, double x) {
  const double t = std::round((x - a.start) / a.step());
  return static_cast<int>(std::clamp(t, 0.0, double(a.n - 1)));
}

struct PlaneAxes {
  const Axis* x;
  const Axis* y;
  const Axis* fixed;
  const char* xlabel;
  const char* ylabel;
};

PlaneAxes plane_axes(const KernelSpec& s, SlicePlane p) {
  switch (p) {
    case SlicePlane::d_v:
      return {&s.d, &s.v, &s.mu, "lateral offset d [m]", "speed v [m/s]"};
    case SlicePlane::mu_v:
      return {&s.mu, &s.v, &s.d, "heading mu [rad]", "speed v [m/s]"};
    case SlicePlane::d_mu:
      break;
  }
  return {&s.d, &s.mu, &s.v, "lateral offset d [m]", "heading mu [rad]"};
}

// (d, mu, v) grid indices of slice cell (col, row).
std::array<int, 3> cell_indices(SlicePlane p, int col, int row, int fixed) {
  switch (p) {
    case SlicePlane::d_v:
      return {col, fixed, row};
    case SlicePlane::mu_v:
      return {fixed, col, row};
    case SlicePlane::d_mu:
      break;
  }
  return {col, row, fixed};
}

std::string slice_title(SlicePlane p, double fixed) {
  switch (p) {
    case SlicePlane::d_v:
      return "d-v slice at mu = " + fmt::format("{:.3f} rad", fixed);
    case SlicePlane::mu_v:
      return "mu-v slice at d = " + fmt::format("{:.3f} m", fixed);
    case SlicePlane::d_mu:
      break;
  }
  return "d-mu slice at v = " + fmt::format("{:.2f} m/s", fixed);
}

double fixed_value(const KernelSpec& s, SlicePlane p, double v_slice) {
  if (p != SlicePlane::d_mu) return 0.0;
  return std::isnan(v_slice) ? s.v.end / 2 : v_slice;
}

void add_dd_bound(Axes& ax, const Kernel& kernel) {
  const KernelSpec& s = kernel.spec;
  DiscriminatingDomain dd{s.car, s.lane, s.kappa_max, s.v.end};
  std::vector<double> d, v;
  for (int i = 0; i <= 200; ++i) {
    const double x = dd.d_min() + i * (dd.d_max() - dd.d_min()) / 200;
    d.push_back(x);
    v.push_back(dd.speed_bound(x));
  }
  ax.plot(d, v, {.color = colors::black, .line = LineStyle::dashed, .width = 2, .autoscale = false});
}

}  // namespace

std::vector<Category> kernel_categories() {
  return {{kOutsideColor, "outside the road (not in K^0)"}, {kRoadColor, "in K^0, not safe"}, {kSafeColor, "discriminating kernel (safe)"}};
}

KernelSlice kernel_slice(const Kernel& kernel, SlicePlane plane, double fixed) {
  if (!std::isfinite(fixed)) throw InputError("kernel slice: the fixed coordinate must be finite");
  const KernelSpec& s = kernel.spec;
  const PlaneAxes pa = plane_axes(s, plane);
  const int fi = nearest_clamped(*pa.fixed, fixed);
  KernelSlice out;
  out.fixed = pa.fixed->value(fi);
  out.grid = {pa.x->start, pa.x->end, pa.y->start, pa.y->end};
  out.cells = cv::Mat1b(pa.y->n, pa.x->n);
  for (int row = 0; row < pa.y->n; ++row)
    for (int col = 0; col < pa.x->n; ++col) {
      const auto [id, imu, iv] = cell_indices(plane, col, row, fi);
      unsigned char c = kOutsideRoad;
      if (kernel.safe[static_cast<std::size_t>(s.index(id, imu, iv))])
        c = kSafe;
      else if (s.in_constraint_set(s.d.value(id), s.mu.value(imu)))
        c = kRoadNotSafe;
      out.cells(row, col) = c;
    }
  return out;
}

Figure kernel_figure(const Kernel& kernel, double v_slice, const std::string& title) {
  Figure fig(1900, 640, 1, 3);
  fig.title(title);
  const SlicePlane planes[] = {SlicePlane::d_v, SlicePlane::mu_v, SlicePlane::d_mu};
  for (int c = 0; c < 3; ++c) {
    const SlicePlane p = planes[c];
    const KernelSlice slice = kernel_slice(kernel, p, fixed_value(kernel.spec, p, v_slice));
    const PlaneAxes pa = plane_axes(kernel.spec, p);
    Axes& ax = fig.axes(0, c);
    ax.title(slice_title(p, slice.fixed)).xlabel(pa.xlabel).ylabel(pa.ylabel).legend(LegendLoc::none);
    ax.cells(slice.cells, slice.grid, kernel_categories());
    if (p == SlicePlane::d_v) add_dd_bound(ax, kernel);
  }
  std::vector<LegendItem> items;
  for (const Category& k : kernel_categories()) items.push_back({.label = k.label, .color = k.color, .swatch = true});
  items.push_back({.label = "speed bound of Z_DD (d-v slice)", .color = colors::black, .line = LineStyle::dashed});
  fig.legend(items);
  return fig;
}

Figure compare_figure(const Kernel& kernel, const SetPredicate& other, const std::string& name, double v_slice,
                      const std::string& title) {
  const KernelSpec& s = kernel.spec;
  Figure fig(1900, 1180, 2, 3);
  fig.title(title);
  const SlicePlane planes[] = {SlicePlane::d_v, SlicePlane::mu_v, SlicePlane::d_mu};
  const std::vector<Category> diff_cats = {{kOutsideColor, "outside the road (not in K^0), unsafe"},
                                           {kRoadColor, "in K^0, unsafe"},
                                           {kBothColor, "safe (grid kernel; lower row: both)"},
                                           {kFalsePositive, name + " safe only (false positive)"},
                                           {kFalseNegative, "grid safe only (false negative)"}};
  for (int c = 0; c < 3; ++c) {
    const SlicePlane p = planes[c];
    const KernelSlice slice = kernel_slice(kernel, p, fixed_value(s, p, v_slice));
    const PlaneAxes pa = plane_axes(s, p);
    const int fi = nearest_clamped(*pa.fixed, slice.fixed);
    cv::Mat1b diff = slice.cells.clone();
    for (int row = 0; row < diff.rows; ++row)
      for (int col = 0; col < diff.cols; ++col) {
        const auto [id, imu, iv] = cell_indices(p, col, row, fi);
        const bool grid_safe = slice.cells(row, col) == kSafe;
        const bool net_safe = other(s.d.value(id), s.mu.value(imu), s.v.value(iv));
        if (grid_safe && !net_safe) diff(row, col) = 4;
        if (!grid_safe && net_safe) diff(row, col) = 3;
      }
    Axes& a = fig.axes(0, c);
    a.title("grid kernel, " + slice_title(p, slice.fixed)).xlabel(pa.xlabel).ylabel(pa.ylabel).legend(LegendLoc::none);
    a.cells(slice.cells, slice.grid, kernel_categories());
    Axes& b = fig.axes(1, c);
    b.title(name + " vs grid, " + slice_title(p, slice.fixed)).xlabel(pa.xlabel).ylabel(pa.ylabel).legend(LegendLoc::none);
    b.cells(diff, slice.grid, diff_cats);
  }
  std::vector<LegendItem> items;
  for (const Category& k : diff_cats) items.push_back({.label = k.label, .color = k.color, .swatch = true});
  fig.legend(items);
  return fig;
}

}  // namespace advroad
