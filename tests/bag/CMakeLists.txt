# The bag tool: the format library on its own (no DDS), then evoloop-bag against real DDS peers.
evoloop_add_gtest(bag_format_test names_test.cc cdr_test.cc roundtrip_test.cc ros2_bags_test.cc
                  errors_test.cc LIBS evoloop_bag SQLite::SQLite3
                  spdlog::spdlog)

# evoloop-bag as a process: info and play of the real ROS 2 talker bag into a Fast DDS
# subscriber, a killed recording, a simulated run recorded and replayed twice in lockstep, and
# one-line errors for bad bags.
add_executable(bag_talker_play_test talker_play_test.cc)
target_include_directories(bag_talker_play_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bag_talker_play_test PRIVATE EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bag_talker_play_test PRIVATE evoloop_bag_dds evoloop_bag spdlog::spdlog
                      GTest::gtest_main evoloop_warnings)
evoloop_add_dds_test(NAME bag_talker_play COMMAND $<TARGET_FILE:bag_talker_play_test> TIMEOUT 180)

add_executable(bag_sim_record_replay_test sim_record_replay_test.cc)
target_include_directories(bag_sim_record_replay_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bag_sim_record_replay_test
                           PRIVATE EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bag_sim_record_replay_test PRIVATE evoloop_bag_dds evoloop_bag
                      spdlog::spdlog GTest::gtest_main evoloop_warnings)
evoloop_add_dds_test(NAME bag_sim_record_replay COMMAND $<TARGET_FILE:bag_sim_record_replay_test>
                     TIMEOUT 400)

evoloop_add_dds_test(NAME bag_cli_errors
                     COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bag_cli_errors.sh
                             ${PROJECT_SOURCE_DIR}/../shared/data)
