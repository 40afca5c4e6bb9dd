cmake_minimum_required(VERSION 3.25)
project(superz VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SUPERZ_WITH_OSMESA "Rasterize geometry offscreen with OSMesa" ON)
option(SUPERZ_WITH_VIEWER "Interactive viewer window (GLFW)" ON)
# Tests and benchmarks are the project's own: off when superz is a subproject of another build.
option(SUPERZ_BUILD_BENCHMARKS "Google Benchmark programs in bench/" ${PROJECT_IS_TOP_LEVEL})
option(SUPERZ_BUILD_TESTS "GoogleTest suites in tests/" ${PROJECT_IS_TOP_LEVEL})
option(SUPERZ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SUPERZ_FUZZ "libFuzzer targets in fuzz/ (Clang only; implies SUPERZ_SANITIZE)" OFF)
option(SUPERZ_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(SUPERZ_NATIVE "Optimise for this machine's CPU (-march=native); not portable" OFF)
option(SUPERZ_INSTALL "Install rules and the superz package (find_package(superz))"
       ${PROJECT_IS_TOP_LEVEL})

if(SUPERZ_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SUPERZ_FUZZ needs Clang's libFuzzer, but the C++ compiler is "
          "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}: configure with "
          "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 (fuzz/run.sh does)")
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(SuperzDependencies)
include(SuperzWarnings)

add_subdirectory(superz/base)
add_subdirectory(superz/geometry)
add_subdirectory(superz/render)
add_subdirectory(superz/devices)
add_subdirectory(superz/sim)
add_subdirectory(app)
if(SUPERZ_INSTALL)
  include(SuperzInstall)
endif()

if(SUPERZ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SUPERZ_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SUPERZ_FUZZ)
  add_subdirectory(fuzz)
endif()
