# Benchmark programs (run by the scripts beside them; not tests).
add_executable(eikonal_convergence eikonal_convergence.cpp)
target_link_libraries(eikonal_convergence PRIVATE heart)
add_executable(factor_fill factor_fill.cpp)
target_link_libraries(factor_fill PRIVATE heart)
# Optional: MUMPS (Debian's libmumps-seq-dev), for factor_fill --time's comparison of a
# symmetric indefinite multifrontal LDL' on the mixed element's saddle-point matrix. Not a
# dependency of heartcal.
find_path(MUMPS_INCLUDE_DIR dmumps_c.h)
find_path(MUMPS_SEQ_INCLUDE_DIR mpi.h PATH_SUFFIXES mumps_seq NO_DEFAULT_PATH PATHS /usr/include)
find_library(DMUMPS_SEQ_LIBRARY dmumps_seq)
find_library(MUMPS_COMMON_SEQ_LIBRARY mumps_common_seq)
find_library(MPISEQ_SEQ_LIBRARY mpiseq_seq)
find_library(PORD_SEQ_LIBRARY pord_seq)
if(MUMPS_INCLUDE_DIR AND MUMPS_SEQ_INCLUDE_DIR AND DMUMPS_SEQ_LIBRARY AND MUMPS_COMMON_SEQ_LIBRARY
   AND MPISEQ_SEQ_LIBRARY AND PORD_SEQ_LIBRARY)
  target_compile_definitions(factor_fill PRIVATE HEART_HAVE_MUMPS)
  target_include_directories(factor_fill SYSTEM PRIVATE ${MUMPS_INCLUDE_DIR} ${MUMPS_SEQ_INCLUDE_DIR})
  target_link_libraries(factor_fill PRIVATE ${DMUMPS_SEQ_LIBRARY} ${MUMPS_COMMON_SEQ_LIBRARY}
                                            ${MPISEQ_SEQ_LIBRARY} ${PORD_SEQ_LIBRARY})
endif()
add_executable(assembly assembly.cpp)
target_link_libraries(assembly PRIVATE heart)
