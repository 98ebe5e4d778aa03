#pragma once
// The unloaded reference of the beat: the stress-free positions X of the image's mesh such that
// the preload (heart/beat/beat_model.h: the cavities at the atrial pressures P_at0, muscle
// relaxed) brings them back to the image, x(X) = the mesh's positions, so that a beat started
// from X begins at the image's end-diastolic geometry and volumes. By the backward displacement
// method (heart/mech/unloading.h); each iteration is one preload, warm-started from the last.
#include <string>

#include "heart/beat/beat_model.h"
#include "heart/beat/beat_parameters.h"
#include "heart/mech/unloading.h"
#include "heart/mesh/mesh.h"

namespace heart::beat {

struct UnloadedReference {
  Points reference;  // 3 x points, m
  mech::UnloadReport report;
  int ventricles = 1;
  double image_volume[2] = {0, 0};      // m^3: the mesh's cavities
  double reference_volume[2] = {0, 0};  // m^3: the unloaded cavities
  double preload_pressure[2] = {0, 0};  // Pa
  mech::SolverTotals solver;            // the preloads' Newton work
};

// start: the first reference to try (null: the mesh itself), e.g. the unloaded reference of
// nearby parameters. RuntimeError when the iteration does not converge (the message says how
// far it got), InputError for a start that does not fit the mesh.
UnloadedReference unload_reference(const TetMesh& mesh, const SurfaceMesh& surfaces,
                                   const BeatParameters& params, const ModelOptions& model,
                                   const std::string& source, const Points* start,
                                   const mech::UnloadOptions& options);

// The file of an unloaded reference: the mesh's cells and arrays at the reference positions X,
// with the point array displacement_mm from X to the image (a viewer's warp shows the image).
TetMesh unloaded_mesh(const TetMesh& mesh, const Points& reference);
// The reference positions of such a file, read for `mesh`: InputError naming `source` unless
// it has the mesh's points and cells.
Points reference_positions(const TetMesh& file, const TetMesh& mesh, const std::string& source);

// The quantity,value rows of an unloading (heart-unload --summary and heart-simulate's).
std::vector<std::pair<std::string, double>> unload_rows(const UnloadedReference& u);

}  // namespace heart::beat
