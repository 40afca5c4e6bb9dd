superz_add_library(sim)
superz_add_optional_sources(superz_sim glfw ${SUPERZ_WITH_VIEWER})
target_link_libraries(superz_sim
  PUBLIC superz::render superz::devices superz::geometry
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads)
if(SUPERZ_WITH_VIEWER)
  target_link_libraries(superz_sim PRIVATE glfw)
  target_compile_definitions(superz_sim PUBLIC SUPERZ_HAS_VIEWER=1)
endif()

add_executable(superz main.cpp)
target_link_libraries(superz PRIVATE superz::sim superz_warnings)
set_target_properties(superz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
