# The robot side as separate processes over DDS.
add_executable(robot_base_process_test base_process_test.cc)
target_include_directories(robot_base_process_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(robot_base_process_test PRIVATE EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(robot_base_process_test PRIVATE evoloop_dds GTest::gtest_main evoloop_warnings)
evoloop_add_dds_test(NAME robot_base_process COMMAND $<TARGET_FILE:robot_base_process_test> TIMEOUT 300)

add_executable(robot_sensor_process_test sensor_process_test.cc)
target_include_directories(robot_sensor_process_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(robot_sensor_process_test PRIVATE EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(robot_sensor_process_test PRIVATE evoloop_dds evoloop_sim GTest::gtest_main
                      opencv_core opencv_imgproc opencv_imgcodecs evoloop_warnings)
evoloop_add_dds_test(NAME robot_sensor_process COMMAND $<TARGET_FILE:robot_sensor_process_test> TIMEOUT 600)

add_executable(robot_slam_closed_loop_test slam_closed_loop_test.cc)
target_include_directories(robot_slam_closed_loop_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(robot_slam_closed_loop_test PRIVATE EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(robot_slam_closed_loop_test PRIVATE evoloop_dds GTest::gtest_main
                      nlohmann_json::nlohmann_json evoloop_warnings)
evoloop_add_dds_test(NAME robot_slam_closed_loop COMMAND $<TARGET_FILE:robot_slam_closed_loop_test> TIMEOUT 400)
