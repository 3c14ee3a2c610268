# The DDS transport benchmark: RGB-D frames between two processes with evoloop's participant
# set-up and QoS presets. Included from bench/CMakeLists.txt; run by bench/dds_bench.sh
# (docs/benchmarks.md, "DDS transport").
add_executable(evoloop_dds_bench ${CMAKE_CURRENT_LIST_DIR}/dds_bench.cc
               ${CMAKE_CURRENT_LIST_DIR}/dds_bench_stream.cc
               ${CMAKE_CURRENT_LIST_DIR}/dds_bench_stats.cc)
target_include_directories(evoloop_dds_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(evoloop_dds_bench PRIVATE evoloop_dds CLI11::CLI11 evoloop_warnings)
