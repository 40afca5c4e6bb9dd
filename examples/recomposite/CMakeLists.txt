# A consumer of the installed superz package: render a phantom, change one material's
# transparency and re-composite only what changed.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<superz prefix> && cmake --build build
#   build/recomposite OUT_DIR
cmake_minimum_required(VERSION 3.25)
project(superz_recomposite LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(superz 0.1 REQUIRED)
add_executable(recomposite main.cpp)
target_link_libraries(recomposite PRIVATE superz::render)
