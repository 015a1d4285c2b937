#pragma once
// Reference path for coarse lane geometry (SPEC section 8.4).
//
// Lanes imported from OpenStreetMap are polylines with kinks of tens of degrees
// at their vertices; a fit that follows the vertices turns each kink into a
// curvature spike. Where the centre line has such a kink, the reference may leave
// it by at most e_max: the centre polyline is resampled at about `spacing`, each
// sample c_i may move along its normal n_i by e_i, and the offsets minimise the
// curvature energy of p_i = c_i + e_i n_i,
//   sum_i |p''_i|^2 (h_i- + h_i+) / 2,
//   p''_i = 2 [(p_i+1 - p_i) / h_i+ - (p_i - p_i-1) / h_i-] / (h_i- + h_i+),
// subject to |e_i| <= e_max,i, e_i = n_i . (p_i - c_i). The energy is quadratic (a banded QP); it is
// solved by ADMM (OSQP's iteration) on one sparse LDLT. Samples may also slide a little
// along the centre line (held by a spring), which lets them even out round a kink.
// The samples are then the polyline the road's C2 spline is fitted to.
//
// Only samples within `window` of a coarse vertex (turning by more than
// `coarse_turn`) are free; everywhere else e = 0. A centre line without a coarse
// vertex is returned unchanged, point for point: smooth roads keep their exact fit.
// The lane edges stay where they are: w_left = w_left,centre - e,
// w_right = w_right,centre + e.
//
// Inside a drivable area (a junction's outline: BandArea) the band is what the area
// leaves instead: samples on the segments of centre points assigned to an area are
// free with or without a kink, sample i may move left by up to the room the polygon
// leaves with the car's half width plus `area_margin` kept from its outline
// (road/area_room.hpp), right likewise, each capped by the area's e_max (never less
// than the lane rule's band); within `window` of an area the lanes get the lane
// rule's band as round a kink. The widths there reach to the farther of the lane's
// edge and the polygon's outline, across the centre line's normal.
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "road/path_point.hpp"

namespace advroad {

struct BandArea {
  std::vector<Eigen::Vector2d> polygon{};  // closed outline
  double e_max = 1.5;                    // [m] cap of the band inside it, each side
};

struct BandOptions {
  // [m] cap of the band's half-width; per point the band is
  // min(e_max, (lane width - car_width) / 4), never negative.
  double e_max = 0.5;
  double car_width = 0.0;       // [m]
  double coarse_turn = 0.1;     // [rad] a vertex turning more than this is a kink
  double window = 40.0;         // [m] along the line on either side of a kink where e is free
  double spacing = 1.0;         // [m] at most between samples
  double duplicate_distance = 1e-3;  // [m] closer points count as one
  std::vector<BandArea> areas{};
  // Per centre point: the index into `areas` of the area its segment lies in, -1 for
  // none; empty: no point has one.
  std::vector<int> area_of{};
  double area_margin = 0.2;  // [m] kept between the car's side and an area's outline

  void validate() const;  // InputError naming the bad option
};

struct BandPath {
  std::vector<PathPoint> points;     // the reference polyline, widths measured from it
  std::vector<double> offsets;       // [m] e_i, left of the centre positive
  std::vector<int> areas;            // per sample: its area's index, -1 for none
  std::vector<std::size_t> sources;  // index of the input point whose segment holds sample i
  bool smoothed = false;             // false: points are the input (no coarse vertex)
};

// Throws InputError for a bad option; the points must be valid PathPoints.
BandPath smooth_in_band(std::span<const PathPoint> centre, const BandOptions& options = {});

}  // namespace advroad
