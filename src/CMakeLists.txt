# One folder per concept, layered bottom-up: model, road -> safeset -> mpc -> sim -> plot.
# learn/ (libtorch) is the only optional part. ADVROAD_SKIP (a list) leaves layers
# out, for working on the lower ones alone.
set(ADVROAD_SKIP "" CACHE STRING "Layers under src/ and tests/ not to build")
foreach(layer model road safeset mpc sim plot learn)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt" AND NOT layer IN_LIST ADVROAD_SKIP)
    add_subdirectory(${layer})
  endif()
endforeach()
