# The superz program and what only it needs: the command line, its commands, the viewer, the
# report, its plots and the frame benchmark. The command line is CLI11's (header-only): the
# program's dependency alone, never the installed libraries'.
find_package(CLI11 2.1 CONFIG REQUIRED)
superz_add_library(app)
superz_add_optional_sources(superz_app glfw ${SUPERZ_WITH_VIEWER})
target_link_libraries(superz_app
  PUBLIC superz::sim
  PRIVATE CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads
          PkgConfig::CAIRO PkgConfig::PLPLOT GIF::GIF)
# --version: the release and the build type ("unnamed" when CMAKE_BUILD_TYPE is not set).
set(superz_build_type "${CMAKE_BUILD_TYPE}")
if(NOT superz_build_type)
  set(superz_build_type "unnamed")
endif()
target_compile_definitions(superz_app PRIVATE SUPERZ_VERSION="${PROJECT_VERSION}"
                                              SUPERZ_BUILD_TYPE="${superz_build_type}")
if(SUPERZ_WITH_VIEWER)
  target_link_libraries(superz_app PRIVATE glfw)
  target_compile_definitions(superz_app PUBLIC SUPERZ_HAS_VIEWER=1)
endif()

add_executable(superz main.cpp)
target_link_libraries(superz PRIVATE superz::app superz_warnings)
set_target_properties(superz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
