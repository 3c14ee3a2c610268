# evoloop-ga as a separate process over DDS: against a scripted robot (protocol faults) and
# against the simulated robot in lockstep (a whole run, resume after a kill).
add_executable(ga_coordinator_test coordinator_test.cc)
target_include_directories(ga_coordinator_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(ga_coordinator_test PRIVATE EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ga_coordinator_test PRIVATE evoloop_dds evoloop_ga_report GTest::gtest_main
                      spdlog::spdlog evoloop_warnings)
evoloop_add_dds_test(NAME ga_coordinator COMMAND $<TARGET_FILE:ga_coordinator_test> TIMEOUT 300)

add_executable(ga_run_test ga_run_test.cc)
target_include_directories(ga_run_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(ga_run_test PRIVATE EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ga_run_test PRIVATE evoloop_ga_report GTest::gtest_main spdlog::spdlog
                      nlohmann_json::nlohmann_json
                      evoloop_warnings)
evoloop_add_dds_test(NAME ga_run COMMAND $<TARGET_FILE:ga_run_test> TIMEOUT 600)

add_executable(ga_robot_evaluation_test robot_evaluation_test.cc)
target_include_directories(ga_robot_evaluation_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(ga_robot_evaluation_test PRIVATE
                           EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ga_robot_evaluation_test PRIVATE evoloop_dds GTest::gtest_main
                      evoloop_warnings)
evoloop_add_dds_test(NAME ga_robot_evaluation COMMAND $<TARGET_FILE:ga_robot_evaluation_test>
                     TIMEOUT 300)
