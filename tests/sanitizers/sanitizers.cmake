# Run-time options of AddressSanitizer, LeakSanitizer and UBSan for the tests of an
# ADVROAD_SANITIZE build (included by the top-level CMakeLists.txt). ctest reads
# the generated sanitizer_env.cmake before it runs anything (TEST_INCLUDE_FILES),
# so `ctest` in the build folder applies them without any setup; an option the
# caller already set in the environment wins.
#
#   ASAN: leaks are errors; initialisation order and string functions checked.
#   UBSAN: a stack trace with each finding (the build aborts on the first one).
#   LSAN: the suppressions in lsan.supp (leaks inside the Debian libraries only).
set(ADVROAD_SANITIZER_ENV
    ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_string_checks=1:detect_stack_use_after_return=0
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_LIST_DIR}/lsan.supp:print_suppressions=0)

set(env_file ${PROJECT_BINARY_DIR}/sanitizer_env.cmake)
set(text "# Generated from tests/sanitizers/sanitizers.cmake.\n")
foreach(assignment IN LISTS ADVROAD_SANITIZER_ENV)
  string(REGEX MATCH "^[A-Z_]+" variable "${assignment}")
  string(LENGTH "${variable}=" skip)
  string(SUBSTRING "${assignment}" ${skip} -1 value)
  string(APPEND text "if(NOT DEFINED ENV{${variable}})\n  set(ENV{${variable}} \"${value}\")\nendif()\n")
endforeach()
file(WRITE ${env_file} "${text}")
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${env_file})
