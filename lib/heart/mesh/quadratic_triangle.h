#pragma once
// The 6-node (quadratic) triangle on the reference triangle (0,0), (1,0), (0,1): shape
// functions in the order vertices 0 1 2, edges 01 12 20, and a quadrature rule of degree 4
// (Dunavant 1985, 6 points, positive weights summing to 1/2), exact for the cavity volume's
// x . (x_xi x x_eta) of a quadratic surface.
namespace heart {

struct TrianglePoint {
  double xi, eta, w;
};

inline constexpr TrianglePoint kTriangleRule4[6] = {
    {0.445948490915965, 0.445948490915965, 0.5 * 0.223381589678011},
    {0.445948490915965, 0.108103018168070, 0.5 * 0.223381589678011},
    {0.108103018168070, 0.445948490915965, 0.5 * 0.223381589678011},
    {0.091576213509771, 0.091576213509771, 0.5 * 0.109951743655322},
    {0.091576213509771, 0.816847572980459, 0.5 * 0.109951743655322},
    {0.816847572980459, 0.091576213509771, 0.5 * 0.109951743655322}};

// N, dN/dxi and dN/deta at (xi, eta).
inline void quadratic_triangle_shape(double xi, double eta, double N[6], double Nx[6],
                                     double Ne[6]) {
  const double l0 = 1 - xi - eta, l1 = xi, l2 = eta;
  N[0] = l0 * (2 * l0 - 1), N[1] = l1 * (2 * l1 - 1), N[2] = l2 * (2 * l2 - 1);
  N[3] = 4 * l0 * l1, N[4] = 4 * l1 * l2, N[5] = 4 * l2 * l0;
  // dl0 = (-1, -1), dl1 = (1, 0), dl2 = (0, 1).
  Nx[0] = -(4 * l0 - 1), Nx[1] = 4 * l1 - 1, Nx[2] = 0;
  Nx[3] = 4 * (l0 - l1), Nx[4] = 4 * l2, Nx[5] = -4 * l2;
  Ne[0] = -(4 * l0 - 1), Ne[1] = 0, Ne[2] = 4 * l2 - 1;
  Ne[3] = -4 * l1, Ne[4] = 4 * l1, Ne[5] = 4 * (l0 - l2);
}

}  // namespace heart
