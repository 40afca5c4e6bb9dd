superz_add_library(render)
# What only render's own files need (SIMD lanes, opacity maths, tidy, splices, worker pool, the ray
# sample grid): internal/, not part of the public headers.
file(GLOB internal_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cpp)
target_sources(superz_render PRIVATE ${internal_sources})
superz_add_optional_sources(superz_render osmesa ${SUPERZ_WITH_OSMESA})
target_link_libraries(superz_render
  PUBLIC superz::geometry Eigen3::Eigen
  PRIVATE Threads::Threads PNG::PNG OpenEXR::OpenEXR CGAL::CGAL)
if(SUPERZ_WITH_OSMESA)
  target_link_libraries(superz_render PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(superz_render PUBLIC SUPERZ_HAS_OSMESA=1)
endif()
# The kernels over lane layouts (compositing, composing opacities) fuse multiply-adds where the target has them (their x86-64-v3 clone).
# Their 32-byte vectors never cross a non-inlined call, so GCC's note on the AVX calling
# convention (which its diagnostic pragma does not silence) says nothing here.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU")
  set_source_files_properties(internal/lane_composite.cpp internal/lane_opacities.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast;-Wno-psabi")
elseif(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set_source_files_properties(internal/lane_composite.cpp internal/lane_opacities.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=fast)
endif()
