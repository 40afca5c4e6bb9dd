# niftilib and Teem as the imported targets superz_nifti and superz_teem, found the same way by
# superz's own build (SuperzDependencies.cmake) and by its installed package (superzConfig.cmake,
# beside which this file is installed). Debian 12's NIFTIConfig.cmake and TeemConfig.cmake name
# files under /usr/lib that the packages do not ship, so the headers and libraries are found
# directly. Needs ZLIB::ZLIB. Sets SUPERZ_HELPERS_MISSING to what was not found (empty: both
# targets exist).
set(SUPERZ_HELPERS_MISSING)
if(NOT TARGET superz_nifti)
  find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
  find_library(NIFTI_NIFTI2_LIBRARY NAMES nifti2)
  find_library(NIFTI_NIFTIIO_LIBRARY NAMES niftiio)
  find_library(NIFTI_ZNZ_LIBRARY NAMES znz)
  if(NIFTI_INCLUDE_DIR AND NIFTI_NIFTI2_LIBRARY AND NIFTI_NIFTIIO_LIBRARY AND NIFTI_ZNZ_LIBRARY)
    add_library(superz_nifti INTERFACE IMPORTED)
    set_target_properties(superz_nifti PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${NIFTI_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES
        "${NIFTI_NIFTI2_LIBRARY};${NIFTI_NIFTIIO_LIBRARY};${NIFTI_ZNZ_LIBRARY};ZLIB::ZLIB;m")
  else()
    list(APPEND SUPERZ_HELPERS_MISSING "niftilib (nifti2_io.h, libnifti2, libniftiio, libznz)")
  endif()
endif()
if(NOT TARGET superz_teem)
  find_path(TEEM_INCLUDE_DIR teem/nrrd.h)
  find_library(TEEM_LIBRARY NAMES teem)
  if(TEEM_INCLUDE_DIR AND TEEM_LIBRARY)
    add_library(superz_teem INTERFACE IMPORTED)
    set_target_properties(superz_teem PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${TEEM_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "${TEEM_LIBRARY}")
  else()
    list(APPEND SUPERZ_HELPERS_MISSING "Teem (teem/nrrd.h, libteem)")
  endif()
endif()
