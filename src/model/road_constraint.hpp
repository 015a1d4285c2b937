#pragma once
// The whole car inside the lane, heading dependent (SPEC section 2):
//   (d + l_r sin mu) + C_w <= w_l,  -(d + l_r sin mu) + C_w <= w_r,
//   C_w = W_c/2 cos mu + L_c/2 sin|mu|.
#include <algorithm>
#include <array>
#include <cmath>

#include "model/vehicle.hpp"

namespace advroad {

// Positive half-widths of the lane left (d > 0) and right of the reference path.
struct LaneWidths {
  double left = 1.25;
  double right = 1.25;
};

// The four smooth constraints g_i(d, mu) <= 0 that state the road constraint
// exactly: sin|mu| = max(sin mu, -sin mu), so each side splits into two.
template <typename T>
std::array<T, 4> road_constraints(const T& d, const T& mu, const VehicleParams& car, double w_left, double w_right) {
  using std::cos;
  using std::sin;
  const T centre = d + car.rear_to_centre * sin(mu);
  const T width_part = car.half_width() * cos(mu);
  const T length_part = car.half_length() * sin(mu);
  return {centre + width_part + length_part - w_left, centre + width_part - length_part - w_left,
          -centre + width_part + length_part - w_right, -centre + width_part - length_part - w_right};
}

// Signed distance of the nearest car corner to the lane edge (> 0: inside).
inline double edge_margin(double d, double mu, const VehicleParams& car, const LaneWidths& lane) {
  const auto g = road_constraints(d, mu, car, lane.left, lane.right);
  return -*std::max_element(g.begin(), g.end());
}

}  // namespace advroad
