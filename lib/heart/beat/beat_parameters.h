#pragma once
// The parameters of the heart beat (heart-simulate), in one schema shared by every tool that
// runs or varies the model (heart-simulate --print-defaults writes it). Names follow the paper
// (section 2.4.2) and its Table 1 ranges are the sweep ranges.
//
// The active stress scale. The paper's sigma0 (4-10 MPa), k0 (3-9 MPa) and mu (0.07-0.6 MPa s)
// were tuned on plain, locking tetrahedra, which are far stiffer than the tissue they stand
// for, and are far too strong for a locking-free solid. heartcal keeps the paper's names,
// values and ranges and multiplies sigma0, k0 and mu by active.stress_scale. Its default,
// 0.07, was chosen with k_ATP and mu so that the default parameters give a physiological beat
// on the bundled phantom, ejection time and peak flow included (LV EF 56.5%, peak LV pressure
// 15.7 kPa, ejection 264 ms, 672 mL/s at 30 frames on its 20k-tetrahedra mesh): sigma0 =
// 7 MPa then acts as 490 kPa. E_s is not scaled: it stays large against the active stress, so
// that the series element is stiff, as the paper's model intends. With --plain-p1 and a scale of 1
// the paper's setting is reproduced literally.
#include "heart/beat/time_scheme.h"
#include "heart/circulation/ventricle_flow.h"
#include "heart/io/parameters.h"
#include "heart/mech/bcs.h"

namespace heart::beat {

const io::ParameterSchema& beat_schema();

struct PassiveParameters {
  double c1 = 0, c2 = 0, K = 0;  // Pa
  double element_fraction = 0;   // of K kept per element (the nodal solid's soft modes)
  double viscosity = 0;          // Pa s, Kelvin-Voigt on E
  double density = 0;            // kg/m^3
};

struct BoundaryParameters {
  double k_base = 0;                 // Pa/m, springs to rest on the base (per unit area)
  double c_base = 0;                 // Pa s/m, dashpots on the base (per unit area)
  double pericardium_offset = 0;     // m
  double pericardium_stiffness = 0;  // Pa/m (per unit area)
};

struct BeatParameters {
  double period = 0;  // s
  TimeScheme scheme = TimeScheme::backward_euler;
  StepControl steps;
  mech::BcsParameters active;
  PassiveParameters passive;
  BoundaryParameters boundary;
  circulation::VentricleCirculation lv, rv;
  double P_ar0[2] = {0, 0};  // Pa, initial arterial pressures (LV, RV)
};

// SI values from a parameter set of beat_schema(); InputError for an inconsistent set (the
// atrial kick after the end of the beat, say).
BeatParameters beat_parameters(const io::Parameters& p);

}  // namespace heart::beat
