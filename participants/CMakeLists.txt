# The DDS layer shared by every Fast DDS participant.
add_library(evoloop_dds STATIC
  common/cli.cc
  common/options.cc
  common/participant.cc
  common/qos.cc
  common/shutdown.cc)
target_include_directories(evoloop_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(evoloop_dds
  PUBLIC evoloop_msgs_fastdds fastrtps fastcdr spdlog::spdlog Threads::Threads
  PRIVATE CLI11::CLI11 evoloop_warnings)

# The same, in C, for the Cyclone DDS participants.
add_library(evoloop_cyclone STATIC common_cyclone/cyclone_util.c)
target_include_directories(evoloop_cyclone PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(evoloop_cyclone PUBLIC evoloop_msgs_cyclone CycloneDDS::ddsc)

add_library(evoloop_linkcheck_pattern STATIC linkcheck/pattern.c)
target_include_directories(evoloop_linkcheck_pattern PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(evoloop-linkcheck linkcheck/main.cc)
target_link_libraries(evoloop-linkcheck PRIVATE evoloop_dds evoloop_linkcheck_pattern CLI11::CLI11
                      evoloop_warnings)

add_executable(evoloop-linkcheck-cyclone linkcheck_cyclone/main.c)
target_link_libraries(evoloop-linkcheck-cyclone PRIVATE evoloop_cyclone evoloop_linkcheck_pattern)
target_compile_options(evoloop-linkcheck-cyclone PRIVATE -Wall -Wextra)
