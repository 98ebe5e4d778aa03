#pragma once
// A mechanics problem described as data (YAML), as the verification problems are: material,
// volume treatment, supports, pressure and active-tension loads, and the probe points to
// report. Static problems ramp their loads in stages (heart-simulate --static); dynamic ones
// (a `dynamics` block; heart/mech/dynamic_problem.h, heart-simulate --dynamic) follow
// prescribed waveforms in time with inertia and viscosity.
//
//   material: {law: guccione, C: 10 kPa, bf: 1, bt: 1, bfs: 1}   # or mooney_rivlin: c1, c2;
//                                              # or holzapfel_ogden: a, b, af, bf, as, bs,
//                                              # afs, bfs, k (heart/mech/material.h; needs
//                                              # the cell array sheet)
//   volume: {treatment: nodal, K: 10 MPa, element_fraction: 0, pressure: mixed, energy: quadratic}
//                                              # nodal (Bonet-Burton) or element (plain P1);
//                                              # the tangent's pressure: mixed (Newton on
//                                              # x and p) or displacement (U'(J) at x);
//                                              # energy: quadratic K/2 (J-1)^2 or st91
//                                              # K/4 (J^2 - 1 - 2 ln J)
//   element: linear                            # or quadratic: 10-node cells on the mesh's
//                                              # edges, one mean dilatation per cell (P2-P0;
//                                              # treatment: element)
//   fibres: cells                              # or points: the cell array fibre_points,
//                                              # the fibre at each point of the quadratic
//                                              # element's rule (element: quadratic)
//   fixed: [4]                                 # surface tags held in all directions
//   fixed_components: [{tag: 2, components: [z]}]  # or in some directions only
//   springs: [{tag: 3, stiffness: 1 kPa/mm, damping: 5e3 Pa*s/m, direction: normal}]
//                                              # springs to rest per unit area of the tag,
//                                              # dashpots beside them (dynamic problems), in
//                                              # all directions or along the surface normal
//   cavity: 1                                  # tag of the cavity surface (closed at rings)
//   face: 2                                    # tag of an open face under follower pressure
//   face_tangent: full                         # or symmetric (mechanics.h's FaceLoad)
//   stages:                                    # each ramps linearly from the previous values
//     - {steps: 40, cavity_pressure: 10 kPa, face_pressure: 0, active_tension: 0}
//   dynamics:                                  # instead of stages
//     {duration: 1 s, step: 1 ms, output_interval: 10 ms, density: 1000 kg/m^3,
//      viscosity: 100 Pa*s, scheme: bdf2,      # or backward_euler
//      face_pressure: {t_sys: 0.17 s, t_dias: 0.484 s, gamma: 5 ms, alpha_max: 5 1/s,
//                      alpha_min: -30 1/s, alpha_pre: 5 1/s, alpha_mid: 1 1/s,
//                      sigma_pre: 7 kPa, sigma_mid: 16 kPa},
//      active_tension: {t_sys: 0.16 s, t_dias: 0.484 s, gamma: 5 ms, alpha_max: 5 1/s,
//                       alpha_min: -30 1/s, sigma0: 150 kPa}}   # heart/mech/bestel_waveform.h
//   probes: {endo_apex: [0, 0, -17]}           # mm; static: the nearest mesh node is
//                                              # reported; dynamic: interpolated in its cell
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
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "heart/io/csv.h"
#include "heart/mech/bestel_waveform.h"
#include "heart/mech/mechanics.h"
#include "heart/mech/solid.h"
#include "heart/mech/unloading.h"
#include "heart/mesh/mesh.h"
#include "heart/mesh/quadratic_mesh.h"

namespace heart::mech {

struct StaticStage {
  int steps = 1;
  double cavity_pressure = 0, face_pressure = 0, active_tension = 0;  // Pa, at the stage's end
};

struct SurfaceSprings {
  int tag = 0;
  double stiffness = 0;                            // Pa/m (per unit area)
  double damping = 0;                              // Pa s/m
  bool normal = false;                             // along the surface normal only
  SpringNormal normal_kind = SpringNormal::facet;  // which normal (mechanics.h)
};

struct DynamicSettings {
  double duration = 0, step = 0, output_interval = 0;  // s
  double density = 0;                                  // kg/m^3
  double viscosity = 0;                                // Pa s, Kelvin-Voigt on E
  int order = 2;                                       // 2: BDF2; 1: backward Euler
  std::optional<BestelPressure> face_pressure;
  std::optional<BestelActivation> active_tension;
};

struct StaticProblem {
  std::string law = "guccione";
  double C = 0, bf = 1, bt = 1, bfs = 1;  // Guccione (Pa)
  double c1 = 0, c2 = 0;                  // Mooney-Rivlin (Pa)
  HolzapfelOgdenParameters holzapfel_ogden;
  VolumeTreatment treatment = VolumeTreatment::nodal;
  VolumetricForm volumetric = VolumetricForm::quadratic;
  bool quadratic = false;  // 10-node cells (heart/mech/quadratic_solid.h)
  FibreSampling fibres = FibreSampling::cells;
  double bulk_modulus = 0;  // Pa
  double element_fraction = 0;
  PressureIterate pressure = PressureIterate::mixed;
  std::vector<int> fixed_tags;
  std::vector<std::pair<int, std::array<bool, 3>>> fixed_components;  // tag, x y z held
  std::vector<SurfaceSprings> springs;
  int cavity_tag = 0, face_tag = 0;  // 0: none
  bool face_symmetric_tangent = false;
  std::vector<StaticStage> stages;
  std::optional<DynamicSettings> dynamics;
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

// The problem's solid, supports and loads on a mesh (the loads at zero), for the static and
// the dynamic runs.
struct ProblemSetup {
  std::optional<QuadraticMesh> quadratic;
  std::unique_ptr<SolidBody> solid;
  Solid* linear = nullptr;  // the solid, if of linear cells
  std::unique_ptr<Mechanics> mechanics;
};
ProblemSetup setup_problem(const StaticProblem& problem, const TetMesh& mesh,
                           const SurfaceMesh& surfaces, const std::string& mesh_source);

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
