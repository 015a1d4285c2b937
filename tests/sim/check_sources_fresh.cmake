# Regenerates the plain-XML sources with make_roads.py and fails if the committed
# ones differ (someone edited the script without rerunning it, or the XML by hand).
#   cmake -DPYTHON=python3 -DSOURCE_DIR=sumo_nets -DOUT=dir "-DFILES=a;b" -P check_sources_fresh.cmake
foreach(var PYTHON SOURCE_DIR OUT FILES)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_sources_fresh.cmake: -D${var}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND ${PYTHON} "${SOURCE_DIR}/make_roads.py" "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "make_roads.py failed (exit code ${rc})")
endif()
set(stale)
foreach(file IN LISTS FILES)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${SOURCE_DIR}/${file}" "${OUT}/${file}"
                  RESULT_VARIABLE differs)
  if(NOT differs EQUAL 0)
    list(APPEND stale "${file}")
  endif()
endforeach()
if(stale)
  message(FATAL_ERROR "out of date, rerun `python3 sumo_nets/make_roads.py`: ${stale}")
endif()
