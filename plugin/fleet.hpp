#pragma once
// The fleet (scenario key `fleet`): the vehicles of SUMO's own traffic the controller
// drives besides the ego, from their departure until the end of their route, where
// SUMO's driver takes them the last metres to their arrival. A vehicle is the
// fleet's when its vType is fleet.type, or when it is a passenger vehicle whose hash
// of id and seed falls below fleet.share (the same vehicles in every run with the
// seed, and at a larger share a superset). Each has its own road, controller and
// plant (controlled_vehicle.hpp) and sees every other vehicle as traffic.
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "controlled_vehicle.hpp"
#include "fleet_outputs.hpp"
#include "sim/metrics.hpp"
#include "sumo_api.hpp"

namespace advroad {

// A value in [0, 1) from a vehicle's id and the seed (FNV-1a, then a 64-bit mix).
double fleet_hash(const std::string& id, int seed);

class Fleet {
 public:
  // `ego_id`: never the fleet's. Nothing is read from SUMO yet.
  Fleet(sumo::SumoApi& api, const Scenario& scenario, int seed, const MpcConfig& config, const VehicleParams& car,
        const PlantParams& plant);
  ~Fleet();

  // InputError naming the scenario file when fleet.type is not a vType SUMO has loaded
  // or is not the car's size. Call once SUMO runs.
  void check_type();
  // Takes over the fleet's vehicles among `ids` not seen before (InputError for one
  // that is not the car's size).
  void adopt(const std::vector<std::string>& ids);
  // Senses each driving vehicle; hands back to SUMO those at their route's end.
  // Returns those that step now.
  std::vector<ControlledVehicle*> sense();
  // After the solves: each vehicle's record, and its pose pushed to SUMO; a vehicle
  // whose step failed is handed back to SUMO (end error).
  void finish(const std::vector<ControlledVehicle*>& stepped);
  // After SUMO's step: collisions, teleports, arrivals and vehicles gone.
  void after_step(const std::vector<sumo::Collision>& collisions, const std::vector<std::string>& teleporting,
                  const std::vector<std::string>& arrived, const std::vector<std::string>& ids);

  bool controls(const std::string& id) const { return driving_.count(id) > 0; }
  int driving() const { return static_cast<int>(driving_.size()); }
  int skipped() const { return skipped_; }  // fleet vehicles whose route the controller cannot drive
  // Every fleet vehicle's row (its records' metrics computed), in the order taken over.
  std::vector<FleetRow> rows();
  // A fleet vehicle's records (log.csv's rows), driving or handed back.
  const std::vector<StepRecord>& records(const std::string& id);
  std::set<std::string> ids() const { return {order_.begin(), order_.end()}; }

 private:
  bool selects(const std::string& id);
  void take_over(const std::string& id);
  void release(const std::string& id, const std::string& end, bool hand_to_sumo);

  sumo::SumoApi& api_;
  const Scenario& sc_;
  int seed_;
  const MpcConfig& config_;
  VehicleParams car_;
  PlantParams plant_;
  std::set<std::string> seen_;
  std::map<std::string, std::unique_ptr<ControlledVehicle>> driving_;
  std::map<std::string, FleetRow> rows_;
  std::map<std::string, std::vector<StepRecord>> logs_;
  std::vector<std::string> order_;  // ids in the order taken over
  int skipped_ = 0;
};

}  // namespace advroad
