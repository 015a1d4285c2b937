advroad_add_test(test_plant SOURCES test_plant.cpp LIBS advroad_sim LABELS sim)
advroad_add_test(test_closed_loop SOURCES test_closed_loop.cpp LIBS advroad_sim LABELS sim)
target_compile_definitions(test_closed_loop PRIVATE ADVROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
advroad_add_test(test_step_record SOURCES test_step_record.cpp LIBS advroad_sim LABELS sim)
advroad_add_test(test_falsify SOURCES test_falsify.cpp LIBS advroad_sim LABELS sim)
advroad_add_test(test_falsify_findings SOURCES test_falsify_findings.cpp LIBS advroad_sim LABELS sim)
target_compile_definitions(test_falsify_findings PRIVATE ADVROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
advroad_add_test(test_scripted_leader SOURCES test_scripted_leader.cpp LIBS advroad_sim LABELS sim)
advroad_add_test(test_stress_families SOURCES test_stress_families.cpp LIBS advroad_sim LABELS sim)
# The fault-injection sweep: 32 closed-loop runs through a bend, minutes. One label
# only: gtest_discover_tests spreads a list over separate properties.
advroad_add_test(test_fallback_sweep SOURCES test_fallback_sweep.cpp LIBS advroad_sim LABELS slow)
advroad_add_test(test_fallback_replay SOURCES test_fallback_replay.cpp LIBS advroad_sim LABELS sim)

# The SUMO networks (sumo_nets/): built by the sumo_nets target, checked here.
if(NOT DEFINED ADVROAD_SUMO_NET_DIR)
  return()
endif()
find_program(ADVROAD_SUMO sumo)
find_package(Python3 COMPONENTS Interpreter)
set(net_sources "${PROJECT_SOURCE_DIR}/sumo_nets")
set(scratch "${CMAKE_CURRENT_BINARY_DIR}/sumo_scratch")

foreach(net IN LISTS ADVROAD_SUMO_NETS)
  add_test(NAME sumo_netconvert_clean_${net}
           COMMAND ${CMAKE_COMMAND} -DNETCONVERT=${ADVROAD_NETCONVERT} -DSUMO_HOME=${ADVROAD_SUMO_HOME}
                   -DSOURCES=${net_sources}/${net} -DOUT=${scratch}/netconvert
                   "-DOPTIONS=${ADVROAD_NETCONVERT_OPTIONS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_netconvert_clean.cmake)
  set_tests_properties(sumo_netconvert_clean_${net} PROPERTIES LABELS sumo)
  if(ADVROAD_SUMO)
    # 200 s of background traffic only (the ego is added by the plugin).
    add_test(NAME sumo_traffic_${net}
             COMMAND ${CMAKE_COMMAND} -DSUMO=${ADVROAD_SUMO} -DSUMO_HOME=${ADVROAD_SUMO_HOME}
                     -DNET=${ADVROAD_SUMO_NET_DIR}/${net}.net.xml -DROUTES=${ADVROAD_SUMO_NET_DIR}/${net}.rou.xml
                     -DEND=200 -DOUT=${scratch}/run -P ${CMAKE_CURRENT_SOURCE_DIR}/check_sumo_run.cmake)
    set_tests_properties(sumo_traffic_${net} PROPERTIES LABELS sumo)
  endif()
endforeach()

if(Python3_Interpreter_FOUND)
  add_test(NAME sumo_net_geometry
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_net_geometry.py
                   ${net_sources} ${ADVROAD_SUMO_NET_DIR})
  set(generated)
  foreach(net IN LISTS ADVROAD_SUMO_NETS)
    list(APPEND generated ${net}.nod.xml ${net}.edg.xml ${net}.rou.xml ${net}.sumocfg)
  endforeach()
  add_test(NAME sumo_sources_up_to_date
           COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSOURCE_DIR=${net_sources}
                   -DOUT=${scratch}/sources "-DFILES=${generated}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_sources_fresh.cmake)
  set_tests_properties(sumo_net_geometry sumo_sources_up_to_date PROPERTIES LABELS sumo)
endif()
