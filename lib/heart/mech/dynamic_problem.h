#pragma once
// A dynamic mechanics problem (heart/mech/static_problem.h with a `dynamics` block): the solid
// with its lumped mass, Kelvin-Voigt viscosity on E, spring-dashpot supports and prescribed
// waveforms of face pressure and active tension (heart/mech/bestel_waveform.h), integrated in
// time by BDF2 (or backward Euler) as the beat is (heart/beat/time_scheme.h): each step one
// backward Euler step from a blended start, Newton to the problem's tolerance. The cardiac
// elastodynamics benchmark of Arostica et al. 2025 runs on it (samples/verification/
// arostica_step_*.yaml). heart-simulate --dynamic.
#include <string>

#include "heart/io/csv.h"
#include "heart/mech/static_problem.h"

namespace heart::mech {

struct DynamicResult {
  // One row per output time: time (s) and each probe's displacement (mm), columns
  // time, NAME_ux, NAME_uy, NAME_uz per probe.
  io::Table series;
  // The same times with the loads and the solver's work: time, face_pressure_kPa,
  // active_tension_kPa, newton_iterations (since the last row).
  io::Table loads;
  Points x;  // final positions
  SolverTotals solver;
  int steps = 0;
  double factor_nonzeros = 0;
  std::size_t free_dofs = 0;
};

DynamicResult run_dynamic_problem(const StaticProblem& problem, const TetMesh& mesh,
                                  const SurfaceMesh& surfaces, const std::string& mesh_source);

}  // namespace heart::mech
