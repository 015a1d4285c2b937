#pragma once
// A car ahead of the ego on the same road, with its own longitudinal model and a
// script of brakings, for the closed loop without SUMO (stress --leader, falsify
// --space leader). The controller sees it as the SUMO plugin sees a SUMO leader
// (plugin/traffic_rules.cpp, SPEC 8.2): a path limit behind its worst case, braking at
// b_L from now until it stops, and that worst case's stopping point as an obstacle of
// the braking envelope; so the guarantee under test is the plugin's.
//
// The model, on the road's arc length s (the leader's rear bumper): it cruises at its
// speed; a braking decelerates at its rate (at most b_L) for its duration, or until
// the car stops, which then stands until the braking's end; after a braking it speeds
// up again at accel_mps2 to its cruise speed. The acceleration is held over each
// control period (the one at the period's start) and integrated exactly, a stop
// included. Braking never harder than b_L never moves the worst-case stopping point
// s + v^2 / (2 b_L) back (its rate is v (1 - b / b_L) >= 0), which is what the
// guarantee assumes of a leader.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/vehicle.hpp"
#include "mpc/path_limit.hpp"

namespace advroad {

struct LeaderBraking {
  double t_s = 0.0;         // start [s] of the run
  double decel_mps2 = 1.0;  // (0, b_L]
  double duration_s = 1.0;  // > 0
};

struct ScriptedLeaderSpec {
  double start_gap_m = 30.0;        // its rear bumper ahead of the ego's front bumper at the start
  double speed_mps = 8.0;           // start and cruise speed
  double accel_mps2 = 1.0;          // back to the cruise speed after a braking
  double worst_decel_mps2 = 9.0;    // b_L the ego assumes (SUMO's passenger emergencyDecel)
  double length_m = 5.0;
  double standstill_gap_m = 3.0;    // g_0 (the plugin's traffic.standstill_gap_m)
  std::vector<LeaderBraking> brakings;
};

// InputError naming the option (CLI names: --leader-decel, ...) when out of range.
void validate(const ScriptedLeaderSpec& spec);

nlohmann::json to_json(const ScriptedLeaderSpec& spec);
// InputError naming the key when the JSON is not a leader.
ScriptedLeaderSpec scripted_leader_from_json(const nlohmann::json& j);

// The controller's view of a leader (SPEC 8.2), as the plugin's traffic_limits builds
// it: s_k + l_front + g_0 <= s_L(t_k) at every node, and the worst case's stopping
// point less l_front + g_0 an obstacle of the envelope.
struct LeaderLimits {
  mpc::PathLimit limit;
  std::vector<double> obstacles_s;
};
LeaderLimits leader_limits(double leader_rear_s, double leader_speed, double worst_decel, double standstill_gap,
                           const VehicleParams& car);

class ScriptedLeader {
 public:
  // `ego_front_s`: the ego's front bumper at the start.
  ScriptedLeader(const ScriptedLeaderSpec& spec, double ego_front_s);

  double rear_s() const { return s_; }
  double speed() const { return v_; }
  const ScriptedLeaderSpec& spec() const { return spec_; }
  // The acceleration the script asks at time t of the run.
  double acceleration(double t) const;
  // One period of length dt from time t.
  void advance(double t, double dt);
  LeaderLimits limits(const VehicleParams& car) const;

 private:
  ScriptedLeaderSpec spec_;
  double s_ = 0.0, v_ = 0.0;
};

// Rear axle to front bumper (plugin/traffic_rules.hpp's front_overhang).
inline double front_overhang_of(const VehicleParams& car) { return car.rear_to_centre + car.half_length(); }

}  // namespace advroad
