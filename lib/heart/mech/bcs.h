#pragma once
// The Bestel-Clement-Sorine active fibre law (paper eq. 2-3, Appendix A), one element at a time.
//
// A contractile element (stress tau_c, stiffness k_c, strain e_c, viscosity mu in parallel) in
// series with a linear spring E_s, driven by the fibre strain e_1D = f0' E f0:
//   sigma = E_s (e_1D - e_c) = tau_c + mu de_c/dt                       (the series balance)
//   dk_c/dt   = -(|u| + alpha |de_c/dt|) k_c   + n0(e_c) k0     |u|+
//   dtau_c/dt = -(|u| + alpha |de_c/dt|) tau_c + de_c/dt k_c + n0(e_c) sigma0 |u|+
// with the second Piola-Kirchhoff stress sigma f0 (x) f0 on the tissue.
//
// Time integration: backward Euler of all three together, solved per element for w = de_c/dt
// at the end of the step (a scalar Newton on the series balance, bracketed), with the
// consistent tangent dsigma/de_1D for the global Newton. Appendix A instead updates e_c
// explicitly from lagged e_1D and tau_c; that is forward Euler in the stiff direction
// dt E_s / mu and oscillates once it exceeds 1.
//
// |de_c/dt| is regularised as sqrt(w^2 + eps^2) - eps with eps = 0.05 /s (against rates of
// 1-10 /s in a twitch and |u| >= 5 /s beside it): the kink at w = 0, which every element
// crosses at the peak of its twitch, would otherwise stall the global Newton iteration.
//
// Control: u = k_ATP while the element is depolarised (T_d <= t <= T_d + APD), -k_RS otherwise
// (eq. 3). The step uses u averaged over [t_n, t_n+1], so that the stress depends smoothly on
// the activation times instead of jumping when T_d crosses a grid point.
//
// Starling factor (heartcal's choice; the paper names n0(e_c) without a form): the overlap of
// thick and thin filaments rises with the sarcomere length l = l_ref sqrt(1 + 2 e_c),
//   n0 = 0 for l <= l_min, 1 for l >= l_max, and the C1 smoothstep 3 s^2 - 2 s^3 between,
//   s = (l - l_min) / (l_max - l_min),
// defaults l_ref = 2.2 um at end-diastole, l_min = 1.4 um, l_max = 2.3 um: the ascending limb
// of the length-tension curve (Chapelle et al. 2012 make n0 a function of the sarcomere
// extension in the same spirit).
namespace heart::mech {

struct BcsParameters {
  double sigma0 = 0;  // Pa, maximal active stress
  double k0 = 0;      // Pa, maximal active stiffness
  double E_s = 0;     // Pa, series spring
  double mu = 0;      // Pa s, viscosity of the contractile element
  double alpha = 0;   // cross-bridge release by the contraction rate
  double k_atp = 0;   // 1/s
  double k_rs = 0;    // 1/s
  // Starling factor.
  double l_ref = 2.2, l_min = 1.4, l_max = 2.3;  // um
};

struct BcsState {
  double e_c = 0, tau_c = 0, k_c = 0;
};

// The control of eq. 3 averaged over [t0, t1] for an element depolarised over [td, tr], and,
// with a period > 0, over the same window in every beat (a long action potential of the beat
// before may still be on).
struct BcsControl {
  double u_plus = 0;  // mean |u|+ (1/s)
  double u_abs = 0;   // mean |u| (1/s)
};
BcsControl bcs_control(const BcsParameters& p, double t0, double t1, double td, double tr,
                       double period = 0);

// n0 and dn0/de_c.
double starling(const BcsParameters& p, double e_c, double* derivative = nullptr);

struct BcsResult {
  double sigma = 0;   // Pa
  double dsigma = 0;  // dsigma/de_1D, Pa
  BcsState state;     // at the end of the step
  double rate = 0;    // de_c/dt over the step (1/s)
};

// One backward Euler step of length dt from `start` at the end-of-step fibre strain e1d.
// Throws RuntimeError if the local balance has no root (it always has one for valid
// parameters: the balance is continuous and decreasing in w at large |w|). guess: where the
// local Newton iteration on the rate starts (the rate this cell's last solve found, in the
// global Newton iterations of a step: a few local iterations instead of a dozen from 0).
BcsResult bcs_step(const BcsParameters& p, const BcsState& start, const BcsControl& u, double dt,
                   double e1d, double guess = 0);

}  // namespace heart::mech
