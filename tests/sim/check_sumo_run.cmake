# Runs SUMO on a network with its background traffic and fails on any teleport,
# collision or emergency stop.
#   cmake -DSUMO=sumo -DSUMO_HOME=... -DNET=x.net.xml -DROUTES=x.rou.xml -DEND=200 -DOUT=dir -P check_sumo_run.cmake
foreach(var SUMO SUMO_HOME NET ROUTES END OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_sumo_run.cmake: -D${var}=... is required")
  endif()
endforeach()
get_filename_component(name "${NET}" NAME_WE)
file(MAKE_DIRECTORY "${OUT}")
set(stats "${OUT}/${name}.statistics.xml")
file(REMOVE "${stats}")
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=${SUMO_HOME}
          ${SUMO} -n "${NET}" -r "${ROUTES}" --end ${END} --step-length 0.05 --lateral-resolution 0.8
          --duration-log.statistics true --no-step-log true --statistic-output "${stats}"
          --collision.action warn --seed 42
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sumo failed (exit code ${rc})")
endif()
if(NOT EXISTS "${stats}")
  message(FATAL_ERROR "sumo wrote no statistics to ${stats}")
endif()
file(READ "${stats}" xml)
function(read_attribute element attribute out_var)
  if(NOT xml MATCHES "<${element}[^>]* ${attribute}=\"([0-9]+)\"")
    message(FATAL_ERROR "no ${element} ${attribute} in ${stats}")
  endif()
  set(${out_var} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()
read_attribute(vehicles inserted inserted)
read_attribute(teleports total teleports)
read_attribute(safety collisions collisions)
read_attribute(safety emergencyStops emergency_stops)
message("${name}: ${inserted} vehicles inserted, ${teleports} teleports, ${collisions} collisions, "
        "${emergency_stops} emergency stops in ${END} s")
if(inserted EQUAL 0)
  message(FATAL_ERROR "no vehicle was inserted")
endif()
if(NOT teleports EQUAL 0 OR NOT collisions EQUAL 0 OR NOT emergency_stops EQUAL 0)
  message(FATAL_ERROR "background traffic is not clean")
endif()
