// Where SUMO is shown the ego's front on an internal junction lane
// (internal_lane_hold.hpp): held just short of a car length only in the step that
// would pass it while the back is still beyond the lane before the junction.
#include <gtest/gtest.h>

#include "internal_lane_hold.hpp"

using namespace advroad;

namespace {

constexpr double kCar = 4.52;

}  // namespace

// SUMO's Bologna net: a 0.2 m edge before the junction, the front 4.3 m into the
// internal lane, 0.45 m of travel: held at 4.42 m, the back on the 0.2 m lane only.
TEST(InternalLaneHold, HoldsTheStepThatPassesACarLengthBehindAShortLane) {
  EXPECT_DOUBLE_EQ(internal_lane_pos_to_show({4.3, 4.75, kCar, 0.2}), kCar - 0.1);
  // A lane shorter than twice the margin: half of it.
  EXPECT_DOUBLE_EQ(internal_lane_pos_to_show({4.0, 4.6, kCar, 0.1}), kCar - 0.05);
}

TEST(InternalLaneHold, NeverShowsTheFrontBehindWhereItIs) {
  EXPECT_DOUBLE_EQ(internal_lane_pos_to_show({4.45, 4.9, kCar, 0.05}), 4.495);
  EXPECT_GE(internal_lane_pos_to_show({4.49, 4.9, kCar, 0.01}), 4.49);
}

TEST(InternalLaneHold, PassesEveryOtherStepThrough) {
  EXPECT_DOUBLE_EQ(internal_lane_pos_to_show({3.0, 3.6, kCar, 0.2}), 3.6);    // short of a car length
  EXPECT_DOUBLE_EQ(internal_lane_pos_to_show({4.6, 5.1, kCar, 0.2}), 5.1);    // past it already
  EXPECT_DOUBLE_EQ(internal_lane_pos_to_show({4.3, 4.75, kCar, 50.0}), 4.75); // the back on the lane before only
  EXPECT_DOUBLE_EQ(internal_lane_pos_to_show({4.3, 4.3, kCar, 0.2}), 4.3);    // standing
}
