superz_add_library(devices)
target_link_libraries(superz_devices PUBLIC superz::base Eigen3::Eigen PRIVATE Threads::Threads)

