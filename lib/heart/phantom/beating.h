#pragma once
// A synthetic beating two-chamber heart with an analytic volume curve, for checking the
// volume and observation stages end to end. Each chamber (a truncated ellipsoidal shell) moves
// by an affine map about its base centre, x' = c + R_z(phi) diag(s_r, s_r, s_l) (x - c), with
// s_r^2 s_l = f(t), so every cavity volume scales exactly by f(t): the polyhedral volume of
// any triangulation of the cavity follows V(t) = V(0) f(t). It is a kinematic test object,
// not an anatomical one (heart-phantom's labelled image is that) nor a mechanical one (the
// wall volume is not conserved).
#include <Eigen/Core>

#include <vector>

#include "heart/phantom/ellipsoid.h"

namespace heart::phantom {

// Volume fraction f over one beat: isovolumic contraction, ejection of `ef`, isovolumic
// relaxation, rapid filling, diastasis, atrial kick; cosine ramps make it C1.
struct BeatLaw {
  double period = 0.93;
  double ef = 0.58;
  double twist = 0.14;  // rad at end-systole

  double fraction(double t) const;
  double fraction_rate(double t) const;  // df/dt
  // Affine map of a chamber at time t (about its base centre).
  Eigen::Matrix3d deformation(double t) const;
};

struct Chamber {
  Shell shell;
  BeatLaw law;
  Eigen::Vector3d base_centre() const {
    return shell.offset + Eigen::Vector3d(0, 0, shell.endo.base_z);
  }
  Eigen::Vector3d move(const Eigen::Vector3d& x, double t) const {
    return base_centre() + law.deformation(t) * (x - base_centre());
  }
};

// LV (EDV about 125 mL, EF 58%) and RV (about 150 mL, same stroke volume) side by side, 20 mm
// apart so that a displacement field on a 4 mm grid is exactly affine around each.
std::vector<Chamber> two_chamber_heart(double period);

}  // namespace heart::phantom
