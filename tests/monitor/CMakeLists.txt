# evoloop-monitor: its lines and per-robot state without DDS, bad input, Fast DDS writers of all
# four topics against it, and a live simulated robot.
# As evoloop_add_gtest, with the cases named monitor_format.* so that `ctest -R monitor` runs them.
add_executable(monitor_format_test format_test.cc)
target_include_directories(monitor_format_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(monitor_format_test PRIVATE evoloop_monitor_format GTest::gtest_main
                      evoloop_warnings)
gtest_discover_tests(monitor_format_test TEST_PREFIX monitor_format. DISCOVERY_TIMEOUT 30)

evoloop_add_dds_test(NAME monitor_cli_errors COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/monitor_cli_errors.sh
                     TIMEOUT 120)

add_executable(monitor_topics_test topics_test.cc)
target_include_directories(monitor_topics_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(monitor_topics_test PRIVATE EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(monitor_topics_test PRIVATE evoloop_dds GTest::gtest_main evoloop_warnings)
evoloop_add_dds_test(NAME monitor_topics COMMAND $<TARGET_FILE:monitor_topics_test> TIMEOUT 180)

evoloop_add_dds_test(NAME monitor_live COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/monitor_live.sh
                     TIMEOUT 300)
