#include "heart/circulation/windkessel.h"

namespace heart::circulation {

Affine windkessel_step(const WindkesselParameters& p, const WindkesselState& s, double dt) {
  const double r = p.tau / dt + 1, inertial = (p.tau * p.Z_c + p.L) / dt + p.L * p.tau / (dt * dt);
  return {(p.tau / dt * s.P + p.P_ve - inertial * s.q - p.L * p.tau / dt * s.qdot) / r,
          (p.R_p + p.Z_c + inertial) / r};
}

WindkesselState windkessel_advance(const WindkesselParameters& p, const WindkesselState& s,
                                   double dt, double q_next) {
  const Affine f = windkessel_step(p, s, dt);
  return {f.a + f.b * q_next, q_next, (q_next - s.q) / dt};
}

}  // namespace heart::circulation
