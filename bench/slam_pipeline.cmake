# The SLAM's per-frame cost against WM size (250..2000 nodes) on simulated RGB-D frames.
# Included from bench/CMakeLists.txt. Run: taskset -c 0 build/bin/evoloop_slam_pipeline_bench
# [--quick]; docs/benchmarks.md.
if(TARGET evoloop_slam AND TARGET evoloop_sim)
  add_executable(evoloop_slam_pipeline_bench ${CMAKE_CURRENT_LIST_DIR}/slam_pipeline_bench.cc)
  target_link_libraries(evoloop_slam_pipeline_bench
    PRIVATE evoloop_slam evoloop_sim benchmark::benchmark evoloop_warnings)
  target_include_directories(evoloop_slam_pipeline_bench PRIVATE ${PROJECT_SOURCE_DIR})
endif()
