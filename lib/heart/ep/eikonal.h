#pragma once
// Anisotropic Eikonal activation on tetrahedra: v sqrt(grad T' D grad T) = 1 with
// D = (1 - r) f f' + r I per cell (paper, section 2.1). The travel time along a segment d inside
// a cell is sqrt(d' M d) / v with M = D^-1 = f f' + (I - f f') / r.
//
// Local solver (per cell, for one node from the opposite face): the minimum over the whole
// upwind face of T(p) + sqrt((x - p)' K (x - p)) in closed form, falling back to its edges and
// vertices (Fu, Kirby and Whitaker 2013).
//
// Source factoring: a first-order scheme that interpolates T linearly on a face overestimates
// the convex cone of a point source by about (h / 3) ln(R / r0) at distance R. Each node
// therefore remembers which point source its front came from, and on a face whose nodes share a
// source s, T is interpolated as T0 + linear(T - T0) with T0 = sqrt((x - s)' K_s (x - s)) (the
// source cell's metric): exact for a point source in a homogeneous medium, and still a
// consistent first-order scheme elsewhere (T - T0 is as smooth as T away from s).
//
// Propagation: label-correcting in order of arrival (a heap). Whenever a node's time drops, every
// cell around it re-solves its other nodes, so at the end every node holds the minimum over its
// cells of their local solutions: the fixed point a fast iterative method converges to, and
// correct where elements are obtuse in the metric (a node may be lowered more than once).
#include <Eigen/Core>

#include <utility>
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart {

struct EikonalMedium {
  double velocity = 0.9;  // m/s along the fibres
  double anisotropy = 1;  // r in (0, 1]: across-fibre speed is v sqrt(r)
  // Nodes within this distance of an onset point get exact values (the onset cell's metric).
  double onset_radius = 2e-3;  // m
};

// Prescribed node times (upper bounds: an earlier front still lowers them) and the point
// sources some of them come from.
struct EikonalSeeds {
  struct Node {
    int node;
    double t;    // s
    int source;  // index into sources, or -1 (a region onset, a boundary condition)
  };
  struct Source {
    Eigen::Vector3d x;  // m
    int cell;           // the cell that contains it
  };
  std::vector<Node> nodes;
  std::vector<Source> sources;

  void add_node(int node, double t) { nodes.push_back({node, t, -1}); }
  void append(const EikonalSeeds& other);
};

class EikonalSolver {
 public:
  // fibres: one unit 3-vector per cell (may be empty when anisotropy == 1).
  EikonalSolver(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& fibres,
                const EikonalMedium& medium);

  // Exact times around an onset point at time t0 (s); InputError if p is outside the mesh.
  EikonalSeeds point_onset(const Eigen::Vector3d& p, double t0) const;

  // Activation times (s) from the seeds; the earliest arrival wins.
  std::vector<double> solve(const EikonalSeeds& seeds) const;

  std::size_t updates() const { return updates_; }  // face solves of the last run

 private:
  struct Candidate {
    double t;
    int source;
  };
  struct State {
    std::vector<double> T;    // s
    std::vector<int> source;  // the point source a node's front came from, or -1
    std::vector<double> r0;   // T0 of that source at the node (s)
  };
  // The candidate time of node w from the face of cell opposite it, after node v changed.
  Candidate face_update(int cell, int w, int v, const State& st, const EikonalSeeds& seeds) const;
  double source_distance(int node, int source, const EikonalSeeds& seeds) const;

  const TetMesh& mesh_;
  double onset_radius_;
  std::vector<Eigen::Matrix3d> K_;  // M / v^2 per cell: time^2 = d' K d
  std::vector<int> cell_offsets_, cells_of_node_;
  mutable std::size_t updates_ = 0;
};

// Steady-state action potential duration of the restitution curve
// APD = APD_max (1 - exp(-DI / tau)), DI = period - APD (the previous beat's diastolic
// interval), by iterating beats until it changes by less than 1e-9 s.
double restitution_apd(double apd_max, double tau, double period, int* beats = nullptr);

}  // namespace heart
