#pragma once
// The mechanical model of the beat on a tagged mesh (heart/beat/beat.h): the fibre frames, the
// cavities, the solid, the base springs and the pericardium, with their static solver.
//
// The mesh's positions are the end-diastolic geometry of the image. The solid's stress-free
// reference is either those positions (the paper's choice: the image taken as unloaded) or
// reference positions of the same cells (heart/beat/unloaded_reference.h), in which case:
//  - the fibres are the mesh's pulled back, f0 = F^-1 f / |F^-1 f| with F the map from the
//    reference to the image per cell, so that at end-diastole they are the mesh's again;
//  - the pericardium keeps its offset from the image's epicardium (the parameter is the gap at
//    end-diastole), along the image's normals;
//  - the base springs pull towards the reference, the rest state of the unloaded heart.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "heart/beat/beat_parameters.h"
#include "heart/mech/mechanics.h"
#include "heart/mech/solid.h"
#include "heart/mesh/cavity.h"
#include "heart/mesh/mesh.h"

namespace heart::beat {

struct ModelOptions {
  bool plain_p1 = false;  // the paper's plain tetrahedra, K/2 (J - 1)^2 per element
  mech::NewtonOptions newton{.cg_tolerance = 1e-6};
  int preload_steps = 8;
};

class BeatModel {
 public:
  // reference: 3 x points of the mesh, or null for the mesh's own positions. InputError for
  // missing tags or arrays, or a reference that inverts a cell.
  BeatModel(const TetMesh& mesh, const SurfaceMesh& surfaces, const BeatParameters& params,
            const ModelOptions& options, const std::string& source,
            const Points* reference = nullptr);
  BeatModel(const BeatModel&) = delete;
  BeatModel& operator=(const BeatModel&) = delete;

  // The static end-diastolic state: the cavities inflated to the atrial pressures at t = 0
  // (P_at0), the muscle relaxed. From `guess` by Newton at the full load when given and it
  // converges, else by the load ramp from the reference. RuntimeError if that fails.
  Points preload(const Points* guess = nullptr);

  int ventricles() const { return static_cast<int>(cavities.size()); }
  const Points& reference() const { return reference_mesh.points; }

  TetMesh reference_mesh;  // the mesh's cells at the reference positions, the solid's mesh
  std::vector<Cavity> cavities;
  std::array<double, 2> preload_pressure{0, 0};  // Pa, per ventricle
  mech::Constraints constraints;
  std::unique_ptr<mech::Solid> solid;
  std::unique_ptr<mech::Mechanics> mechanics;
  std::unique_ptr<mech::StaticSolver> solver;
  int preload_steps = 8;
};

}  // namespace heart::beat
