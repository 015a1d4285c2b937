#pragma once
// One vehicle the controller drives in the co-simulation (the ego, or one of the
// fleet): its road (its route's lanes, road_feed.hpp), its controller and plant, and
// its view of the traffic (every other vehicle, controlled or not: SPEC 8.2).
//
// A step is cut in three so that SUMO is called from one thread only: sense() reads
// SUMO (road, traffic, signals) and sets the controller's limits; solve() runs the
// controller and the plant and calls nothing of SUMO, so the solves of several
// vehicles may run in parallel; finish() records the step, and push() moves the
// vehicle in SUMO to the plant's pose.
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "cut_in.hpp"
#include "ego_bridge.hpp"
#include "ego_vehicle.hpp"
#include "fleet_outputs.hpp"
#include "mpc/controller.hpp"
#include "road/road.hpp"
#include "road_feed.hpp"
#include "scenario.hpp"
#include "sim/closed_loop.hpp"
#include "sim/plant.hpp"
#include "sim/step_record.hpp"
#include "sumo_api.hpp"
#include "lane_change_gate.hpp"
#include "traffic_view.hpp"
#include "yield_rule.hpp"

namespace advroad {

class ControlledVehicle {
 public:
  // `view`: the scenario as this vehicle's (its id, route and start lane in `ego`, its
  // end in `end`); `vehicle`: its vType and route. Reads and checks the route's lanes
  // (InputError as RoadFeed's). Nothing is added to SUMO.
  ControlledVehicle(sumo::SumoApi& api, Scenario view, EgoVehicle vehicle, const MpcConfig& config,
                    const VehicleParams& car, const PlantParams& plant, bool is_ego);
  ControlledVehicle(const ControlledVehicle&) = delete;
  ControlledVehicle& operator=(const ControlledVehicle&) = delete;

  MpcController& controller() { return mpc_; }
  // Adds the vehicle to SUMO (EgoBridge::insert); returns the SUMO steps taken.
  int insert() { return bridge_.insert(view_.file); }
  // Takes the vehicle over where SUMO has it, at `speed`: the plant starts at its pose,
  // the road is read up to `route_s` (about where it is on its route) and the look-ahead
  // beyond, and SUMO's driver is switched off.
  void start(double speed, double route_s = 0.0, bool switch_off_driver = false);

  // Reads the road and the traffic; false once the vehicle has reached its end.
  bool sense();
  // The controller's step and the plant's period; no SUMO call. An exception is kept
  // (error()) for the caller to handle on its thread.
  void solve() noexcept;
  // The step's record, with the traffic's columns and the lane; kept in records().
  const StepRecord& finish();
  void push() { bridge_.push(*plant_, feed_.lanes(), ts_); }

  std::exception_ptr error() const { return error_; }
  const std::string& id() const { return view_.ego.id; }
  bool is_ego() const { return is_ego_; }
  EgoBridge& bridge() { return bridge_; }
  double time() const { return loop_->time(); }
  double speed() const { return plant_->speed(); }
  // The records, kept in `sink` from now on (the ego's in the run's result).
  void keep_records_in(std::vector<StepRecord>& sink) { sink_ = &sink; }
  std::vector<StepRecord>& records() { return *sink_; }
  const TrafficTally& tally() const { return tally_; }

 private:
  TrafficSnapshot follow_traffic(double s, double speed);
  void measure_leader(double gap, double speed, double leader_speed);

  sumo::SumoApi& api_;
  Scenario view_;
  EgoVehicle vehicle_;
  VehicleParams car_;
  PlantParams plant_params_;
  double ts_;
  bool is_ego_;
  MpcController mpc_;
  RoadFeed feed_;
  EgoBridge bridge_;
  std::optional<Plant> plant_;
  std::optional<Road> road_;
  std::optional<ClosedLoop> loop_;
  std::optional<TrafficView> traffic_;
  std::optional<LaneChangeGate> gate_;  // a lane change of the route waits for its gaps
  YieldRule yield_;
  CutInGuard cut_ins_;
  // The step in flight.
  TrafficSnapshot seen_;
  double front_ = 0.0;
  std::string lane_;
  StepRecord record_;
  std::exception_ptr error_;
  // The crossing of a stop line is seen against the previous step's light.
  std::optional<SignalView> last_signal_;
  double last_front_ = 0.0;
  std::vector<StepRecord> records_;
  std::vector<StepRecord>* sink_ = &records_;
  TrafficTally tally_;
};

}  // namespace advroad
