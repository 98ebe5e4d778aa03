#pragma once
// heart-mesh's job: a labelled image of the ventricles to a tagged tetrahedral mesh of the
// myocardium, with its rings and a quality report.
#include <optional>
#include <string>
#include <vector>

#include "heart/io/csv.h"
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
  std::vector<ValveLandmark> landmarks;
};

struct HeartMesh {
  LabelledMesh labelled;
  HeartSurfaces surfaces;
  PreprocessReport preprocess;
  MeshQuality quality;
  MeshingCriteria criteria;  // as used
  int meshing_runs = 1;
  double label_lv = 0, label_rv = 0, mesh_lv = 0, mesh_rv = 0;  // cavity volumes, m^3
  Thickness lv_wall, rv_wall;
};

HeartMesh mesh_heart(Image image, const HeartMeshOptions& options, const std::string& source);

// quantity,value rows (units in the names) and a summary on stderr.
io::Table quality_table(const HeartMesh& m);
void log_quality(const HeartMesh& m);

}  // namespace heart
