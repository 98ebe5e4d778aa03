configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/heart/version.h)

add_library(heart STATIC
  cli/output_files.cpp
  cli/progress.cpp
  cli/tool.cpp
  core/units.cpp
  image/displacement_field.cpp
  io/csv.cpp
  io/files.cpp
  io/image_files.cpp
  io/parameters.cpp
  io/vtk_files.cpp
  linalg/sparse_cholesky.cpp
  mesh/cavity.cpp
  mesh/mesh.cpp
  mesh/surface_repair.cpp
  mesh/tet_mesh_ops.cpp
  observe/cavity_series.cpp
  observe/curve.cpp
  observe/observations.cpp
  observe/volume_table.cpp
  phantom/beating.cpp
  phantom/beating_sample.cpp
  phantom/ellipsoid.cpp
)
target_include_directories(heart PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_link_libraries(heart PUBLIC
  Eigen3::Eigen SuiteSparse::CHOLMOD
  ${VTK_LIBRARIES} NIFTI::niftiio ZLIB::ZLIB
  yaml-cpp CLI11::CLI11 spdlog::spdlog fmt::fmt)
vtk_module_autoinit(TARGETS heart MODULES ${VTK_LIBRARIES})
