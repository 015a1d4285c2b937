#pragma once
// Slices of a gridded discriminating kernel (d-v at mu = 0, mu-v at d = 0, d-mu at
// a chosen v), drawn as categorical cells.
#include <functional>
#include <string>

#include "plot/figure.hpp"
#include "safeset/kernel_solver.hpp"

namespace advroad {

enum class SlicePlane { d_v, mu_v, d_mu };

// Cell categories of a kernel slice.
enum KernelCell : unsigned char {
  kOutsideRoad = 0,  // not in K^0 (a car corner outside the lane)
  kRoadNotSafe = 1,  // in K^0, not in the kernel
  kSafe = 2,         // in the kernel
};
// Colours and legend labels of the categories, indexed by KernelCell.
std::vector<plot::Category> kernel_categories();

struct KernelSlice {
  cv::Mat1b cells;      // rows: second axis (v or mu), row 0 at its start; cols: first axis
  plot::CellGrid grid;  // cell centres in physical units
  double fixed = 0.0;   // the grid value of the fixed coordinate actually used
};

// The slice through the grid cell nearest to `fixed` (mu for d_v, d for mu_v, v
// for d_mu; clamped to the axis). InputError when `fixed` is not finite.
KernelSlice kernel_slice(const Kernel& kernel, SlicePlane plane, double fixed);

// Three panels: d-v at mu = 0, mu-v at d = 0, d-mu at v = v_slice (NaN: half the
// grid's top speed). The d-v panel also shows the speed bound of Z_DD.
plot::Figure kernel_figure(const Kernel& kernel, double v_slice, const std::string& title);

// A set given by a predicate on the kernel's grid (e.g. a network's h_nn >= c),
// beside the grid kernel and the difference (false positives / negatives), one row
// per slice plane. `name` labels the predicate's set.
using SetPredicate = std::function<bool(double d, double mu, double v)>;
plot::Figure compare_figure(const Kernel& kernel, const SetPredicate& other, const std::string& name, double v_slice,
                            const std::string& title);

}  // namespace advroad
