# Tests of the GA library: decoding, operators' statistics, reproducibility, run files, plots.
include(${CMAKE_CURRENT_SOURCE_DIR}/engine_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/report_tests.cmake)
