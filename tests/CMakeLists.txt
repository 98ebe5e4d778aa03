include(GoogleTest)

add_library(heart_test_support STATIC support/test_support.cpp)
target_include_directories(heart_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Only heart_io: the io tests build without the rest (the sanitizer build in CI, label "io").
target_link_libraries(heart_test_support PUBLIC heart_io GTest::gtest GTest::gtest_main)
target_compile_definitions(heart_test_support PUBLIC
  HEART_TOOLS_DIR="$<TARGET_FILE_DIR:heart-volumes>"
  HEART_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One test program per concern, mirroring lib/heart/.
function(heart_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE heart_test_support heart)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

heart_test(test_core core/test_units.cpp)
heart_test(test_cli cli/test_output_files.cpp)
add_executable(test_io io/test_csv.cpp io/test_parameters.cpp io/test_vtk_files.cpp
               io/test_image_files.cpp io/test_hostile_input.cpp io/test_gmsh_files.cpp)
target_link_libraries(test_io PRIVATE heart_test_support)
gtest_discover_tests(test_io DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS io)
add_subdirectory(fuzz)
heart_test(test_image image/test_displacement_field.cpp image/test_distance_transform.cpp)
heart_test(test_mesh mesh/test_cavity.cpp mesh/test_surface_repair.cpp mesh/test_ellipsoid_shell.cpp
           mesh/test_tet_mesh_ops.cpp mesh/test_chord_correction.cpp)
heart_test(test_observe observe/test_curve.cpp observe/test_observations.cpp)
heart_test(test_linalg linalg/test_sparse_cholesky.cpp linalg/test_supernodal_ldl.cpp)
heart_test(test_phantom phantom/test_phantom.cpp)
heart_test(test_beat beat/test_beat.cpp beat/test_time_scheme.cpp)
heart_test(test_calibrate calibrate/test_unscented.cpp calibrate/test_design.cpp
           calibrate/test_observation_vector.cpp)
heart_test(test_circulation circulation/test_circulation.cpp)
heart_test(test_ep ep/test_eikonal.cpp)
heart_test(test_fibres fibres/test_fibres.cpp)
add_dependencies(test_fibres heart-phantom heart-mesh)
heart_test(test_tools tools/test_heart_volumes.cpp tools/test_heart_observe.cpp
           tools/test_heart_mesh.cpp tools/test_heart_activate.cpp tools/test_heart_simulate.cpp
           tools/test_heart_ut.cpp tools/test_pipeline.cpp)
add_dependencies(test_tools heart-volumes heart-observe heart-phantom heart-mesh heart-activate
                 heart-simulate heart-unload heart-fibres heart-ut heart-sweep heart-report)
heart_test(test_mech mech/test_material.cpp mech/test_solid.cpp mech/test_static_problem.cpp
           mech/test_dynamic_problem.cpp
           mech/test_block_matrix.cpp
           mech/test_dynamics.cpp mech/test_bcs.cpp mech/test_unloading.cpp)
