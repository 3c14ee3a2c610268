# The simulator: geometry and depth, determinism, realism (views, presets, blur), world files
# and texture folders. Assertions are on images and numbers, never on timing.
evoloop_add_gtest(sim_world_file_test world_file_test.cc LIBS evoloop_sim)
evoloop_add_gtest(sim_render_test render_test.cc LIBS evoloop_sim)
evoloop_add_gtest(sim_realism_test realism_test.cc
                  LIBS evoloop_sim opencv_core opencv_imgproc opencv_features2d)
evoloop_add_gtest(sim_texture_folder_test texture_folder_test.cc
                  LIBS evoloop_sim opencv_core opencv_imgproc opencv_imgcodecs)
