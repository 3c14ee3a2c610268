# Tests of the report part of the GA library: run files, plots, validation statistics.
# Included from tests/ga/CMakeLists.txt.
evoloop_add_gtest(ga_report_test
  ${CMAKE_CURRENT_LIST_DIR}/report_atomic_file_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/report_run_files_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/report_parameter_file_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/report_plots_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/report_validation_test.cc
  LIBS evoloop_ga_report opencv_core opencv_imgcodecs spdlog::spdlog)
