add_library(advroad_sim
  plant.cpp
  closed_loop.cpp
  run_outcome.cpp
  metrics.cpp
  metric_schema.cpp
  step_record.cpp
  random_road.cpp
  scripted_leader.cpp
  random_leader.cpp
  stress.cpp
  falsify_case.cpp
  falsify_space.cpp
  falsify_search.cpp
)
target_link_libraries(advroad_sim PUBLIC advroad_model advroad_road advroad_mpc nlohmann_json::nlohmann_json PRIVATE fmt::fmt PkgConfig::NLOPT)
