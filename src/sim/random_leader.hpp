#pragma once
// The stress test's adversarial leader (issue 17, stress --leader): on every random
// road a car ahead that starts some way off, brakes at random times at up to b_L
// (half of its brakings at b_L exactly: the adversary favours the extreme), and at
// its last braking stops and stands a while before it drives on. Reproducible: the
// same seed and road index give the same script on any machine.
#include <cstdint>

#include "model/vehicle.hpp"
#include "sim/scripted_leader.hpp"

namespace advroad {

struct RandomLeaderSpec {
  double worst_decel_mps2 = 9.0;   // b_L
  double standstill_gap_m = 3.0;   // g_0
  int brakings_max = 3;            // 1 .. this many brakings per road
  double first_braking_s = 2.0;    // brakings start in [first, last] [s]
  double last_braking_s = 40.0;
  double gap_min_m = 5.0, gap_max_m = 40.0;  // start gap beyond what the ego needs to stop
  double speed_fraction_min = 0.5;           // cruise speed: this fraction .. 1 of the top speed
};

// InputError naming the option (--leader-decel, --leader-brakings, ...).
void validate(const RandomLeaderSpec& spec);

// The leader of road `index`: its cruise speed in [fraction, 1] of `top_speed`, its start
// gap g_0 + the ego's stopping distance from `ego_start_v` at `ego_decel` + [gap_min, gap_max]
// (so that the start is inside the guarantee's premise).
ScriptedLeaderSpec random_leader(const RandomLeaderSpec& spec, double top_speed, double ego_start_v, double ego_decel,
                                 std::uint64_t seed, int index);

}  // namespace advroad
