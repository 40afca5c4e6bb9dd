superz_add_library(sim)
# toml++ is public: sim/toml_reader.h shows its types.
target_link_libraries(superz_sim
  PUBLIC superz::render superz::devices superz::geometry tomlplusplus::tomlplusplus
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
