#pragma once
// Where SUMO is shown the ego's front on an internal junction lane, around SUMO 1.15's
// bookkeeping of the lanes a remote-controlled vehicle's back occupies.
//
// SUMO moves a vehicle placed by moveToXY along its route before it places it, by the
// route distance to the new place, and lists the lanes its back is on from there. On an
// internal lane that distance comes out as 0 (MSVehicle::getDistanceToPosition measures
// from the edge after the junction), so the list is the previous step's. Once the front
// is a car length into the internal lane the back is on none of them; if two or more
// are still listed, the next vehicle that asks for the last car on the first of them
// makes SUMO fail an assertion (MSVehicle::getBackPositionOnLane). It takes a lane
// before the junction shorter than one step's travel (the 0.2 m edges of imported
// networks such as SUMO's Bologna "acosta" scenario).
//
// The hold: in the step that would take the front past a car length into the internal
// lane while the back is still beyond the lane before it, SUMO is shown the front just
// short of a car length (the back on that one lane); the next step shows it where the
// plant is. SUMO's ego lags the plant by at most one step's travel, for one step.
namespace advroad {

struct InternalLaneMove {
  double prev_pos = 0.0;       // [m] SUMO's front on the internal lane now (SUMO's lane position)
  double new_pos = 0.0;        // [m] where the plant's front puts it this step
  double car_length = 0.0;     // [m]
  double behind_length = 0.0;  // [m] SUMO's length of the lane before the internal lane on the route
};

// The lane position to show SUMO: new_pos, or just short of a car length in the step
// described above (never behind prev_pos).
double internal_lane_pos_to_show(const InternalLaneMove& move);

}  // namespace advroad
