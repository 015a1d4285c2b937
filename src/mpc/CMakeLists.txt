add_library(advroad_mpc
  mpc_config.cpp
  nlp.cpp
  nlp_screening.cpp
  stage_pieces.cpp
  path_limit_piece.cpp
  terminal_pieces.cpp
  terminal_set.cpp
  terminal_basic.cpp
  terminal_zdd.cpp
  terminal_nndk.cpp
  terminal_envelope.cpp
  braking_envelope.cpp
  warm_start.cpp
  solve_attempts.cpp
  fallback_policy.cpp
  candidate_check.cpp
  ipopt_session.cpp
  controller.cpp
  adaptive_kmax.cpp
  lookahead.cpp
  admissible.cpp
  nndk_terminal.cpp
  sparse_ldlt.cpp
  ipopt_interposition.cpp
)
target_link_libraries(advroad_mpc PUBLIC advroad_safeset PkgConfig::IPOPT)
target_link_libraries(advroad_mpc PRIVATE ${CMAKE_DL_LIBS})
