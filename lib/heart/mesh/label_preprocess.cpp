#include "heart/mesh/label_preprocess.h"

#include <vtkIdTypeArray.h>
#include <vtkImageConnectivityFilter.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>

#include "heart/core/error.h"
#include "heart/core/parallel.h"
#include "heart/image/distance_transform.h"

namespace heart {
namespace {

vtkNew<vtkImageData> to_vtk(const std::vector<unsigned char>& mask, const std::array<int, 3>& n) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(n[0], n[1], n[2]);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  std::copy(mask.begin(), mask.end(), static_cast<unsigned char*>(img->GetScalarPointer()));
  return img;
}

// Whether a neighbour (x, y, z) of voxel (i, j, k) satisfies is(x, y, z): among its 6 face
// neighbours, or its 26 with `corners`. Outside the grid a neighbour counts as `outside`.
template <class Is>
bool any_neighbour(const std::array<int, 3>& n, int i, int j, int k, bool corners, bool outside,
                   Is is) {
  for (int c = -1; c <= 1; ++c)
    for (int b = -1; b <= 1; ++b)
      for (int a = -1; a <= 1; ++a) {
        const int m = std::abs(a) + std::abs(b) + std::abs(c);
        if (m == 0 || (!corners && m != 1)) continue;
        const int x = i + a, y = j + b, z = k + c;
        if (x < 0 || y < 0 || z < 0 || x >= n[0] || y >= n[1] || z >= n[2]) {
          if (outside) return true;
          continue;
        }
        if (is(x, y, z)) return true;
      }
  return false;
}

struct Components {
  std::vector<int> rank;  // per voxel: 0 outside the mask, 1 the largest component, ...
  std::vector<vtkIdType> sizes;
  std::vector<std::array<int, 6>> extents;
};

// Face-connected components of a mask, ranked by size.
Components components(const std::vector<unsigned char>& mask, const std::array<int, 3>& n) {
  auto img = to_vtk(mask, n);
  vtkNew<vtkImageConnectivityFilter> cc;
  cc->SetInputData(img);
  cc->SetScalarRange(1, 1);
  cc->SetExtractionModeToAllRegions();
  cc->SetLabelModeToSizeRank();
  cc->SetLabelScalarTypeToInt();
  cc->GenerateRegionExtentsOn();
  cc->Update();
  Components out;
  const int* labels = static_cast<const int*>(cc->GetOutput()->GetScalarPointer());
  out.rank.assign(labels, labels + mask.size());
  const vtkIdType regions = cc->GetNumberOfExtractedRegions();
  // Sizes and extents are listed by region label order; with SizeRank the label is the rank.
  vtkIdTypeArray* sizes = cc->GetExtractedRegionSizes();
  vtkIdTypeArray* ids = cc->GetExtractedRegionLabels();
  vtkIntArray* ext = cc->GetExtractedRegionExtents();
  out.sizes.assign(regions, 0);
  out.extents.assign(regions, {});
  for (vtkIdType r = 0; r < regions; ++r) {
    const vtkIdType rank = ids->GetValue(r);
    out.sizes[rank - 1] = sizes->GetValue(r);
    for (int k = 0; k < 6; ++k) out.extents[rank - 1][k] = ext->GetComponent(r, k);
  }
  return out;
}

// The heart's long axis from a pool's voxels (their principal direction), pointing to the
// base: the end where the pool is wider. height() runs from 0 at the apex to 1 at the base
// over the extent of every labelled voxel. Positions in grid units scaled by the spacing.
struct HeartAxis {
  Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  double lo = 0, hi = 1;
  double height(const Eigen::Vector3d& p) const { return (u.dot(p) - lo) / (hi - lo); }
};

HeartAxis heart_axis(const Image& img, float pool) {
  const auto& n = img.size;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  double count = 0;
  auto position = [&](int i, int j, int k) {
    return Eigen::Vector3d(i, j, k).cwiseProduct(img.spacing).eval();
  };
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        if (img.data[img.offset(i, j, k)] == pool) {
          const Eigen::Vector3d p = position(i, j, k);
          mean += p, second += p * p.transpose(), ++count;
        }
  HeartAxis a;
  if (count < 10) return a;
  mean /= count;
  const Eigen::Matrix3d cov = second / count - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  a.u = eig.eigenvectors().col(2);
  double plo = 1e300, phi = -1e300;
  a.lo = 1e300, a.hi = -1e300;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const float v = img.data[img.offset(i, j, k)];
        if (v == 0) continue;
        const double t = a.u.dot(position(i, j, k));
        a.lo = std::min(a.lo, t), a.hi = std::max(a.hi, t);
        if (v == pool) plo = std::min(plo, t), phi = std::max(phi, t);
      }
  // Pool voxels in the lower and upper fifths of the pool's extent: the base is the fuller.
  double low = 0, high = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        if (img.data[img.offset(i, j, k)] == pool) {
          const double t = (a.u.dot(position(i, j, k)) - plo) / (phi - plo);
          low += t<0.2, high += t> 0.8;
        }
  if (low > high) a.u = -a.u, std::swap(a.lo, a.hi), a.lo = -a.lo, a.hi = -a.hi;
  return a;
}

}  // namespace

PreprocessReport preprocess_labels(Image& img, const HeartLabels& labels, const std::string& source,
                                   double rv_wall) {
  const auto& n = img.size;
  const std::size_t nv = img.voxels();
  PreprocessReport rep;
  std::size_t counts[3] = {0, 0, 0};
  for (float v : img.data) {
    if (v == labels.myocardium)
      ++counts[0];
    else if (v == labels.lv)
      ++counts[1];
    else if (v == labels.rv)
      ++counts[2];
  }
  if (!counts[0]) fail_input("{}: no voxel has the myocardium label {}", source, labels.myocardium);
  rep.has_lv = counts[1] > 0;
  rep.has_rv = counts[2] > 0;

  auto mask_of = [&](float label) {
    std::vector<unsigned char> m(nv);
    for (std::size_t v = 0; v < nv; ++v) m[v] = img.data[v] == label;
    return m;
  };
  // 1. Largest component per label.
  for (int label : {labels.myocardium, labels.lv, labels.rv}) {
    const auto c = components(mask_of(static_cast<float>(label)), n);
    for (std::size_t v = 0; v < nv; ++v)
      if (c.rank[v] > 1) img.data[v] = 0, ++rep.removed_fragment_voxels;
  }
  // 1b. No RV myocardium in the labels (ACDC-style maps): the free wall is the background
  //     within rv_wall of the RV pool, below the pool's top along the long axis (the valve
  //     openings stay open).
  if (rv_wall > 0 && rep.has_rv) {
    std::vector<unsigned char> rv(nv);
    for (std::size_t v = 0; v < nv; ++v) rv[v] = img.data[v] == labels.rv;
    const std::vector<float> d2 = squared_distance_to(rv, n, img.spacing);
    const HeartAxis axis = heart_axis(img, rep.has_lv ? labels.lv : labels.rv);
    double top = -1e300;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          if (rv[img.offset(i, j, k)])
            top = std::max(top, axis.u.dot(Eigen::Vector3d(i, j, k).cwiseProduct(img.spacing)));
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const std::size_t v = img.offset(i, j, k);
          if (img.data[v] != 0 || d2[v] > rv_wall * rv_wall) continue;
          if (axis.u.dot(Eigen::Vector3d(i, j, k).cwiseProduct(img.spacing)) > top) continue;
          img.data[v] = static_cast<float>(labels.myocardium), ++rep.rv_wall_voxels;
        }
  }
  // 2. Holes: background components away from the border.
  {
    const auto c = components(mask_of(0), n);
    std::vector<char> enclosed(c.sizes.size(), 0);
    for (std::size_t r = 0; r < c.sizes.size(); ++r) {
      const auto& e = c.extents[r];
      enclosed[r] =
          e[0] > 0 && e[2] > 0 && e[4] > 0 && e[1] < n[0] - 1 && e[3] < n[1] - 1 && e[5] < n[2] - 1;
    }
    for (std::size_t v = 0; v < nv; ++v)
      if (c.rank[v] > 0 && enclosed[c.rank[v] - 1])
        img.data[v] = static_cast<float>(labels.myocardium), ++rep.filled_hole_voxels;
  }
  // 3. Leaks: pool voxels touching the background (or the border), by patch.
  // A face neighbour of the value `what` (the grid's outside counts as background).
  auto touches = [&](int i, int j, int k, float what) {
    return any_neighbour(n, i, j, k, false, what == 0, [&](int x, int y, int z) {
      return img.data[img.offset(x, y, z)] == what;
    });
  };
  const HeartAxis axis = heart_axis(img, rep.has_lv ? labels.lv : labels.rv);
  for (const auto& [present, label, name] :
       {std::tuple{rep.has_lv, labels.lv, "LV"}, std::tuple{rep.has_rv, labels.rv, "RV"}}) {
    if (!present) continue;
    std::vector<unsigned char> contact(nv, 0);
    bool meets_myo = false;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const std::size_t v = img.offset(i, j, k);
          if (img.data[v] != label) continue;
          contact[v] = touches(i, j, k, 0);
          meets_myo = meets_myo || touches(i, j, k, static_cast<float>(labels.myocardium));
        }
    if (!meets_myo)
      fail_input("{}: the {} blood pool (label {}) never touches the myocardium", source, name,
                 label);
    const auto c = components(contact, n);
    // The valves are the two largest patches in the basal quarter of the heart (a thin wall
    // lying along the slices, at the RV's apex say, can open a larger gap elsewhere); where
    // none is basal, the two largest.
    std::vector<Eigen::Vector3d> centre(c.sizes.size(), Eigen::Vector3d::Zero());
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          if (const int r = c.rank[img.offset(i, j, k)]; r > 0)
            centre[r - 1] += Eigen::Vector3d(i, j, k).cwiseProduct(img.spacing);
    std::vector<char> keep(c.sizes.size(), 0);
    int kept = 0;
    for (std::size_t r = 0; r < c.sizes.size() && kept < 2; ++r)
      if (axis.height(centre[r] / static_cast<double>(c.sizes[r])) >= 0.75) keep[r] = 1, ++kept;
    if (kept == 0)
      for (std::size_t r = 0; r < std::min<std::size_t>(2, c.sizes.size()); ++r) keep[r] = 1;
    // Pieces of a kept opening: patches that touch it through an edge or a corner (the top
    // of an interpolated stack's opening is stepped, and falls apart into face-connected
    // pieces; sealing them would put a lid with holes over the valve).
    for (bool grew = true; grew;) {
      grew = false;
      for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
          for (int i = 0; i < n[0]; ++i) {
            const int r = c.rank[img.offset(i, j, k)];
            if (r == 0 || keep[r - 1]) continue;
            if (any_neighbour(n, i, j, k, true, false, [&](int x, int y, int z) {
                  const int q = c.rank[img.offset(x, y, z)];
                  return q > 0 && keep[q - 1];
                }))
              keep[r - 1] = 1, grew = true;
          }
    }
    for (std::size_t v = 0; v < nv; ++v)
      if (c.rank[v] > 0 && !keep[c.rank[v] - 1])
        img.data[v] = static_cast<float>(labels.myocardium), ++rep.sealed_voxels;
    for (std::size_t r = 0; r < c.sizes.size(); ++r) rep.sealed_leaks += !keep[r];
  }
  // 4. Walls one voxel thin, or closed only through an edge or a corner (as interpolated
  //    stacks leave them): background within two voxels of a pool, among the myocardium's 26
  //    neighbours but not face-adjacent to the pool (not over an opening), becomes
  //    myocardium. The wall grows outward to two voxels; cavities keep their voxels.
  auto near = [&](int i, int j, int k, float what) {
    return any_neighbour(n, i, j, k, true, false, [&](int x, int y, int z) {
      return img.data[img.offset(x, y, z)] == what;
    });
  };
  {
    std::vector<unsigned char> pool(nv);
    for (std::size_t v = 0; v < nv; ++v)
      pool[v] =
          (rep.has_lv && img.data[v] == labels.lv) || (rep.has_rv && img.data[v] == labels.rv);
    const std::vector<float> d2 = squared_distance_to(pool, n, img.spacing);
    const double h = img.spacing.minCoeff(), reach = 2.01 * h;
    std::vector<std::size_t> grow;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const std::size_t v = img.offset(i, j, k);
          if (img.data[v] != 0 || d2[v] > reach * reach) continue;
          if (near(i, j, k, static_cast<float>(labels.myocardium)) &&
              !(rep.has_lv && touches(i, j, k, static_cast<float>(labels.lv))) &&
              !(rep.has_rv && touches(i, j, k, static_cast<float>(labels.rv))))
            grow.push_back(v);
        }
    for (std::size_t v : grow) img.data[v] = static_cast<float>(labels.myocardium);
    rep.thickened_voxels = grow.size();
  }
  return rep;
}

std::vector<Eigen::Vector2d> slice_misalignment(const Image& img, int lv_label) {
  // Centroid of the LV pool in each slice (voxel units), a quadratic in k fitted through the
  // slices that hold at least 40% of its largest section (not the apex, nor a basal slice
  // whose pool is only the valve openings), and each slice's residual as its shift.
  const int nz = img.size[2];
  std::vector<Eigen::Vector2d> shift(nz, Eigen::Vector2d::Zero());
  std::vector<Eigen::Vector2d> c(nz, Eigen::Vector2d::Zero());
  std::vector<double> count(nz, 0.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < img.size[1]; ++j)
      for (int i = 0; i < img.size[0]; ++i)
        if (img.data[img.offset(i, j, k)] == lv_label) c[k] += Eigen::Vector2d(i, j), ++count[k];
  const double most = *std::max_element(count.begin(), count.end());
  std::vector<int> used;
  for (int k = 0; k < nz; ++k)
    if (count[k] >= 0.4 * most && count[k] >= 20) used.push_back(k), c[k] /= count[k];
  if (used.size() < 4) return shift;
  Eigen::MatrixXd A(used.size(), 3);
  Eigen::MatrixXd b(used.size(), 2);
  for (std::size_t r = 0; r < used.size(); ++r) {
    const double k = used[r];
    A.row(r) << 1, k, k * k;
    b.row(r) = c[used[r]].transpose();
  }
  const Eigen::MatrixXd coef = A.colPivHouseholderQr().solve(b);
  for (std::size_t r = 0; r < used.size(); ++r) {
    const double k = used[r];
    const Eigen::Vector2d fit = (Eigen::RowVector3d(1, k, k * k) * coef).transpose();
    shift[used[r]] = c[used[r]] - fit;
  }
  // Slices beyond the pool (apex, above the base) move with their nearest measured one.
  for (int k = 0; k < used.front(); ++k) shift[k] = shift[used.front()];
  for (int k = used.back() + 1; k < nz; ++k) shift[k] = shift[used.back()];
  for (std::size_t r = 0; r + 1 < used.size(); ++r)
    for (int k = used[r] + 1; k < used[r + 1]; ++k) shift[k] = shift[used[r]];
  return shift;
}

Image resample_labels(const Image& img, double spacing,
                      const std::vector<Eigen::Vector2d>& slice_shift) {
  if (!(spacing > 0)) fail_input("--resample must be positive");
  // Shape-based interpolation (Raya and Udupa 1990): each label's signed distance on the
  // source grid, interpolated trilinearly, and at each new voxel the label whose distance is
  // largest. Between slices 8 mm apart a boundary moves linearly from one slice's contour to
  // the next, where nearest-neighbour resampling would keep 8 mm steps.
  std::vector<float> values;
  for (float v : img.data)
    if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
  std::sort(values.begin(), values.end());
  const double limit = 4 * img.spacing.maxCoeff();
  std::vector<std::vector<float>> phi;
  for (float value : values) {
    std::vector<unsigned char> mask(img.voxels());
    for (std::size_t v = 0; v < img.voxels(); ++v) mask[v] = img.data[v] == value;
    phi.push_back(signed_distance(mask, img.size, img.spacing, limit));
  }
  Image out = img;
  out.spacing = Eigen::Vector3d::Constant(spacing);
  for (int a = 0; a < 3; ++a)
    out.size[a] =
        static_cast<int>(std::floor((img.size[a] - 1) * img.spacing[a] / spacing + 1e-9)) + 1;
  out.data.assign(out.voxels(), 0.0f);
  const auto& n = img.size;
  parallel_for(
      static_cast<std::size_t>(out.size[2]),
      [&](std::size_t k0, std::size_t k1) {
        for (int k = static_cast<int>(k0); k < static_cast<int>(k1); ++k)
          for (int j = 0; j < out.size[1]; ++j)
            for (int i = 0; i < out.size[0]; ++i) {
              const double u[3] = {i * spacing / img.spacing[0], j * spacing / img.spacing[1],
                                   k * spacing / img.spacing[2]};
              int lo[3];
              double t[3];
              for (int a = 0; a < 3; ++a) {
                lo[a] = std::min(static_cast<int>(std::floor(u[a])), std::max(n[a] - 2, 0));
                t[a] = n[a] > 1 ? u[a] - lo[a] : 0;
              }
              float best_value = values.front();
              double best = -1e300;
              // Bilinear within each of the two slices (each at its own shift), linear between.
              struct Corner {
                std::size_t offset;
                double w;
              };
              Corner corners[8];
              for (int s2 = 0; s2 < 2; ++s2) {
                const int d = std::min(lo[2] + s2, n[2] - 1);
                const double wz = s2 ? t[2] : 1 - t[2];
                const Eigen::Vector2d sh =
                    slice_shift.empty() ? Eigen::Vector2d::Zero() : slice_shift[d];
                int l2[2];
                double t2[2];
                for (int a = 0; a < 2; ++a) {
                  const double v = std::clamp(u[a] + sh[a], 0.0, n[a] - 1.0);
                  l2[a] = std::min(static_cast<int>(std::floor(v)), std::max(n[a] - 2, 0));
                  t2[a] = n[a] > 1 ? v - l2[a] : 0;
                }
                for (int c = 0; c < 4; ++c) {
                  const int a = std::min(l2[0] + (c & 1), n[0] - 1),
                            b = std::min(l2[1] + ((c >> 1) & 1), n[1] - 1);
                  corners[4 * s2 + c] = {img.offset(a, b, d), wz * ((c & 1) ? t2[0] : 1 - t2[0]) *
                                                                  ((c & 2) ? t2[1] : 1 - t2[1])};
                }
              }
              for (std::size_t l = 0; l < values.size(); ++l) {
                double f = 0;
                for (const Corner& c : corners) f += c.w * phi[l][c.offset];
                if (f > best) best = f, best_value = values[l];
              }
              out.data[out.offset(i, j, k)] = best_value;
            }
      },
      1);
  return out;
}

}  // namespace heart
