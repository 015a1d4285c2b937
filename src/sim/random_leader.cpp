#include "sim/random_leader.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/error.hpp"
#include "sim/split_mix.hpp"

namespace advroad {

void validate(const RandomLeaderSpec& spec) {
  ScriptedLeaderSpec leader;
  leader.worst_decel_mps2 = spec.worst_decel_mps2;
  leader.standstill_gap_m = spec.standstill_gap_m;
  validate(leader);
  if (spec.brakings_max < 1) throw InputError("--leader-brakings " + std::to_string(spec.brakings_max) + " must be at least 1");
  if (!(spec.first_braking_s >= 0 && spec.last_braking_s >= spec.first_braking_s && std::isfinite(spec.last_braking_s)))
    throw InputError("--leader-last-braking " + std::to_string(spec.last_braking_s) + " must be a time >= " +
                     std::to_string(spec.first_braking_s) + " [s]");
  if (!(spec.gap_min_m > 0 && spec.gap_max_m >= spec.gap_min_m && std::isfinite(spec.gap_max_m)))
    throw InputError("--leader-gap-max " + std::to_string(spec.gap_max_m) + " must be a gap >= " + std::to_string(spec.gap_min_m) +
                     " [m]");
  if (!(spec.speed_fraction_min >= 0 && spec.speed_fraction_min <= 1))
    throw InputError("--leader-speed-min " + std::to_string(spec.speed_fraction_min) + " must be in [0, 1]");
}

ScriptedLeaderSpec random_leader(const RandomLeaderSpec& spec, double top_speed, double ego_start_v, double ego_decel,
                                 std::uint64_t seed, int index) {
  // Its own stream: the road's generator (random_road.cpp) is seeded seed * 1000003 + index.
  SplitMix rng((seed ^ 0x6c6561646572ull) * 1000033ull + static_cast<std::uint64_t>(index));
  ScriptedLeaderSpec leader;
  leader.worst_decel_mps2 = spec.worst_decel_mps2;
  leader.standstill_gap_m = spec.standstill_gap_m;
  leader.speed_mps = rng.uniform(spec.speed_fraction_min, 1.0) * top_speed;
  leader.start_gap_m = spec.standstill_gap_m + ego_start_v * ego_start_v / (2.0 * ego_decel) +
                       rng.uniform(spec.gap_min_m, spec.gap_max_m);
  const int count = 1 + static_cast<int>(rng.next() % static_cast<std::uint64_t>(spec.brakings_max));
  for (int i = 0; i < count; ++i) {
    LeaderBraking b;
    b.t_s = rng.uniform(spec.first_braking_s, spec.last_braking_s);
    b.decel_mps2 = rng.uniform(0, 1) < 0.5 ? spec.worst_decel_mps2 : rng.uniform(0.1, 1.0) * spec.worst_decel_mps2;
    b.duration_s = rng.uniform(0.3, 4.0);
    leader.brakings.push_back(b);
  }
  std::sort(leader.brakings.begin(), leader.brakings.end(),
            [](const LeaderBraking& a, const LeaderBraking& b) { return a.t_s < b.t_s; });
  // The last one stops the car (from at most its cruise speed) and stands 1 to 8 s.
  LeaderBraking& last = leader.brakings.back();
  last.duration_s = leader.speed_mps / last.decel_mps2 + rng.uniform(1.0, 8.0);
  return leader;
}

}  // namespace advroad
