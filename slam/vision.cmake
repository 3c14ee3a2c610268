# The vision half of evoloop_slam: GFTT/ORB features, the incremental vocabulary with its
# descriptor index, and geometric verification. Included from slam/CMakeLists.txt after
# evoloop_slam is defined. OpenCV stays inside the .cc files; the headers use Eigen.
target_sources(evoloop_slam PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/correspondences.cc
  ${CMAKE_CURRENT_LIST_DIR}/descriptor_index.cc
  ${CMAKE_CURRENT_LIST_DIR}/descriptor_index_bounded.cc
  ${CMAKE_CURRENT_LIST_DIR}/features.cc
  ${CMAKE_CURRENT_LIST_DIR}/pnp_ransac.cc
  ${CMAKE_CURRENT_LIST_DIR}/verification.cc
  ${CMAKE_CURRENT_LIST_DIR}/vocabulary.cc)
target_include_directories(evoloop_slam SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(evoloop_slam
  PUBLIC Eigen3::Eigen
  PRIVATE opencv_core opencv_imgproc opencv_features2d opencv_calib3d opencv_flann)
