#pragma once
// Writes the bundled synthetic patient series (see beating.h) into a folder:
//   mesh/mesh.vtu, surfaces.vtp    end-diastolic two-chamber mesh (region 1 LV, 2 RV) and its
//                                  tagged surfaces (1 LV endo, 2 RV endo, 3 epi, 4 base)
//   fields/frame_NNN.mha           displacement field per frame (ITK convention, LPS mm,
//                                  oblique grid), frame 0 included (zero)
//   lv/frame_NNN.vtk               LV endocardium per frame as a fitting tool might export it:
//                                  legacy VTK 4.2, two patches with duplicated seam vertices,
//                                  one patch facing the other way
//   rv/frame_NNN.vtp               RV endocardium per frame
//   series.pvd, series/frame_NNN.vtu  the deformed meshes
//   truth.csv                      the analytic (smooth ellipsoid) volumes and flows
#include <filesystem>
#include <string>

namespace heart::phantom {

struct BeatingSampleOptions {
  int frames = 30;
  double period = 0.93;                                         // s
  double field_spacing = 4e-3;                                  // m
  std::string field_extension = ".mha";                         // or .nii.gz
  int circumferential = 36, longitudinal = 18, transmural = 3;  // mesh resolution
  int surface_circumferential = 64, surface_longitudinal = 32;  // exported surfaces
};

void write_beating_sample(const std::filesystem::path& folder, const BeatingSampleOptions& o);

}  // namespace heart::phantom
