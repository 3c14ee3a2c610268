# The robot side as separate processes over DDS.
evoloop_add_process_test(NAME robot_base_process SOURCES base_process_test.cc TIMEOUT 300
                         LIBS evoloop_dds)
evoloop_add_process_test(NAME robot_sensor_process SOURCES sensor_process_test.cc TIMEOUT 600
                         LIBS evoloop_dds evoloop_sim opencv_core opencv_imgproc opencv_imgcodecs)
evoloop_add_process_test(NAME robot_slam_closed_loop SOURCES slam_closed_loop_test.cc TIMEOUT 400
                         LIBS evoloop_dds nlohmann_json::nlohmann_json)
