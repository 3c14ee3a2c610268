# The genetic algorithm library: the paper's binary GA with an ask/tell engine, and the files
# and plots a run writes. No DDS inside.
include(${CMAKE_CURRENT_SOURCE_DIR}/engine.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/report.cmake)
