#pragma once
// What the mechanics problem (heart/mech/mechanics.h) needs of a solid: its nodes and their
// reference positions, the tangent's pattern, and the energy with its forces and tangent.
// Implemented by the linear tetrahedron (heart/mech/solid.h) and the quadratic one
// (heart/mech/quadratic_solid.h).
#include <Eigen/Core>

#include <utility>
#include <vector>

#include "heart/mech/block_matrix.h"
#include "heart/mesh/mesh.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart::mech {

// A solid cell's reference geometry (heart/mesh/tet_mesh_ops.h's tet_geometry), with an
// InputError naming `cell` if it is inverted or degenerate.
TetGeometry reference_geometry(const Eigen::Matrix<double, 3, 4>& X, std::size_t cell);

// The pressure in a solid's volumetric geometric stiffness: that of Newton's method on the
// mixed form (x, p), the pressure condensed (Solid::evaluate says why), or U'(J(x)).
enum class PressureIterate { mixed, displacement };

// The state a mixed pressure iterate is linearised at: the positions x_k of the last tangent
// and, per cell, its volume v_e and gradient dv_e/dx (3 x N, a column per node) there.
template <int N>
class VolumeLinearisation {
 public:
  using Gradient = Eigen::Matrix<double, 3, N>;
  // A state is held for a solid of x's node count.
  bool holds(const Points& x) const { return at_.cols() == x.cols(); }
  // The cell's linearised volume v_e(x_k) + dv_e/dx(x_k) (x - x_k); nodes: its N node indices.
  template <class Nodes>
  double volume(std::size_t cell, const Nodes& nodes, const Points& x) const {
    double v = volume_[cell];
    for (int a = 0; a < N; ++a)
      v += gradient_[cell].col(a).dot(x.col(nodes[a]) - at_.col(nodes[a]));
    return v;
  }
  void keep(const Points& x, std::vector<double> volume, std::vector<Gradient> gradient) {
    at_ = x;
    volume_ = std::move(volume);
    gradient_ = std::move(gradient);
  }
  void reset() { at_.resize(3, 0); }

 private:
  Points at_;
  std::vector<double> volume_;
  std::vector<Gradient> gradient_;
};

class SolidBody {
 public:
  virtual ~SolidBody() = default;
  virtual int nodes() const = 0;
  virtual const Points& reference() const = 0;  // 3 x nodes(), m
  virtual void add_pattern(BlockPattern& pattern) const = 0;
  // Energy of the deformed positions x (3 x nodes()); +inf if an element inverts or the law
  // overflows. With force and/or K: adds dPi/dx and d2Pi/dx2 (on a pattern that add_pattern
  // made). active_scale multiplies the cells' active tension.
  virtual double evaluate(const Points& x, Eigen::VectorXd* force, BlockMatrix* K,
                          double active_scale = 1) const = 0;
  // The energy is exact (the line search may use it).
  virtual bool conservative() const = 0;
  // For solids whose tangent is linearised at an earlier state (Solid's mixed pressure): the
  // next tangent is d2Pi/dx2 at its own state.
  virtual void reset_linearisation() const {}
  // After an evaluate that returned +inf: the lowest-numbered inverted cell, or -1.
  virtual int inverted_cell() const = 0;
  virtual Eigen::Vector3d cell_centre(int cell) const = 0;  // reference barycentre, m
};

}  // namespace heart::mech
