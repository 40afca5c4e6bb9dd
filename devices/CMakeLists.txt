superz_add_library(devices)
target_link_libraries(superz_devices PUBLIC superz::geometry Eigen3::Eigen PRIVATE Threads::Threads)

# Regenerates scenes/trajectories/*.csv from their .waypoints scripts (until `superz record`).
add_executable(superz_record_trajectories record_trajectories_main.cpp)
target_link_libraries(superz_record_trajectories PRIVATE superz::devices superz_warnings)
