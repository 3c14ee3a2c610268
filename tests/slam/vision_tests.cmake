# Tests of the vision half of evoloop_slam on real images in ../shared/data (tum_fr1_desk_pair,
# rtabmap_samples; skipped when absent). Included from tests/slam/CMakeLists.txt.
foreach(name features vocabulary verification)
  evoloop_add_gtest(slam_${name}_test ${CMAKE_CURRENT_LIST_DIR}/${name}_test.cc
                    LIBS evoloop_slam evoloop_camera)
endforeach()
