# The SUMO coupling. sumo_backend.cpp is compiled twice: against libsumo (SUMO
# embedded in the process, the default) and against libtraci (an external sumo or
# sumo-gui over TraCI). Their C++ APIs are the same, in different namespaces.
find_package(SUMO REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

add_library(advroad_sumo_libsumo OBJECT sumo_backend.cpp)
target_link_libraries(advroad_sumo_libsumo PRIVATE SUMO::libsumocpp)
add_library(advroad_sumo_traci OBJECT sumo_backend.cpp)
target_compile_definitions(advroad_sumo_traci PRIVATE ADVROAD_SUMO_TRACI)
target_link_libraries(advroad_sumo_traci PRIVATE SUMO::libtracicpp)

add_library(advroad_plugin route_lanes.cpp lane_change.cpp lane_change_gate.cpp scenario.cpp run_config.cpp sumo_session.cpp ego_vehicle.cpp ego_bridge.cpp internal_lane_hold.cpp hidden_internal_lanes.cpp road_feed.cpp tight_bend.cpp
            run_outputs.cpp traffic_view.cpp traffic_rules.cpp yield_rule.cpp cut_in.cpp ssm_summary.cpp sumo_xml.cpp cosim.cpp
            controlled_vehicle.cpp fleet.cpp fleet_outputs.cpp solve_pool.cpp junction_obstacle.cpp
            $<TARGET_OBJECTS:advroad_sumo_libsumo> $<TARGET_OBJECTS:advroad_sumo_traci>)
target_include_directories(advroad_plugin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(advroad_plugin PUBLIC advroad_sim PRIVATE fmt::fmt Threads::Threads SUMO::libsumocpp SUMO::libtracicpp)
