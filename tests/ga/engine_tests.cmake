# Tests of the GA engine: decoding against hand-computed values, operators' statistics over
# fixed seeds, the engine's reproducibility and resumption, and config parsing.
evoloop_add_gtest(ga_engine_test
  ${CMAKE_CURRENT_LIST_DIR}/genome_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/operators_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/engine_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/config_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/fitness_test.cc
  LIBS evoloop_ga)
