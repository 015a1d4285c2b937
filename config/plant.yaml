# Simulation plant: dynamic single-track model with linear tyres (Rajamani, "Vehicle
# Dynamics and Control", 2nd ed., ch. 2), blended into the kinematic bicycle between
# kinematic_below and dynamic_above (Kabzan et al. 2019). See src/sim/plant.hpp.
#
# Mass, inertia and tyres: CommonRoad vehicle 2, BMW 320i (Althoff et al.,
# "CommonRoad: Vehicle Models", parameters_vehicle2):
#   m   = 74.91452 lb s^2/ft = 1093.3 kg
#   I_z = 1321.416 lb ft s^2 = 1791.6 kg m^2
#   C_S = 20.89 1/rad (C_Sf = C_Sr, cornering stiffness per unit axle load), mu = 1.0489;
#   CommonRoad's single-track model uses F_y = C_S mu F_z alpha, so with the static
#   load F_z = m g l_r / L = 5363 N per axle: C = 20.89 * 1.0489 * 5363 = 117500 N/rad.
# Axle distances: the paper's l_f = l_r = 1.34 m (SPEC section 2), not CommonRoad's
# 1.156 / 1.422. With equal axle loads and equal C_S the car is neutral steer
# (understeer gradient m/L (l_r/C_f - l_f/C_r) = 0), as CommonRoad's model is; raise
# cornering_stiffness_rear for understeer.
plant:
  mass: 1093.3                       # m [kg]
  yaw_inertia: 1791.6                # I_z [kg m^2]
  front_axle_to_cog: 1.34            # l_f [m]
  rear_axle_to_cog: 1.34             # l_r [m]
  cornering_stiffness_front: 117500  # C_f, whole axle [N/rad]
  cornering_stiffness_rear: 117500   # C_r, whole axle [N/rad]
  kinematic_below: 3.0               # purely kinematic below this vx [m/s] (Kabzan)
  dynamic_above: 5.0                 # purely dynamic above this vx [m/s] (Kabzan)
  kinematic_relaxation_time: 0.02    # kinematic vy, yaw rate follow the no-slip values [s]
  max_substep: 0.005                 # RK4 sub-step [s]: 10 per 0.05 s control period
