configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/heart/version.h)

# The readers and writers of every file a user hands in, with what they need (units, the mesh
# value types): a library of their own so that the fuzz harnesses and the sanitizer build in
# CI compile them alone (tests/fuzz, scripts/test.sh --sanitize io).
add_library(heart_io STATIC
  core/units.cpp
  io/csv.cpp
  io/files.cpp
  io/gmsh_files.cpp
  io/image_files.cpp
  io/input_limits.cpp
  io/legacy_vtk.cpp
  io/parameters.cpp
  io/vtk_files.cpp
  io/vtk_xml.cpp
  io/yaml_files.cpp
  mesh/mesh.cpp
)
target_include_directories(heart_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>)
target_link_libraries(heart_io PUBLIC Eigen3::Eigen ${VTK_LIBRARIES} NIFTI::niftiio ZLIB::ZLIB
                      EXPAT::EXPAT
                      yaml-cpp spdlog::spdlog fmt::fmt)
vtk_module_autoinit(TARGETS heart_io MODULES ${VTK_LIBRARIES})

add_library(heart STATIC
  beat/beat.cpp
  beat/beat_model.cpp
  beat/beat_parameters.cpp
  beat/unloaded_reference.cpp
  calibrate/calibration.cpp
  calibrate/collect.cpp
  calibrate/design.cpp
  calibrate/observation_vector.cpp
  calibrate/optimiser.cpp
  calibrate/parameter_space.cpp
  calibrate/run_results.cpp
  calibrate/sensitivity.cpp
  calibrate/unscented.cpp
  cli/output_files.cpp
  cli/progress.cpp
  cli/tool.cpp
  core/parallel.cpp
  circulation/ventricle_flow.cpp
  circulation/windkessel.cpp
  ep/activation.cpp
  ep/eikonal.cpp
  fibres/laplace.cpp
  fibres/rule_based.cpp
  image/displacement_field.cpp
  image/distance_transform.cpp
  linalg/blas.cpp
  linalg/half_precision.cpp
  linalg/sparse_cholesky.cpp
  linalg/supernodal_ldl.cpp
  mech/bcs.cpp
  mech/bestel_waveform.cpp
  mech/dynamic_problem.cpp
  mech/block_matrix.cpp
  mech/material.cpp
  mech/solid.cpp
  mech/quadratic_solid.cpp
  mech/static_problem.cpp
  mech/mechanics.cpp
  mech/unloading.cpp
  mesh/cavity.cpp
  mesh/chord_correction.cpp
  mesh/quadratic_mesh.cpp
  mesh/heart_mesher.cpp
  mesh/heart_surfaces.cpp
  mesh/label_preprocess.cpp
  mesh/mesh_quality.cpp
  mesh/surface_repair.cpp
  mesh/tet_mesh_ops.cpp
  observe/cavity_series.cpp
  observe/curve.cpp
  observe/observations.cpp
  observe/volume_table.cpp
  phantom/beating.cpp
  phantom/beating_sample.cpp
  phantom/benchmarks.cpp
  phantom/biventricular.cpp
  phantom/ellipsoid.cpp
  report/document.cpp
  report/gnuplot.cpp
  report/patient_report.cpp
  report/sweep_figures.cpp
)
# CGAL in its own small library: its headers are slow to compile and want -frounding-math.
add_library(heart_cgal STATIC mesh/image_mesher.cpp)
target_include_directories(heart_cgal PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>)
# It calls back into heart (mesh and image operations): a cycle of static libraries, which
# CMake links by repeating them.
target_link_libraries(heart_cgal PUBLIC CGAL::CGAL CGAL::CGAL_ImageIO Eigen3::Eigen fmt::fmt
                      ${VTK_LIBRARIES} heart)

target_include_directories(heart PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_link_libraries(heart PUBLIC
  heart_io heart_cgal Eigen3::Eigen SuiteSparse::CHOLMOD SuiteSparse::UMFPACK
  ${VTK_LIBRARIES} NIFTI::niftiio ZLIB::ZLIB
  yaml-cpp CLI11::CLI11 spdlog::spdlog fmt::fmt Threads::Threads NLopt::nlopt)
vtk_module_autoinit(TARGETS heart MODULES ${VTK_LIBRARIES})
