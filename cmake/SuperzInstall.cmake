# `cmake --install`: the libraries' public headers under include/superz/<folder>/ (never an
# internal/ folder), the static libraries, the superz program, and the package
# lib/cmake/superz/superzConfig.cmake with the exported targets superz::base, superz::geometry,
# superz::render, superz::devices and superz::sim (DESIGN.md §13).
include(CMakePackageConfigHelpers)

set(SUPERZ_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/superz)
set(superz_libraries superz_base superz_geometry superz_render superz_devices superz_sim)

install(TARGETS ${superz_libraries} EXPORT superzTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS superz RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(folder base geometry render devices sim)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/superz/${folder}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/superz/${folder}
          FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
endforeach()

install(EXPORT superzTargets NAMESPACE superz:: DESTINATION ${SUPERZ_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/superzConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/superzConfig.cmake
                              INSTALL_DESTINATION ${SUPERZ_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the interface, so a consumer asking for 0.1 gets 0.1.z only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/superzConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/superzConfig.cmake
              ${PROJECT_BINARY_DIR}/superzConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/superzHelperTargets.cmake
        DESTINATION ${SUPERZ_INSTALL_CMAKEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/superz)
