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

include(${CMAKE_CURRENT_LIST_DIR}/env_file.cmake)
advroad_sanitizer_env_file(${PROJECT_BINARY_DIR}/sanitizer_env.cmake ${ADVROAD_SANITIZER_ENV})
