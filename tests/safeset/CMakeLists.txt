advroad_add_test(test_safeset SOURCES test_discriminating_domain.cpp test_kernel.cpp test_kernel_io.cpp LIBS advroad_safeset)
advroad_add_test(test_kernel_full SOURCES test_kernel_full.cpp LIBS advroad_safeset LABELS slow)
advroad_add_test(test_nn_kernel SOURCES test_nn_kernel.cpp LIBS advroad_safeset)

add_executable(bench_kernel bench_kernel.cpp)
target_link_libraries(bench_kernel PRIVATE advroad_safeset)
target_include_directories(bench_kernel PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)

# `advroad kernel` gives the authors' published kernels byte for byte (SPEC section 4).
foreach(file Disc-10.bin Disc-100.bin Disc-1000.bin)
  add_test(NAME kernel.published.${file}
           COMMAND ${CMAKE_COMMAND} -DADVROAD=$<TARGET_FILE:advroad> -DFILE=${file}
                   -DHASHES=${CMAKE_CURRENT_SOURCE_DIR}/data/published-kernels.json
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/published -P ${CMAKE_CURRENT_SOURCE_DIR}/published_kernel.cmake)
endforeach()
