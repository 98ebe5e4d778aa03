#pragma once
// The 4-element Windkessel of the paper (eq. 12), backward Euler, derived here:
//   tau dP/dt + P - P_ve = (R_p + Z_c) q + (tau Z_c + L) dq/dt + L tau d2q/dt2,  tau = R_p C,
// with dq/dt and d2q/dt2 by backward differences. The end-of-step pressure is affine in the
// end-of-step inflow, P^{n+1} = a + b q^{n+1}:
//   (tau/dt + 1) b = R_p + Z_c + (tau Z_c + L)/dt + L tau/dt^2
//   (tau/dt + 1) a = tau/dt P^n + P_ve - ((tau Z_c + L)/dt + L tau/dt^2) q^n - L tau/dt q'^n
// (Appendix B.3 prints -(... - L tau/dt^2) q^n: a sign error that, at steady flow, adds about
// 2 L tau/dt^2 to the resistance). L = 0 gives the 3-element model. The model keeps evolving
// with q = 0 while its valve is closed.
namespace heart::circulation {

struct WindkesselParameters {
  double R_p = 0;   // Pa s/m^3, peripheral resistance
  double tau = 0;   // s, R_p C
  double Z_c = 0;   // Pa s/m^3, characteristic impedance
  double L = 0;     // Pa s^2/m^3, inertance
  double P_ve = 0;  // Pa, venous (asymptotic) pressure
};

struct WindkesselState {
  double P = 0;     // Pa, arterial pressure
  double q = 0;     // m^3/s, inflow
  double qdot = 0;  // m^3/s^2
};

struct Affine {
  double a = 0, b = 0;  // P = a + b q
};

Affine windkessel_step(const WindkesselParameters& p, const WindkesselState& s, double dt);
WindkesselState windkessel_advance(const WindkesselParameters& p, const WindkesselState& s,
                                   double dt, double q_next);

}  // namespace heart::circulation
