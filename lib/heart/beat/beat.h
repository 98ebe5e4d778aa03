#pragma once
// The heart beat: the BCS electromechanical model of the paper (section 2.2) on a tagged
// tetrahedral mesh, coupled to one circulation per ventricle.
//
// Unknowns per time step: the nodal positions at the end of the step (BDF2 or backward
// Euler, heart/beat/time_scheme.h, with a lumped mass and the matrix viscosity). The cavity
// pressures are not extra unknowns: over a step, eq. 4 with the Windkessel makes each
// ventricle's pressure a monotone function of its end-of-step volume, P = pi(V(x))
// (heart/circulation/ventricle_flow.h), so the volume is exact at the end of the step and cannot
// drift. The coupled problem keeps a potential (apart from the active stress) and one Newton
// iteration solves
//   (K + sum_c w_c G_c G_c') dx = -R,   w_c = -dpi/dV,
// by one Cholesky factorisation of K and two extra solves (Woodbury): the same algebra as the
// paper's Algorithm 1 with B = G K^-1 G' (the full LV-RV 2 x 2 block), but inside Newton, so
// the pressures converge with the positions. The phases follow from the pressures in the
// iteration, and valve events fall inside the step; they are logged with the time at which
// the pressure crossed, interpolated in the step.
//
// Surfaces (surfaces.vtp tags): 1 LV endocardium (a cavity), 2 RV endocardium (a cavity; absent
// for a single ventricle), 3 epicardium (pericardial contact), 4 base (springs to rest).
// Cell arrays: fibre; point arrays: activation_ms, repolarisation_ms.
//
// Start: the mesh is the end-diastolic geometry; the cavities are first inflated statically to
// the atrial pressures (the end-diastolic preload) with the muscle relaxed, then the beat
// starts at rest (null velocity) in isovolumetric contraction. The inflation starts from the
// mesh itself (taken as stress-free, the paper's choice: the end-diastolic volume comes out
// above the image's) or from an unloaded reference (BeatOptions::reference), which the preload
// brings back to the image's geometry.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "heart/beat/beat_model.h"
#include "heart/beat/beat_parameters.h"
#include "heart/io/csv.h"
#include "heart/mech/mechanics.h"
#include "heart/mesh/mesh.h"

namespace heart::beat {

struct BeatOptions {
  int beats = 1;
  // The plain tetrahedra option, the Newton options (CG to 1e-6 on reused factors: the tangent
  // changes much from step to step with the active stiffness, and solving exactly gains
  // nothing) and the preload's load steps.
  ModelOptions model;
  // The stress-free reference positions (heart/beat/unloaded_reference.h), or null: the mesh
  // itself is taken as unloaded.
  const Points* reference = nullptr;
  // Called after every converged step with the positions (for a series output).
  std::function<void(int step, double t, const Points& x)> on_step;
};

// The energy balance over a beat (J): the work of the cavity pressures on the wall and of the
// active fibre stress on the tissue (trapezoidal sums of P dV and -V_e sigma de_1D) against the
// change of the stored elastic, kinetic and boundary (springs, pericardium) energies and the
// dissipation of the matrix viscosity and of the base dashpots. The exact solution closes it;
// the schemes leave an imbalance that vanishes with dt (their own numerical dissipation).
struct EnergyBalance {
  double pressure_work = 0, active_work = 0;
  double stored_change = 0, kinetic_change = 0, boundary_change = 0;
  double viscous_dissipation = 0, boundary_dissipation = 0;
  double imbalance() const {
    return pressure_work + active_work - stored_change - kinetic_change - boundary_change -
           viscous_dissipation - boundary_dissipation;
  }
};

struct BeatSummary {
  // Per ventricle (0 LV, 1 RV), over the last beat.
  double EDV[2] = {0, 0}, ESV[2] = {0, 0}, EF[2] = {0, 0};  // m^3, m^3, 1
  double peak_P[2] = {0, 0};                                // Pa
  double stroke_work[2] = {0, 0};                           // J (PV loop area)
  double power[2] = {0, 0};                                 // W
  double ejection_time[2] = {0, 0};  // s, the outflow valve open (events located in the step)
  // The end-of-beat volume against the end-diastolic one, (V_end - EDV) / EDV.
  double volume_return[2] = {0, 0};
  // Beat-to-beat change of EDV and ESV (relative), from the second beat on.
  double beat_change = 0;
  int ventricles = 1;
  int steps = 0, step_iterations = 0;  // time steps, and their Newton iterations
  int rejected_steps = 0;              // adaptive steps tried again shorter
  int stalled_steps = 0;          // steps whose Newton stalled within 10x its tolerances, accepted
  mech::SolverTotals solver;      // all the Newton work, the static preload's included
  double max_final_residual = 0;  // N
  double force_tolerance = 0;     // N, Newton's on the forces (1e-4 of 10 kPa's)
  // The largest distance of the preloaded state from the mesh (m): the preload's displacement
  // of the image, or with an unloaded reference what the unloading left.
  double preload_distance = 0;
  double seconds = 0;
  std::vector<std::string> events;  // valve events, "t_s ventricle phase"
  EnergyBalance energy;             // over the last beat
};

// The summary as quantity,value rows in the files' units (heart-simulate --summary).
std::vector<std::pair<std::string, double>> summary_rows(const BeatSummary& s);

struct BeatResult {
  io::Table curves;  // the curves.csv columns
  BeatSummary summary;
  Points x;  // the final positions
  // The positions at the LV's smallest volume of the last beat (end-systole), among the steps.
  Points x_end_systole;
};

// InputError for missing arrays or tags, RuntimeError (with time, step and residual history)
// if a time step does not converge or an element inverts.
BeatResult simulate_beat(const TetMesh& mesh, const SurfaceMesh& surfaces,
                         const BeatParameters& params, const BeatOptions& options,
                         const std::string& source);

}  // namespace heart::beat
