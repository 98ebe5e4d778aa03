#pragma once
// A static mechanics problem described as data (YAML), as the verification problems are:
// material, volume treatment, fixed surfaces, pressure and active-tension load stages, and the
// probe points to report. heart-simulate --static runs it.
//
//   material: {law: guccione, C: 10 kPa, bf: 1, bt: 1, bfs: 1}   # or mooney_rivlin: c1, c2
//   volume: {treatment: nodal, K: 10 MPa, element_fraction: 0, pressure: mixed}
//                                              # nodal (Bonet-Burton) or element (plain P1);
//                                              # the tangent's pressure: mixed (Newton on
//                                              # x and p) or displacement (U'(J) at x)
//   element: linear                            # or quadratic: 10-node cells on the mesh's
//                                              # edges, one mean dilatation per cell (P2-P0;
//                                              # treatment: element)
//   fibres: cells                              # or points: the cell array fibre_points,
//                                              # the fibre at each point of the quadratic
//                                              # element's rule (element: quadratic)
//   fixed: [4]                                 # surface tags held in all directions
//   fixed_components: [{tag: 2, components: [z]}]  # or in some directions only
//   springs: [{tag: 3, stiffness: 1 kPa/mm}]   # springs to rest, per unit area of the tag
//   cavity: 1                                  # tag of the cavity surface (closed at rings)
//   face: 2                                    # tag of an open face under follower pressure
//   stages:                                    # each ramps linearly from the previous values
//     - {steps: 40, cavity_pressure: 10 kPa, face_pressure: 0, active_tension: 0}
//   probes: {endo_apex: [0, 0, -17]}           # mm; the nearest mesh node is reported
//   newton: {tolerance: 1e-9, max_iterations: 25, reuse_iterations: 12, forcing: 0.1,
//            factorisation: saddle_point}
//                                              # reuse: CG iterations on the last factor
//                                              # before refactorising (0: always refactorise);
//                                              # forcing: the loosest CG tolerance of the
//                                              # Eisenstat-Walker forcing term (0: always
//                                              # the tight one); factorisation of the nodal-
//                                              # pressure tangent: saddle_point (LDL') or
//                                              # condensed (Cholesky)
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "heart/io/csv.h"
#include "heart/mech/mechanics.h"
#include "heart/mech/solid.h"
#include "heart/mech/unloading.h"
#include "heart/mesh/mesh.h"

namespace heart::mech {

struct StaticStage {
  int steps = 1;
  double cavity_pressure = 0, face_pressure = 0, active_tension = 0;  // Pa, at the stage's end
};

struct StaticProblem {
  std::string law = "guccione";
  double C = 0, bf = 1, bt = 1, bfs = 1;  // Guccione (Pa)
  double c1 = 0, c2 = 0;                  // Mooney-Rivlin (Pa)
  VolumeTreatment treatment = VolumeTreatment::nodal;
  bool quadratic = false;  // 10-node cells (heart/mech/quadratic_solid.h)
  FibreSampling fibres = FibreSampling::cells;
  double bulk_modulus = 0;  // Pa
  double element_fraction = 0;
  PressureIterate pressure = PressureIterate::mixed;
  std::vector<int> fixed_tags;
  std::vector<std::pair<int, std::array<bool, 3>>> fixed_components;  // tag, x y z held
  std::vector<std::pair<int, double>> springs;                        // tag, Pa/m per area
  int cavity_tag = 0, face_tag = 0;                                   // 0: none
  std::vector<StaticStage> stages;
  std::vector<std::pair<std::string, Eigen::Vector3d>> probes;  // m
  NewtonOptions newton;
  std::string source;
};

StaticProblem read_static_problem(const std::filesystem::path& path);
StaticProblem parse_static_problem(const std::string& yaml, const std::string& source);

struct StaticResult {
  // One row per converged load step: stage, loads, iterations, probe x,y,z (mm), and the
  // cavity's volume (mL) when there is a cavity.
  io::Table path;
  Points x;  // final positions
  SolverTotals solver;
  double factor_nonzeros = 0;
  std::size_t free_dofs = 0, blocks = 0;
};

// surfaces: cell tag, point mesh_point_id. The mesh's cell `fibre` (or `fibre_points`) is used
// when the law or an active tension needs it. initial: positions to start from (a continued load
// path), or null for the reference positions.
StaticResult run_static_problem(const StaticProblem& problem, const TetMesh& mesh,
                                const SurfaceMesh& surfaces, const std::string& mesh_source,
                                const Points* initial = nullptr);

// The reference positions from which the problem's loads (all its stages) give the mesh's
// positions (heart/mech/unloading.h); cell fibres are pulled back to the reference. Each
// iteration runs the whole load path from the reference.
Points unload_static_problem(const StaticProblem& problem, const TetMesh& mesh,
                             const SurfaceMesh& surfaces, const std::string& mesh_source,
                             const UnloadOptions& options, UnloadReport& report);

}  // namespace heart::mech
