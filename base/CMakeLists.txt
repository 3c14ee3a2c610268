# The base controller library: kinematics, episodes, limits and watchdogs. No DDS inside.
add_library(evoloop_base STATIC base_controller.cc episode.cc sim_backend.cc)
target_include_directories(evoloop_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evoloop_base PRIVATE evoloop_warnings)
