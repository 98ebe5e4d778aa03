#include "heart/mech/quadratic_solid.h"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "heart/core/error.h"
#include "heart/core/parallel.h"
#include "heart/mesh/tet_quadrature.h"

namespace heart::mech {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};
// Cells evaluated between two scatters: bounds the per-cell buffers (30 x 30 tangents).
constexpr std::size_t kChunk = 4096;

using Grads = Eigen::Matrix<double, 10, 3>;  // rows: gradients of the 10 shape functions

// Shape function gradients at quadrature point q from the barycentric gradients g (rows).
Grads shape_gradients(const Eigen::Matrix<double, 4, 3>& g, int q) {
  double l[4];
  tet_rule4_barycentric(q, l);
  Grads G;
  for (int i = 0; i < 4; ++i) G.row(i) = (4 * l[i] - 1) * g.row(i);
  for (int e = 0; e < 6; ++e) {
    const int i = kEdges[e][0], j = kEdges[e][1];
    G.row(4 + e) = 4 * (l[i] * g.row(j) + l[j] * g.row(i));
  }
  return G;
}

Eigen::Matrix<double, 3, 10> cell_positions(const Points& x, const QuadraticTet& t) {
  Eigen::Matrix<double, 3, 10> X;
  for (int a = 0; a < 10; ++a) X.col(a) = x.col(t[a]);
  return X;
}

}  // namespace

QuadraticSolid::QuadraticSolid(const QuadraticMesh& mesh, std::shared_ptr<const IsochoricLaw> law,
                               std::vector<Eigen::Matrix3d> frames, double bulk_modulus,
                               PressureIterate pressure, VolumetricForm volumetric)
    : mesh_(mesh),
      law_(std::move(law)),
      frames_(std::move(frames)),
      bulk_modulus_(bulk_modulus),
      pressure_(pressure),
      volumetric_(volumetric) {
  const std::size_t nc = mesh.cells.size();
  if (!(bulk_modulus > 0)) fail_input("the bulk modulus K must be positive");
  if (frames_.size() == 4 * nc && nc > 0)
    frames_per_cell_ = 4;
  else if (!frames_.empty() && frames_.size() != nc)
    fail_input("{} fibre frames for {} cells: expected one per cell or one per point",
               frames_.size(), nc);
  if (law_->needs_frame() && frames_.empty())
    fail_input("the material needs fibre frames ({} cells, none given)", nc);
  grad_.resize(nc);
  volume_.resize(nc);
  active_.assign(nc, 0.0);
  for (std::size_t c = 0; c < nc; ++c) {
    const TetGeometry g =
        reference_geometry(cell_positions(mesh.points, mesh.cells[c]).leftCols<4>(), c);
    grad_[c] = g.grad;
    volume_[c] = g.volume;
  }
}

Eigen::Vector3d QuadraticSolid::cell_centre(int cell) const {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int a = 0; a < 4; ++a) s += mesh_.points.col(mesh_.cells[cell][a]);
  return s / 4;
}

void QuadraticSolid::set_active_tension(std::vector<double> Ta) {
  if (Ta.size() != mesh_.cells.size())
    fail_input("active tension: {} values for {} cells", Ta.size(), mesh_.cells.size());
  if (frames_.empty()) fail_input("an active tension needs the cell fibres");
  active_ = std::move(Ta);
}

void QuadraticSolid::add_pattern(BlockPattern& pattern) const {
  for (const auto& t : mesh_.cells) pattern.couple_all(t.data(), 10);
}

double QuadraticSolid::evaluate(const Points& x, Eigen::VectorXd* force, BlockMatrix* K,
                                double active_scale) const {
  const std::size_t nc = mesh_.cells.size();
  const int nn = nodes();
  if (K && cached_for_ != K->pattern_id()) {
    blocks_.resize(100 * nc);
    for (std::size_t c = 0; c < nc; ++c)
      for (int a = 0; a < 10; ++a)
        for (int b = 0; b < 10; ++b)
          blocks_[100 * c + 10 * a + b] = K->block(mesh_.cells[c][a], mesh_.cells[c][b]);
    cached_for_ = K->pattern_id();
  }
  const Volumetric vol{bulk_modulus_, volumetric_};
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  static const Eigen::Matrix3d kNoFrame = Eigen::Matrix3d::Identity();
  inverted_cell_ = -1;
  std::vector<double> energy(nc, 0.0);
  // Kept between calls: allocating them afresh costs page faults on every evaluation.
  auto& fe = cell_force_;
  auto& Ke = cell_tangent_;
  if (force) fe.resize(std::min(nc, kChunk));
  if (K) Ke.resize(std::min(nc, kChunk));
  // The tangent's pressure: the mixed iterate's, once a linearisation is held. v_e and its
  // gradient per cell, kept for the next tangent's.
  const bool mixed = K && pressure_ == PressureIterate::mixed;
  const bool linearised = mixed && linearisation_.holds(x);
  std::vector<double> cell_volume(mixed ? nc : 0);
  std::vector<VolumeLinearisation<10>::Gradient> cell_gradient(mixed ? nc : 0);
  std::atomic<bool> invalid{false};
  for (std::size_t first = 0; first < nc; first += kChunk) {
    const std::size_t last = std::min(nc, first + kChunk);
    parallel_for(last - first, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        const std::size_t c = first + k;
        if (invalid.load(std::memory_order_relaxed)) return;
        const auto X = cell_positions(x, mesh_.cells[c]);
        const double V0 = volume_[c], w = V0 / 4;
        const double Ta = active_scale * active_[c];
        Grads G[4];
        Eigen::Matrix3d F[4];
        double J[4], W = 0, v = 0;
        Sym6 S[4];
        Tangent6 CC[4];
        for (int q = 0; q < 4; ++q) {
          G[q] = shape_gradients(grad_[c], q);
          F[q] = X * G[q];
          J[q] = F[q].determinant();
          if (!(J[q] > 0)) {
            invalid = true;
            break;
          }
          const Eigen::Matrix3d& R =
              frames_.empty() ? kNoFrame : frames_[frames_per_cell_ == 4 ? 4 * c + q : c];
          const Eigen::Vector3d f0 = R.row(0).transpose();
          const Eigen::Matrix3d C = F[q].transpose() * F[q];
          const double Wq = isochoric_response(*law_, C, R, &S[q], K ? &CC[q] : nullptr);
          if (!std::isfinite(Wq)) {
            invalid = true;
            break;
          }
          W += w * (Wq + Ta * 0.5 * (f0.dot(C * f0) - 1));
          S[q] += Ta * to_voigt(f0 * f0.transpose());
          v += w * J[q];
        }
        if (invalid.load(std::memory_order_relaxed)) return;
        const double Jbar = v / V0;
        energy[c] = W + V0 * vol.U(Jbar);
        if (!force && !K) continue;
        // dv/dx_a = sum_q w J_q F_q^-T grad N_a.
        Eigen::Matrix<double, 3, 10> dv = Eigen::Matrix<double, 3, 10>::Zero();
        Eigen::Matrix<double, 3, 10> A[4];  // per point, columns F^-T grad N_a
        for (int q = 0; q < 4; ++q) {
          A[q] = F[q].inverse().transpose() * G[q].transpose();
          dv += w * J[q] * A[q];
        }
        const double p = vol.dU(Jbar);
        const double p_tangent =
            linearised ? vol.dU(linearisation_.volume(c, mesh_.cells[c], x) / V0) : p;
        if (mixed) {
          cell_volume[c] = v;
          cell_gradient[c] = dv;
        }
        Vec30 f = Vec30::Zero();
        Mat30 T = Mat30::Zero();
        for (int q = 0; q < 4; ++q) {
          // B (6 x 30): dE_eng = B dx.
          Eigen::Matrix<double, 6, 30> B;
          for (int n = 0; n < 10; ++n)
            B.block<6, 3>(0, 3 * n) = strain_rows(F[q], G[q].row(n).transpose());
          if (force) f.noalias() += w * B.transpose() * S[q];
          if (K) {
            T.noalias() += w * B.transpose() * CC[q] * B;
            const Eigen::Matrix<double, 10, 10> geo =
                w * G[q] * from_voigt(S[q]) * G[q].transpose();
            const double pw = p_tangent * w * J[q];
            for (int a = 0; a < 10; ++a)
              for (int b = 0; b < 10; ++b)
                T.block<3, 3>(3 * a, 3 * b) +=
                    geo(a, b) * I3 + pw * (A[q].col(a) * A[q].col(b).transpose() -
                                           A[q].col(b) * A[q].col(a).transpose());
          }
        }
        if (force) {
          for (int a = 0; a < 10; ++a) f.segment<3>(3 * a) += p * dv.col(a);
          fe[k] = f;
        }
        if (K) {
          const Eigen::Map<const Vec30> d(dv.data());
          T.noalias() += (vol.d2U(Jbar) / V0) * d * d.transpose();
          Ke[k] = T;
        }
      }
    });
    if (invalid) break;
    if (!force && !K) continue;
    // Scatter by node ranges, in cell order within each: the sums do not depend on the threads.
    parallel_for(nn, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t c = first; c < last; ++c) {
        const auto& t = mesh_.cells[c];
        for (int b = 0; b < 10; ++b) {
          const auto node = static_cast<std::size_t>(t[b]);
          if (node < lo || node >= hi) continue;
          if (force) force->segment<3>(3 * node) += fe[c - first].segment<3>(3 * b);
          if (K)
            for (int a = 0; a < 10; ++a)
              K->add(blocks_[100 * c + 10 * a + b], Ke[c - first].block<3, 3>(3 * a, 3 * b));
        }
      }
    });
  }
  if (invalid) {
    for (std::size_t c = 0; c < nc && inverted_cell_ < 0; ++c) {
      const auto X = cell_positions(x, mesh_.cells[c]);
      for (int q = 0; q < 4; ++q)
        if (!((X * shape_gradients(grad_[c], q)).determinant() > 0)) {
          inverted_cell_ = static_cast<int>(c);
          break;
        }
    }
    return kInf;
  }
  if (mixed) linearisation_.keep(x, std::move(cell_volume), std::move(cell_gradient));
  double total = 0;
  for (double e : energy) total += e;
  return total;
}

}  // namespace heart::mech
