#pragma once
// An analytic biventricular heart that looks like a real one to the rest of the pipeline: an
// LV of two truncated ellipsoids (cavity and epicardium), an RV cavity wrapping it on the +x
// side (an ellipsoid minus the LV's epicardium, so the LV wall between them is the septum) with
// a thin free wall, and a basal cap of myocardium pierced by four valve channels (mitral and
// aortic into the LV, tricuspid and pulmonary into the RV) where the blood pools reach the
// outside. Long axis along +z (apex at -z). Lengths in metres.
#include <Eigen/Core>

#include "heart/image/image.h"

namespace heart::phantom {

enum class Tissue { Background = 0, Myocardium, LVBlood, RVBlood };

struct Labels {
  int myocardium = 1, lv = 2, rv = 3;  // background is 0
  int of(Tissue t) const;
};

struct Valve {
  Eigen::Vector2d centre;  // in the base plane (x, y)
  double radius;
  Tissue pool;
};

struct BiventricularShape {
  double scale = 1.0;  // multiplies every length below
  // LV: cavity and epicardium (r_short, r_long); RV: cavity (a_x, a_y, c) centred at rv_x.
  double lv_endo_rs = 27e-3, lv_endo_rl = 62e-3, lv_epi_rs = 37e-3, lv_epi_rl = 72e-3;
  double rv_x = 34e-3, rv_ax = 42e-3, rv_ay = 36e-3, rv_c = 60e-3, rv_wall = 4e-3;
  double base_z = 15e-3, cap = 8e-3;
  // Segmentation-like (see segmentation_like()): no cap above the base plane; the pools reach
  // it through a basal plate of myocardium `plate` thick, pierced by the valve openings. With
  // rv_wall 0 the RV has neither free wall nor plate: its pool meets the outside directly.
  bool open_base = false;
  double plate = 4e-3;
  Valve valves[4] = {{{-9e-3, -3e-3}, 11e-3, Tissue::LVBlood},  // mitral
                     {{14e-3, 8e-3}, 7.5e-3, Tissue::LVBlood},  // aortic
                     {{48e-3, -8e-3}, 10e-3, Tissue::RVBlood},  // tricuspid
                     {{52e-3, 19e-3}, 8e-3, Tissue::RVBlood}};  // pulmonary

  Tissue at(const Eigen::Vector3d& p) const;  // p in the heart's frame
};

// What real end-diastolic label maps look like: an open base (the stack ends there), the
// mitral and aortic openings touching along an edge (one opening of two lobes: the
// aorto-mitral continuity is fibrous, not myocardium), and an RV free wall rv_wall thick
// (2.5 mm as in adults; 0 for data sets that label no RV myocardium).
BiventricularShape segmentation_like(double rv_wall = 2.5e-3);

struct BiventricularVolumes {
  double lv = 0, rv = 0, myocardium = 0;  // m^3 (cavities include the blood in their valves)
};
// By midpoint quadrature on a grid of `step` (0.2 mm gives four significant digits).
BiventricularVolumes volumes(const BiventricularShape& shape, double step = 0.2e-3);

// The labelled image: voxel centres sampled; the heart frame's origin at the physical
// origin, the image grid rotated by `direction` (columns: axis directions) in LPS.
// slice_shift > 0 moves each slice (k) within its plane by up to that much (m) in x and y,
// as breath-holds misalign a cine stack: deterministic pseudo-random offsets from `seed`.
// The grid's slices are placed so that one is centred in the basal plate, as a stack that
// ends at the base has it.
Image biventricular_image(const BiventricularShape& shape, const Labels& labels,
                          const Eigen::Vector3d& spacing,
                          const Eigen::Matrix3d& direction = Eigen::Matrix3d::Identity(),
                          double slice_shift = 0, unsigned seed = 1);

}  // namespace heart::phantom
