# Rebuilds a network in a scratch folder and fails if netconvert warns about anything.
#   cmake -DNETCONVERT=... -DSUMO_HOME=... -DSOURCES=dir/name -DOUT=dir "-DOPTIONS=a;b" -P check_netconvert_clean.cmake
foreach(var NETCONVERT SUMO_HOME SOURCES OUT OPTIONS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_netconvert_clean.cmake: -D${var}=... is required")
  endif()
endforeach()
get_filename_component(name "${SOURCES}" NAME)
file(MAKE_DIRECTORY "${OUT}")
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=${SUMO_HOME}
          ${NETCONVERT} --node-files "${SOURCES}.nod.xml" --edge-files "${SOURCES}.edg.xml"
          --output-file "${OUT}/${name}.net.xml" ${OPTIONS}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "netconvert failed (exit code ${rc})")
endif()
if("${out}${err}" MATCHES "Warning")
  message(FATAL_ERROR "netconvert warned while building ${name}")
endif()
