#pragma once
// Anisotropic Eikonal activation on tetrahedra: v sqrt(grad T' D grad T) = 1 with
// D = (1 - r) f f' + r I per cell (paper, section 2.1). The travel time along a segment d inside
// a cell is sqrt(d' M d) / v with M = D^-1 = f f' + (I - f f') / r.
//
// Scheme: a fast iterative method (Jeong and Whitaker 2008; Fu, Kirby and Whitaker 2013 for
// tetrahedra): nodes are re-updated until their values stop changing, which keeps it correct
// where elements are obtuse in the metric. The local solver minimises over the whole upwind
// face (closed form), falling back to its edges and vertices. Onset points get exact values at
// the nodes within onset_radius (the cell's metric, as for a homogeneous medium).
#include <Eigen/Core>

#include <utility>
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart {

struct EikonalMedium {
  double velocity = 0.9;  // m/s along the fibres
  double anisotropy = 1;  // r in (0, 1]: across-fibre speed is v sqrt(r)
  // Nodes within this distance of an onset point get exact values. A first-order scheme
  // overestimates a point source's cone by about (h / 3) ln(R / r0) at distance R, so r0 must
  // be a physical size (not a number of elements) for the error to fall with h.
  double onset_radius = 2e-3;  // m
};

class EikonalSolver {
 public:
  // fibres: one unit 3-vector per cell (may be empty when anisotropy == 1).
  EikonalSolver(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& fibres,
                const EikonalMedium& medium);

  // Exact times around an onset point at time t0 (s); InputError if p is outside the mesh.
  std::vector<std::pair<int, double>> point_onset(const Eigen::Vector3d& p, double t0) const;

  // Activation times (s) from prescribed node times; the earliest arrival wins.
  std::vector<double> solve(const std::vector<std::pair<int, double>>& prescribed) const;

  std::size_t updates() const { return updates_; }  // local solves of the last run
  // The local solver's value at a node from the given times (for checks).
  double local_value(int node, const std::vector<double>& T) const { return local_update(node, T); }

 private:
  double local_update(int node, const std::vector<double>& T) const;

  const TetMesh& mesh_;
  double onset_radius_;
  std::vector<Eigen::Matrix3d> K_;  // M / v^2 per cell: time^2 = d' K d
  std::vector<int> cell_offsets_, cells_of_node_;
  std::vector<int> node_offsets_, neighbours_;
  mutable std::size_t updates_ = 0;
};

// Steady-state action potential duration of the restitution curve
// APD = APD_max (1 - exp(-DI / tau)), DI = period - APD (the previous beat's diastolic
// interval), by iterating beats until it changes by less than 1e-9 s.
double restitution_apd(double apd_max, double tau, double period, int* beats = nullptr);

}  // namespace heart
