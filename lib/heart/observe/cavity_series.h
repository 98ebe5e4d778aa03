#pragma once
// Cavity volumes over a series of frames: from deformed endocardial surfaces (one file per
// frame, one topology), or from the end-diastolic mesh's tagged surfaces moved frame by frame.
#include <filesystem>
#include <string>
#include <vector>

#include "heart/mesh/surface_repair.h"

namespace heart {

struct SurfaceSeriesVolumes {
  std::vector<double> volume;  // m^3 per frame
  SurfaceReport report;        // of frame 0, whose repair (welds, orientation) all frames share
};

// Every file must have frame 0's points and triangles (positions may differ): InputError
// naming the file otherwise.
SurfaceSeriesVolumes surface_series_volumes(const std::vector<std::filesystem::path>& files,
                                            double weld_tolerance);

struct NamedCavity {
  std::string name;  // LV, RV
  Cavity cavity;     // indices into the volume mesh's points
  SurfaceReport report;
};

// The LV (tag 1) and RV (tag 2) endocardial cavities of a surfaces.vtp (cell tag, point
// mesh_point_id), for a mesh of n_mesh_points points. Ventricles without triangles are left
// out; InputError when neither is present.
std::vector<NamedCavity> mesh_cavities(const SurfaceMesh& surfaces, const std::string& source,
                                       Eigen::Index n_mesh_points);

}  // namespace heart
