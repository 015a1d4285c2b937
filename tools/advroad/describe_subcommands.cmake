# Writes advroad's list of subcommands (main.cpp includes it) from the subcommands'
# programs themselves: each prints its name and description with --advroad-describe.
#   cmake "-DPROGRAMS=advroad-kernel;advroad-run" -DOUT=subcommands.inc -P describe_subcommands.cmake
foreach(var PROGRAMS OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "describe_subcommands.cmake needs -D${var}=...")
  endif()
endforeach()
set(table "// Written by describe_subcommands.cmake from the programs' --advroad-describe.\n")
foreach(program IN LISTS PROGRAMS)
  # A sanitizer build's program must not fail here on a leak report.
  execute_process(COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0 ${program} --advroad-describe
                  OUTPUT_VARIABLE text RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${program} --advroad-describe failed (${rc})")
  endif()
  string(REGEX MATCH "^([^\n]*)\n([^\n]*)" match "${text}")
  set(name "${CMAKE_MATCH_1}")
  set(description "${CMAKE_MATCH_2}")
  foreach(s name description)
    string(REPLACE "\\" "\\\\" ${s} "${${s}}")
    string(REPLACE "\"" "\\\"" ${s} "${${s}}")
  endforeach()
  string(APPEND table "{\"${name}\", \"${description}\"},\n")
endforeach()
# Newer than the programs either way, so the build does not ask them again.
file(WRITE "${OUT}" "${table}")
