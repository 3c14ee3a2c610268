# Tests of the pose graph and the map builder. Included from tests/slam/CMakeLists.txt.
# The map test reads the real Kinect frames in ../shared/data/kinect_rgbd_5 (skipped when absent)
# and reads the saved files back with PCL.
evoloop_add_gtest(slam_pose_graph_test ${CMAKE_CURRENT_LIST_DIR}/pose_graph_test.cc
                  LIBS evoloop_slam)
evoloop_add_gtest(slam_map_builder_test ${CMAKE_CURRENT_LIST_DIR}/map_builder_test.cc
                  LIBS evoloop_slam evoloop_camera pcl_common pcl_io)
