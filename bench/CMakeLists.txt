# Benchmarks (Google Benchmark); executables in build/bin, e.g. evoloop_sim_render_bench.
if(TARGET evoloop_sim)
  add_executable(evoloop_sim_render_bench sim_render_bench.cc)
  target_link_libraries(evoloop_sim_render_bench
    PRIVATE evoloop_sim benchmark::benchmark evoloop_warnings)
endif()

# Other libraries bring their benchmarks as fragments bench/<name>.cmake, included here.
file(GLOB fragments CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT fragments)
foreach(fragment IN LISTS fragments)
  include(${fragment})
endforeach()
