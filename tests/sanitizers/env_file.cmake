# advroad_sanitizer_env_file(FILE ASSIGNMENT...): writes FILE, which sets each
# VARIABLE=value of the list in the environment unless the caller already set it,
# and has ctest read it before it runs anything (TEST_INCLUDE_FILES). The sanitizers'
# run-time options (sanitizers.cmake, tsan.cmake) come with the build this way.
function(advroad_sanitizer_env_file env_file)
  set(text "# Generated from tests/sanitizers/ (advroad_sanitizer_env_file).\n")
  foreach(assignment IN LISTS ARGN)
    string(REGEX MATCH "^[A-Z_]+" variable "${assignment}")
    string(LENGTH "${variable}=" skip)
    string(SUBSTRING "${assignment}" ${skip} -1 value)
    string(APPEND text "if(NOT DEFINED ENV{${variable}})\n  set(ENV{${variable}} \"${value}\")\nendif()\n")
  endforeach()
  file(WRITE ${env_file} "${text}")
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${env_file})
endfunction()
