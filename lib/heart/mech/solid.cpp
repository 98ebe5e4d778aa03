#include "heart/mech/solid.h"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "heart/core/error.h"
#include "heart/core/parallel.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart::mech {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TetGeometry reference_geometry(const Eigen::Matrix<double, 3, 4>& X, std::size_t cell) {
  const TetGeometry g = tet_geometry(X);
  if (!(g.volume > 0))
    fail_input("cell {} is inverted or degenerate (volume {} m^3)", cell, g.volume);
  return g;
}

std::vector<Eigen::Matrix3d> fibre_frames(const TetMesh& mesh, const std::string& source,
                                          FibreSampling sampling, bool need_sheet) {
  const bool points = sampling == FibreSampling::points;
  const int per_cell = points ? 4 : 1;
  const char* fibre_name = points ? "fibre_points" : "fibre";
  const char* sheet_name = points ? "sheet_points" : "sheet";
  const auto& f = require_array(mesh.cell_data, fibre_name, 3 * per_cell, mesh.tets.size(), source);
  const DataArray* sheet = nullptr;
  if (need_sheet || mesh.cell_data.count(sheet_name))
    sheet = &require_array(mesh.cell_data, sheet_name, 3 * per_cell, mesh.tets.size(), source);
  std::vector<Eigen::Matrix3d> frames(mesh.tets.size() * per_cell);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    auto where = [&] {
      return points ? fmt::format("cell {}, point {}", k / 4, k % 4) : fmt::format("cell {}", k);
    };
    const Eigen::Vector3d a(f.values[3 * k], f.values[3 * k + 1], f.values[3 * k + 2]);
    if (!(a.norm() > 0)) fail_input("{}: {} of {} is zero", source, fibre_name, where());
    const Eigen::Vector3d e = a.normalized();
    Eigen::Vector3d s = e.unitOrthogonal();
    if (sheet) {
      // The sheet made orthogonal to the fibre (Gram-Schmidt).
      const Eigen::Vector3d b(sheet->values[3 * k], sheet->values[3 * k + 1],
                              sheet->values[3 * k + 2]);
      const Eigen::Vector3d o = b - b.dot(e) * e;
      if (!(o.norm() > 1e-6 * b.norm()) || !(b.norm() > 0))
        fail_input("{}: {} of {} is zero or along the fibre", source, sheet_name, where());
      s = o.normalized();
    }
    frames[k].row(0) = e;
    frames[k].row(1) = s;
    frames[k].row(2) = e.cross(s);
  }
  return frames;
}

Solid::Solid(const TetMesh& mesh, std::shared_ptr<const IsochoricLaw> law,
             std::vector<Eigen::Matrix3d> frames, const SolidOptions& options)
    : mesh_(mesh), law_(std::move(law)), frames_(std::move(frames)), options_(options) {
  const std::size_t nc = mesh.tets.size();
  const int nn = nodes();
  if (!(options.bulk_modulus > 0)) fail_input("the bulk modulus K must be positive");
  if (law_->needs_frame() && frames_.size() != nc)
    fail_input("the material needs a fibre frame per cell ({} cells, {} frames)", nc,
               frames_.size());
  grad_.resize(nc);
  volume_.resize(nc);
  node_volume_.assign(nn, 0.0);
  active_.assign(nc, 0.0);
  for (std::size_t c = 0; c < nc; ++c) {
    const TetGeometry g = reference_geometry(cell_positions(mesh.points, mesh.tets[c]), c);
    grad_[c] = g.grad;
    volume_[c] = g.volume;
    const double V = g.volume;
    for (int a : mesh.tets[c]) node_volume_[a] += V / 4;
  }
  // Node -> cells, and each node's patch.
  cell_ptr_.assign(nn + 1, 0);
  for (const auto& t : mesh.tets)
    for (int a : t) ++cell_ptr_[a + 1];
  for (int n = 0; n < nn; ++n) cell_ptr_[n + 1] += cell_ptr_[n];
  cells_.resize(cell_ptr_[nn]);
  std::vector<int> fill(cell_ptr_.begin(), cell_ptr_.end() - 1);
  for (std::size_t c = 0; c < nc; ++c)
    for (int a : mesh.tets[c]) cells_[fill[a]++] = static_cast<int>(c);
  patch_ptr_.assign(1, 0);
  cell_slots_.resize(4 * cells_.size());
  for (int n = 0; n < nn; ++n) {
    std::vector<int> p;
    for (int k = cell_ptr_[n]; k < cell_ptr_[n + 1]; ++k)
      for (int a : mesh.tets[cells_[k]]) p.push_back(a);
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
    for (int k = cell_ptr_[n]; k < cell_ptr_[n + 1]; ++k)
      for (int i = 0; i < 4; ++i)
        cell_slots_[4 * k + i] = static_cast<int>(
            std::lower_bound(p.begin(), p.end(), mesh.tets[cells_[k]][i]) - p.begin());
    patch_.insert(patch_.end(), p.begin(), p.end());
    patch_ptr_.push_back(static_cast<int>(patch_.size()));
  }
}

void Solid::set_active_tension(std::vector<double> Ta) {
  if (Ta.size() != mesh_.tets.size())
    fail_input("active tension: {} values for {} cells", Ta.size(), mesh_.tets.size());
  if (frames_.size() != mesh_.tets.size()) fail_input("an active tension needs the cell fibres");
  active_ = std::move(Ta);
}

Eigen::Vector3d Solid::cell_centre(int cell) const {
  return cell_positions(mesh_.points, mesh_.tets[cell]).rowwise().mean();
}

Eigen::Matrix3d Solid::deformation_gradient(const Points& x, std::size_t c) const {
  return cell_positions(x, mesh_.tets[c]) * grad_[c];
}

void Solid::set_fibre_stress(const FibreStress* law) {
  if (law && frames_.size() != mesh_.tets.size())
    fail_input("an active fibre stress needs the cell fibres");
  fibre_stress_ = law;
}

void Solid::set_viscosity(double eta, double dt, const Points& x_n) {
  set_viscosity(eta, dt, x_n, x_n, 1, 0);
}

void Solid::set_viscosity(double eta, double dt, const Points& x_n, const Points& x_prev,
                          double w_n, double w_prev) {
  viscosity_ = eta > 0 ? eta / dt : 0;
  strain_n_.clear();
  if (viscosity_ == 0) return;
  strain_n_.resize(mesh_.tets.size());
  auto strain = [&](const Points& x, std::size_t c) -> Sym6 {
    const Eigen::Matrix3d F = deformation_gradient(x, c);
    return to_voigt(0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity()));
  };
  for (std::size_t c = 0; c < mesh_.tets.size(); ++c) {
    strain_n_[c] = strain(x_n, c);
    if (w_prev != 0) strain_n_[c] = w_n * strain_n_[c] + w_prev * strain(x_prev, c);
  }
}

std::vector<double> Solid::fibre_strains(const Points& x) const {
  if (frames_.size() != mesh_.tets.size()) fail_input("fibre strains need the cell fibres");
  std::vector<double> e(mesh_.tets.size());
  for (std::size_t c = 0; c < mesh_.tets.size(); ++c) {
    const Eigen::Vector3d f = deformation_gradient(x, c) * frames_[c].row(0).transpose();
    e[c] = 0.5 * (f.squaredNorm() - 1);
  }
  return e;
}

double Solid::stored_energy(const Points& x) const {
  const bool nodal = options_.volume == VolumeTreatment::nodal;
  const double ew = nodal ? options_.element_fraction : 1.0, nw = nodal ? 1 - ew : 0.0;
  const Volumetric vol{options_.bulk_modulus, options_.volumetric};
  static const Eigen::Matrix3d kNoFrame = Eigen::Matrix3d::Identity();
  std::vector<double> vn(nodal ? nodes() : 0, 0.0);
  double energy = 0;
  for (std::size_t c = 0; c < mesh_.tets.size(); ++c) {
    const Eigen::Matrix3d F = deformation_gradient(x, c);
    const double J = F.determinant();
    if (!(J > 0)) return kInf;
    Sym6 S;
    const double W = isochoric_response(*law_, F.transpose() * F,
                                        frames_.empty() ? kNoFrame : frames_[c], &S, nullptr);
    energy += volume_[c] * (W + ew * vol.U(J));
    if (nodal)
      for (int a : mesh_.tets[c]) vn[a] += J * volume_[c] / 4;
  }
  for (std::size_t n = 0; n < vn.size(); ++n)
    energy += nw * node_volume_[n] * vol.U(vn[n] / node_volume_[n]);
  return energy;
}

double Solid::viscous_dissipation(const Points& x) const {
  if (viscosity_ == 0) return 0;
  double d = 0;
  for (std::size_t c = 0; c < mesh_.tets.size(); ++c) {
    const Eigen::Matrix3d F = deformation_gradient(x, c);
    const Sym6 dE =
        to_voigt(0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity())) - strain_n_[c];
    d += volume_[c] * viscosity_ * dE.dot(voigt_weights().cwiseProduct(dE));
  }
  return d;
}

void Solid::add_pattern(BlockPattern& pattern) const {
  for (const auto& t : mesh_.tets) pattern.couple_all(t.data(), 4);
  if (options_.volume == VolumeTreatment::nodal)
    for (int n = 0; n < nodes(); ++n)
      pattern.couple_patch(&patch_[patch_ptr_[n]], patch_ptr_[n + 1] - patch_ptr_[n]);
}

void Solid::cache_blocks(const BlockMatrix& K) const {
  if (cached_for_ == K.pattern_id()) return;
  element_slots_.resize(144 * mesh_.tets.size());
  for (std::size_t c = 0; c < mesh_.tets.size(); ++c)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const int k = K.block(mesh_.tets[c][a], mesh_.tets[c][b]);
        if (k < 0) fail_runtime("Solid: a cell's block outside the matrix's pattern");
        const int* slots = K.slots(k);
        // Entry (3 a + i, 3 b + j) of the column-major tangent.
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            element_slots_[144 * c + 36 * b + 12 * j + 3 * a + i] = slots[3 * i + j];
      }
  patch_blocks_.clear();
  if (options_.volume == VolumeTreatment::nodal)
    for (int n = 0; n < nodes(); ++n)
      for (int i = patch_ptr_[n]; i < patch_ptr_[n + 1]; ++i)
        for (int j = patch_ptr_[n]; j < patch_ptr_[n + 1]; ++j)
          patch_blocks_.push_back(K.block(patch_[i], patch_[j]));
  cached_for_ = K.pattern_id();
}

void Solid::linearised_pressures(const Points& x, std::vector<double>& cell,
                                 std::vector<double>& node) const {
  const std::size_t nc = mesh_.tets.size();
  const bool nodal = options_.volume == VolumeTreatment::nodal;
  const double ew = nodal ? options_.element_fraction : 1.0, nw = nodal ? 1 - ew : 0.0;
  const Volumetric vol{options_.bulk_modulus, options_.volumetric};
  std::vector<double> v(nc);
  parallel_for(nc, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) v[c] = linearisation_.volume(c, mesh_.tets[c], x);
  });
  cell.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) cell[c] = ew * vol.dU(v[c] / volume_[c]);
  node.assign(nodal ? nodes() : 0, 0.0);
  if (!nodal) return;
  for (std::size_t c = 0; c < nc; ++c)
    for (int a : mesh_.tets[c]) node[a] += v[c] / 4;
  for (std::size_t n = 0; n < node.size(); ++n) node[n] = nw * vol.dU(node[n] / node_volume_[n]);
}

double Solid::evaluate(const Points& x, Eigen::VectorXd* force, BlockMatrix* K,
                       double active_scale) const {
  const std::size_t nc = mesh_.tets.size();
  const int nn = nodes();
  if (K) cache_blocks(*K);
  const bool nodal = options_.volume == VolumeTreatment::nodal;
  // Weights of the element and nodal volumetric energies.
  const double ew = nodal ? options_.element_fraction : 1.0, nw = nodal ? 1 - ew : 0.0;
  const Volumetric vol{options_.bulk_modulus, options_.volumetric};
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  std::atomic<bool> invalid{false};
  inverted_cell_ = -1;
  auto fail = [&]() {
    for (std::size_t c = 0; c < nc && inverted_cell_ < 0; ++c)
      if (!(deformation_gradient(x, c).determinant() > 0)) inverted_cell_ = static_cast<int>(c);
    return kInf;
  };
  // The nodal Jacobians first (a cheap pass over the cells), so that the main pass can put
  // the nodal volumetric forces and their geometric stiffness into each cell's own force and
  // tangent: one scatter per cell.
  double energy = 0;
  std::vector<double> vn(nodal ? nn : 0, 0.0), dU(nodal ? nn : 0, 0.0);
  if (nodal) {
    cell_energy_.resize(nc);  // the cells' current volumes, for now
    parallel_for(nc, [&](std::size_t begin, std::size_t end) {
      for (std::size_t c = begin; c < end; ++c)
        cell_energy_[c] = deformation_gradient(x, c).determinant() * volume_[c];
    });
    for (std::size_t c = 0; c < nc; ++c)
      for (int a : mesh_.tets[c]) vn[a] += cell_energy_[c] / 4;
    for (int n = 0; n < nn; ++n) {
      const double Jn = vn[n] / node_volume_[n];
      if (!(Jn > 0)) return fail();
      energy += nw * node_volume_[n] * vol.U(Jn);
      dU[n] = nw * vol.dU(Jn);
    }
  }
  // The tangent's pressures: the mixed iterate's, once a linearisation is held; else the
  // current ones (as the forces').
  const bool mixed = K && options_.pressure == PressureIterate::mixed;
  const bool linearised = mixed && linearisation_.holds(x);
  std::vector<double> linear_cell, linear_node;
  if (linearised) linearised_pressures(x, linear_cell, linear_node);
  // Per cell, into per-cell buffers (so that the sums do not depend on the number of threads).
  // dv_a = dv_e/dx_a = v_e F^-T g_a (for the nodal patch terms), and v_e (both kept for the
  // next tangent's linearisation).
  std::vector<Eigen::Matrix<double, 3, 4>> dv(K && (nodal || mixed) ? nc : 0);
  std::vector<double> cell_volume(mixed ? nc : 0);
  cell_energy_.resize(nc);
  if (force) cell_force_.resize(nc);
  if (K) cell_tangent_.resize(nc);
  parallel_for(nc, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      if (invalid.load(std::memory_order_relaxed)) return;
      const Eigen::Matrix3d F = deformation_gradient(x, c);
      const double J = F.determinant();
      if (!(J > 0)) {
        invalid = true;
        continue;
      }
      const double v = J * volume_[c];
      const Eigen::Matrix<double, 3, 4> dvc = v * F.inverse().transpose() * grad_[c].transpose();
      if (!dv.empty()) dv[c] = dvc;
      if (mixed) cell_volume[c] = v;
      // Isochoric passive part and active stress.
      const Eigen::Matrix3d C = F.transpose() * F;
      static const Eigen::Matrix3d kNoFrame = Eigen::Matrix3d::Identity();
      const Eigen::Matrix3d& R = frames_.empty() ? kNoFrame : frames_[c];
      Sym6 S;
      Tangent6 CC;
      const double W = isochoric_response(*law_, C, R, &S, K ? &CC : nullptr);
      if (!std::isfinite(W)) {
        invalid = true;
        continue;
      }
      double We = W;
      const double Ta = active_scale * active_[c];
      if (Ta != 0 || fibre_stress_) {
        const Eigen::Vector3d f0 = R.row(0).transpose();
        const Sym6 a = to_voigt(f0 * f0.transpose());
        const double e1d = 0.5 * (f0.dot(C * f0) - 1);
        We += Ta * e1d;
        S += Ta * a;
        if (fibre_stress_) {
          double sigma = 0, dsigma = 0;
          fibre_stress_->stress(static_cast<int>(c), e1d, sigma, dsigma);
          S += sigma * a;
          if (K) CC += dsigma * a * a.transpose();
        }
      }
      if (viscosity_ > 0) {
        const Sym6 dE = to_voigt(0.5 * (C - I3)) - strain_n_[c];
        We += 0.5 * viscosity_ * dE.dot(voigt_weights().cwiseProduct(dE));
        S += viscosity_ * dE;
        if (K) CC.diagonal() += viscosity_ * voigt_weights().cwiseInverse();
      }
      We += ew * vol.U(J);
      cell_energy_[c] = volume_[c] * We;
      if (!force && !K) continue;
      // Volumetric pressure on the cell: its own share and its nodes' mean (nodal).
      const auto& t = mesh_.tets[c];
      const double w =
          ew * vol.dU(J) + (nodal ? 0.25 * (dU[t[0]] + dU[t[1]] + dU[t[2]] + dU[t[3]]) : 0.0);
      // B (6 x 12): dE_eng = B dx.
      const Eigen::Matrix<double, 4, 3>& g = grad_[c];
      Eigen::Matrix<double, 6, 12> B;
      for (int a = 0; a < 4; ++a) B.block<6, 3>(0, 3 * a) = strain_rows(F, g.row(a).transpose());
      const double V0 = volume_[c];
      if (force) {
        Eigen::Matrix<double, 12, 1>& fe = cell_force_[c];
        fe = V0 * B.transpose() * S;
        for (int a = 0; a < 4; ++a) fe.segment<3>(3 * a) += w * dvc.col(a);
      }
      if (K) {
        Eigen::Matrix<double, 12, 12>& Ke = cell_tangent_[c];
        // Fixed-size lazy products: Eigen's default sends these sizes through its blocked
        // GEMM, several times slower here.
        const Eigen::Matrix<double, 6, 12> CB = (V0 * CC).lazyProduct(B);
        Ke.noalias() = B.transpose().lazyProduct(CB);
        const Eigen::Matrix3d Sm = from_voigt(S);
        const Eigen::Matrix4d G = V0 * (g * Sm).lazyProduct(g.transpose());
        const double d2 = ew * vol.d2U(J) / V0;
        const double p =
            !linearised ? w
                        : linear_cell[c] + (nodal ? 0.25 * (linear_node[t[0]] + linear_node[t[1]] +
                                                            linear_node[t[2]] + linear_node[t[3]])
                                                  : 0.0);
        // The element's own U'' / V0 d_a d_b' and the pressure's U' v (a_a a_b' - a_b a_a'),
        // a_a = F^-T g_a = d_a / v (column a of A): (d2 v^2 + p v) A A' as one outer product
        // of the 12-vector, less p v a_b a_a' per block; and the geometric stiffness of S,
        // V0 (g_a' S g_b) I.
        const Eigen::Matrix<double, 3, 4> A = dvc / v;
        const Eigen::Map<const Eigen::Matrix<double, 12, 1>> a12(A.data());
        Ke.noalias() += ((d2 * v + p) * v) * a12 * a12.transpose();
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            auto block = Ke.block<3, 3>(3 * a, 3 * b);
            block.noalias() -= (p * v) * A.col(b) * A.col(a).transpose();
            block.diagonal().array() += G(a, b);
          }
      }
    }
  });
  if (invalid) return fail();
  for (std::size_t c = 0; c < nc; ++c) energy += cell_energy_[c];
  // Scatter, in parallel by node ranges: each thread owns the forces of its nodes and the
  // matrix columns of its nodes, and adds to them in cell order, as one thread would.
  if (force || K)
    parallel_for(nn, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t c = 0; c < nc; ++c) {
        const auto& t = mesh_.tets[c];
        for (int b = 0; b < 4; ++b) {
          const auto node = static_cast<std::size_t>(t[b]);
          if (node < lo || node >= hi) continue;
          if (force) force->segment<3>(3 * t[b]) += cell_force_[c].segment<3>(3 * b);
          if (K) K->add_at(&element_slots_[144 * c + 36 * b], cell_tangent_[c].data() + 36 * b, 36);
        }
      }
    });
  if (nodal && K) {
    // sum_n U''(J_n) / V_n (dv_n/dx)(dv_n/dx)' over each node's patch, as patch terms.
    PatchTerms& terms = K->new_patch_terms();
    terms.count = nn;
    terms.ptr = patch_ptr_.data();
    terms.node = patch_.data();
    terms.blocks = patch_blocks_.data();
    terms.g.assign(patch_.size(), Eigen::Vector3d::Zero());
    terms.s.resize(nn);
    parallel_for(nn, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t n = lo; n < hi; ++n) {
        Eigen::Vector3d* gn = &terms.g[patch_ptr_[n]];
        for (int k = cell_ptr_[n]; k < cell_ptr_[n + 1]; ++k)
          for (int i = 0; i < 4; ++i) gn[cell_slots_[4 * k + i]] += 0.25 * dv[cells_[k]].col(i);
        terms.s[n] = nw * vol.d2U(vn[n] / node_volume_[n]) / node_volume_[n];
      }
    });
  }
  if (mixed) linearisation_.keep(x, std::move(cell_volume), std::move(dv));
  return energy;
}

}  // namespace heart::mech
