superz_add_library(geometry)
target_link_libraries(superz_geometry
  PUBLIC superz::base Eigen3::Eigen
  PRIVATE OpenMeshCore OpenMeshTools superz_nifti superz_teem ZLIB::ZLIB nlohmann_json::nlohmann_json
          Threads::Threads)
