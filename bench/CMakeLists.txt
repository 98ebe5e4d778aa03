# Benchmark programs (run by the scripts beside them; not tests).
add_executable(eikonal_convergence eikonal_convergence.cpp)
target_link_libraries(eikonal_convergence PRIVATE heart)
add_executable(factor_fill factor_fill.cpp)
target_link_libraries(factor_fill PRIVATE heart)
