# Run-time options of ThreadSanitizer for the tests of an ADVROAD_TSAN build
# (included by the top-level CMakeLists.txt), written like sanitizers.cmake: ctest
# reads the generated tsan_env.cmake before it runs anything, and an option the
# caller already set in the environment wins.
#
#   TSAN: the suppressions in tsan.supp (races inside the Debian libraries only);
#         a report fails the program at exit (exitcode 66); halt_on_error stays off
#         so that one run lists every race it sees. history_size=4 keeps the last
#         512K accesses of each thread (the default 128K): a solve makes many, and a
#         report whose earlier access is forgotten has no stack for it.
#         second_deadlock_stack: both stacks of each edge of a lock-order cycle.
set(ADVROAD_TSAN_ENV
    TSAN_OPTIONS=suppressions=${CMAKE_CURRENT_LIST_DIR}/tsan.supp:print_suppressions=0:second_deadlock_stack=1:history_size=4)

include(${CMAKE_CURRENT_LIST_DIR}/env_file.cmake)
advroad_sanitizer_env_file(${PROJECT_BINARY_DIR}/tsan_env.cmake ${ADVROAD_TSAN_ENV})
