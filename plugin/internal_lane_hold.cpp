#include "internal_lane_hold.hpp"

#include <algorithm>

namespace advroad {
namespace {

// [m] how far short of a car length the front is shown (at most half the lane behind).
constexpr double kHoldMarginM = 0.1;

}  // namespace

double internal_lane_pos_to_show(const InternalLaneMove& m) {
  const bool crosses_car_length = m.prev_pos < m.car_length && m.new_pos >= m.car_length;
  // More than one lane behind the internal lane holds the back now: SUMO would keep
  // listing them all once the back has left them.
  const bool back_beyond_lane_behind = m.prev_pos + m.behind_length < m.car_length;
  if (!crosses_car_length || !back_beyond_lane_behind) return m.new_pos;
  return std::max(m.prev_pos, m.car_length - std::min(kHoldMarginM, 0.5 * m.behind_length));
}

}  // namespace advroad
