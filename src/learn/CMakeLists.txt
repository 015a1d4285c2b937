# NNDK training (SPEC section 6): the only code that links libtorch. Optional: without
# libtorch the rest of the project builds and `advroad train` is left out.
find_package(Torch QUIET)
if(NOT Torch_FOUND AND NOT TORCH_FOUND)
  message(STATUS "advroad: libtorch not found (find_package(Torch) failed; Debian: apt-get install libtorch-dev): "
                 "skipping src/learn, advroad train and tests/learn")
  return()
endif()
message(STATUS "advroad: libtorch found (${TORCH_LIBRARY}): building advroad_learn")

# The imported targets are local to this folder; the CLI and tests/learn link them too.
foreach(t c10 torch_cpu torch_cpu_library torch torch_library)
  if(TARGET ${t})
    set_target_properties(${t} PROPERTIES IMPORTED_GLOBAL TRUE)
  endif()
endforeach()

add_library(advroad_learn nn_config.cpp kernel_set.cpp torch_mlp.cpp train.cpp ablation.cpp)
target_link_libraries(advroad_learn PUBLIC advroad_safeset ${TORCH_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
