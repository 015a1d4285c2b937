# One folder per concept, layered bottom-up: model, road -> safeset -> mpc -> sim -> plot.
# learn/ (libtorch) is the only optional part.
foreach(layer model road safeset mpc sim plot learn)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt")
    add_subdirectory(${layer})
  endif()
endforeach()
