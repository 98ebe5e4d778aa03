# Finds CHOLMOD from SuiteSparse 5.x, which ships no CMake config.
# Defines the imported targets SuiteSparse::CHOLMOD and SuiteSparse::UMFPACK (with AMD, COLAMD, CAMD,
# CCOLAMD, SuiteSparse_config and the system BLAS/LAPACK behind it).
include(FindPackageHandleStandardArgs)

find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(UMFPACK_LIBRARY umfpack)
foreach(part amd colamd camd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${part}_LIBRARY ${part})
  list(APPEND _cholmod_deps ${SUITESPARSE_${part}_LIBRARY})
  list(APPEND _cholmod_vars SUITESPARSE_${part}_LIBRARY)
endforeach()
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)

find_package_handle_standard_args(CHOLMOD REQUIRED_VARS CHOLMOD_LIBRARY UMFPACK_LIBRARY CHOLMOD_INCLUDE_DIR ${_cholmod_vars})

if(CHOLMOD_FOUND AND NOT TARGET SuiteSparse::CHOLMOD)
  add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_cholmod_deps};${LAPACK_LIBRARIES};${BLAS_LIBRARIES}")
  # UMFPACK (sparse LU) sits on CHOLMOD and the same ordering libraries.
  add_library(SuiteSparse::UMFPACK UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::UMFPACK PROPERTIES
    IMPORTED_LOCATION "${UMFPACK_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "SuiteSparse::CHOLMOD")
endif()
mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY UMFPACK_LIBRARY ${_cholmod_vars})
