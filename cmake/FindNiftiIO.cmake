# Finds nifticlib (libnifti2, which reads NIfTI-1 and -2, + libznz). Debian 12's NIFTIConfig.cmake points at /usr/lib
# instead of the multiarch folder and fails, hence this module. Defines NIFTI::niftiio.
include(FindPackageHandleStandardArgs)
find_path(NIFTIIO_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
find_library(NIFTIIO_LIBRARY nifti2)
find_library(NIFTIIO_ZNZ_LIBRARY znz)
find_package(ZLIB REQUIRED)
find_package_handle_standard_args(NiftiIO REQUIRED_VARS NIFTIIO_LIBRARY NIFTIIO_ZNZ_LIBRARY
                                  NIFTIIO_INCLUDE_DIR)
if(NiftiIO_FOUND AND NOT TARGET NIFTI::niftiio)
  add_library(NIFTI::niftiio UNKNOWN IMPORTED)
  set_target_properties(NIFTI::niftiio PROPERTIES
    IMPORTED_LOCATION "${NIFTIIO_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${NIFTIIO_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${NIFTIIO_ZNZ_LIBRARY};ZLIB::ZLIB;m")
endif()
mark_as_advanced(NIFTIIO_INCLUDE_DIR NIFTIIO_LIBRARY NIFTIIO_ZNZ_LIBRARY)
