superz_add_library(sim)
target_link_libraries(superz_sim
  PUBLIC superz::render superz::devices superz::geometry
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads)
