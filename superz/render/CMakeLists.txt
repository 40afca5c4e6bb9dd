superz_add_library(render)
superz_add_optional_sources(superz_render osmesa ${SUPERZ_WITH_OSMESA})
target_link_libraries(superz_render
  PUBLIC superz::geometry Eigen3::Eigen
  PRIVATE Threads::Threads PNG::PNG OpenEXR::OpenEXR OpenEXR::OpenEXRCore CGAL::CGAL)
if(SUPERZ_WITH_OSMESA)
  target_link_libraries(superz_render PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(superz_render PUBLIC SUPERZ_HAS_OSMESA=1)
endif()
# The kernels over lane layouts (compositing, composing opacities) fuse multiply-adds where the
# target has them (their x86-64-v3 clone). Their 32-byte vectors never cross a non-inlined call, so
# the compilers' note on the AVX calling convention (-Wpsabi, which GCC's diagnostic pragma does not
# silence; Clang from 14 has it too) says nothing here.
set_source_files_properties(internal/lane_composite.cpp
                            internal/lane_opacities.cpp PROPERTIES
                            COMPILE_OPTIONS "-ffp-contract=fast;-Wno-psabi")
