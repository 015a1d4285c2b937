# Fuzz targets of the input readers: tests/fuzz/<target>/ holds each one's seed
# corpus (small files, committed); what a run finds goes to the build tree.
#
# With clang (ADVROAD_FUZZ), each target is a libFuzzer program over
# coverage-instrumented copies of the libraries it reads with (<lib>_fuzz, built
# with ASan + UBSan too), and ctest runs it for ADVROAD_FUZZ_SECONDS on the corpus
# (label fuzz). Without clang the same sources are built with replay_main.cpp and
# ctest replays the corpus once, so every build keeps the seeds and past findings
# working.
#
# Run one by hand (clang build):
#   build/tests/fuzz/fuzz_polyline -max_total_time=600 build/tests/fuzz/polyline/corpus tests/fuzz/polyline
# A crash is saved as build/tests/fuzz/<target>/crash-*; replay it by passing the file.

set(FUZZ_SEEDS ${CMAKE_CURRENT_SOURCE_DIR})

if(ADVROAD_FUZZ)
  set(FUZZ_SANITIZERS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)

  # A coverage-instrumented copy of a library target: same sources, definitions
  # and include folders; its advroad_* dependencies replaced by their copies.
  function(advroad_fuzz_copy lib)
    set(copy ${lib}_fuzz)
    if(TARGET ${copy})
      return()
    endif()
    get_target_property(dir ${lib} SOURCE_DIR)
    get_target_property(sources ${lib} SOURCES)
    list(TRANSFORM sources PREPEND "${dir}/" REGEX "^[^/$]")
    add_library(${copy} STATIC EXCLUDE_FROM_ALL ${sources})
    foreach(property COMPILE_DEFINITIONS INCLUDE_DIRECTORIES)
      get_target_property(value ${lib} ${property})
      if(value)
        set_property(TARGET ${copy} PROPERTY ${property} ${value})
      endif()
    endforeach()
    get_target_property(includes ${lib} INTERFACE_INCLUDE_DIRECTORIES)
    if(includes)
      target_include_directories(${copy} INTERFACE ${includes})
    endif()
    get_target_property(deps ${lib} LINK_LIBRARIES)
    if(deps)
      foreach(dep IN LISTS deps)
        if(dep MATCHES "^advroad_" AND TARGET ${dep})
          advroad_fuzz_copy(${dep})
          set(dep ${dep}_fuzz)
        endif()
        target_link_libraries(${copy} PUBLIC ${dep})
      endforeach()
    endif()
    target_compile_options(${copy} PRIVATE -g -fsanitize=fuzzer-no-link ${FUZZ_SANITIZERS})
  endfunction()
endif()

add_custom_target(fuzz_targets)

# advroad_fuzz_target(name SOURCES ... LIBS ...): tests/fuzz/<name>/ is its corpus
# and <name>.dict, if present, its dictionary.
function(advroad_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
  set(exe fuzz_${name})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${name})
  file(MAKE_DIRECTORY ${work}/corpus)
  if(ADVROAD_FUZZ)
    foreach(lib IN LISTS F_LIBS)
      advroad_fuzz_copy(${lib})
    endforeach()
    list(TRANSFORM F_LIBS APPEND _fuzz)
    add_executable(${exe} ${F_SOURCES})
    target_compile_options(${exe} PRIVATE -g -fsanitize=fuzzer-no-link ${FUZZ_SANITIZERS})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer ${FUZZ_SANITIZERS})
  else()
    add_executable(${exe} ${F_SOURCES} replay_main.cpp)
  endif()
  target_link_libraries(${exe} PRIVATE ${F_LIBS})
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests ${F_INCLUDES})
  add_dependencies(fuzz_targets ${exe})

  if(ADVROAD_FUZZ)
    set(args -max_total_time=${ADVROAD_FUZZ_SECONDS} -timeout=25 -rss_limit_mb=2048 -print_final_stats=1
             -artifact_prefix=${work}/)
    if(EXISTS ${FUZZ_SEEDS}/${name}.dict)
      list(APPEND args -dict=${FUZZ_SEEDS}/${name}.dict)
    endif()
    # New inputs go to the first folder (build tree); the seeds are only read.
    add_test(NAME fuzz.${name} COMMAND ${exe} ${args} ${work}/corpus ${FUZZ_SEEDS}/${name})
    math(EXPR limit "${ADVROAD_FUZZ_SECONDS} + 300")
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${limit}
                         ENVIRONMENT "UBSAN_OPTIONS=print_stacktrace=1")
  else()
    add_test(NAME fuzz.${name}.replay COMMAND ${exe} ${FUZZ_SEEDS}/${name})
    set_tests_properties(fuzz.${name}.replay PROPERTIES LABELS fuzz)
  endif()
endfunction()

advroad_fuzz_target(polyline SOURCES fuzz_polyline.cpp LIBS advroad_road)
advroad_fuzz_target(kernel_file SOURCES fuzz_kernel_file.cpp LIBS advroad_safeset)
advroad_fuzz_target(nn_model SOURCES fuzz_nn_model.cpp LIBS advroad_safeset)
advroad_fuzz_target(vehicle_config SOURCES fuzz_vehicle_config.cpp LIBS advroad_model)
# The scenario reader is one file of plugin/ over src/model; it is compiled in here
# rather than linking advroad_plugin (SUMO, the whole controller).
advroad_fuzz_target(scenario SOURCES fuzz_scenario.cpp ${PROJECT_SOURCE_DIR}/plugin/scenario.cpp
                    LIBS advroad_model INCLUDES ${PROJECT_SOURCE_DIR}/plugin)
