# Benchmarks of the SLAM library; included from bench/CMakeLists.txt. Run with
# build/bin/evoloop_bayes_bench.
if(TARGET evoloop_slam)
  add_executable(evoloop_bayes_bench ${CMAKE_CURRENT_LIST_DIR}/bayes_bench.cc)
  target_link_libraries(evoloop_bayes_bench PRIVATE evoloop_slam benchmark::benchmark
                        evoloop_warnings)
endif()
