# A consumer of the installed superz package: its own haptic device in its own loop.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<superz prefix> && cmake --build build
#   build/custom_device <superz>/scenes/spheres.toml
cmake_minimum_required(VERSION 3.25)
project(superz_custom_device LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(superz 0.1 REQUIRED)
add_executable(custom_device main.cpp)
target_link_libraries(custom_device PRIVATE superz::sim)
