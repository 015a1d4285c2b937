# Road layer: reference path with C2 curvature, speed limit, lane widths, and the
# Frenet geometry (pose, to_global, project) consistent with that curvature.
add_library(advroad_road
  centreline_spline.cpp
  curvature_spline.cpp
  path_point.cpp
  area_room.cpp
  band_smoother.cpp
  polyline_samples.cpp
  road_pieces.cpp
  road.cpp)
target_link_libraries(advroad_road PUBLIC advroad_model)
