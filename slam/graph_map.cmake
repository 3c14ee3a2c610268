# The pose graph (Ceres) and the map builder (PCL) of evoloop_slam. Included from
# slam/CMakeLists.txt after evoloop_slam is defined. Only map_builder.cc includes PCL headers;
# the imported pcl_* targets bring their include folders.
target_sources(evoloop_slam PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/map_builder.cc
  ${CMAKE_CURRENT_LIST_DIR}/pose_graph.cc)
target_link_libraries(evoloop_slam
  PUBLIC Eigen3::Eigen
  PRIVATE Ceres::ceres pcl_common pcl_filters)
