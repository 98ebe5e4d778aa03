#pragma once
// heart-mesh's job: a labelled image of the ventricles to a tagged tetrahedral mesh of the
// myocardium, with its rings and a quality report.
#include <optional>
#include <string>
#include <vector>

#include "heart/io/csv.h"
#include "heart/mesh/chord_correction.h"
#include "heart/mesh/heart_surfaces.h"
#include "heart/mesh/image_mesher.h"
#include "heart/mesh/label_preprocess.h"
#include "heart/mesh/mesh_quality.h"

namespace heart {

struct HeartMeshOptions {
  HeartLabels labels;
  MeshingCriteria criteria;
  std::optional<int> target_cells;  // sizes chosen to land within 25% of it
  std::optional<double> resample;   // m
  bool align_slices = true;
  double rv_wall = 0;  // m; > 0: synthesise an RV free wall this thick         // of a stack
                       // (anisotropic voxels), before its resampling
  std::vector<ValveLandmark> landmarks;
  bool correct_chords = true;  // boundary nodes moved off the facets' chords
};

struct HeartMesh {
  Image meshed_labels;  // after resampling and clean-up
  LabelledMesh labelled;
  HeartSurfaces surfaces;
  PreprocessReport preprocess;
  MeshQuality quality;
  MeshingCriteria criteria;  // as used
  int meshing_runs = 1;
  int wall_repairs = 0;  // meshed again finer around perforations
  ChordCorrection chords;
  bool thin_wall_floor = false;  // the target was below what the thin walls need
  double label_lv = 0, label_rv = 0, mesh_lv = 0, mesh_rv = 0;  // cavity volumes, m^3
  double slice_shift_max = 0;  // m, the largest correction of a stack's slices
  double voxel_volume = 0;     // of the image meshed, m^3
  Thickness lv_wall, rv_wall;
  int layers_lv_wall = 0, layers_septum = 0, layers_rv_wall = 0;  // cells through, fewest
};

HeartMesh mesh_heart(Image image, const HeartMeshOptions& options, const std::string& source);

// quantity,value rows (units in the names) and a summary on stderr.
io::Table quality_table(const HeartMesh& m);
void log_quality(const HeartMesh& m);

}  // namespace heart
