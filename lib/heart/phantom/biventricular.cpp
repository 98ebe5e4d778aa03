#include "heart/phantom/biventricular.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include "heart/core/error.h"

namespace heart::phantom {

int Labels::of(Tissue t) const {
  switch (t) {
    case Tissue::Myocardium:
      return myocardium;
    case Tissue::LVBlood:
      return lv;
    case Tissue::RVBlood:
      return rv;
    default:
      return 0;
  }
}

namespace {
inline double q(double x, double y, double z, double ax, double ay, double c) {
  return (x * x) / (ax * ax) + (y * y) / (ay * ay) + (z * z) / (c * c);
}
}  // namespace

Tissue BiventricularShape::at(const Eigen::Vector3d& p0) const {
  const Eigen::Vector3d p = p0 / scale;
  const double x = p.x(), y = p.y(), z = p.z();
  const double top = open_base ? base_z : base_z + cap;
  if (z > top) return Tissue::Background;
  const bool in_lv_epi = q(x, y, z, lv_epi_rs, lv_epi_rs, lv_epi_rl) <= 1;
  const bool in_rv_epi = q(x - rv_x, y, z, rv_ax + rv_wall, rv_ay + rv_wall, rv_c + rv_wall) <= 1;
  if (!in_lv_epi && !in_rv_epi) return Tissue::Background;
  const bool in_rv_pool = !in_lv_epi && q(x - rv_x, y, z, rv_ax, rv_ay, rv_c) <= 1;
  // Valve channels through the basal cap, or openings in the basal plate.
  const double plate_bottom = open_base ? base_z - plate : base_z - 2e-3;
  if (z >= plate_bottom) {
    for (const Valve& v : valves)
      if ((Eigen::Vector2d(x, y) - v.centre).norm() <= v.radius) return v.pool;
    if (open_base) {
      // Without an RV wall there is no RV plate either: the pool is open at the base.
      if (rv_wall == 0 && in_rv_pool) return Tissue::RVBlood;
      return Tissue::Myocardium;
    }
  }
  if (z <= base_z) {
    if (q(x, y, z, lv_endo_rs, lv_endo_rs, lv_endo_rl) <= 1) return Tissue::LVBlood;
    if (in_rv_pool) return Tissue::RVBlood;
  }
  return Tissue::Myocardium;
}

BiventricularShape segmentation_like(double rv_wall) {
  BiventricularShape s;
  s.open_base = true;
  s.rv_wall = rv_wall;
  // The aortic opening moved against the mitral one: centres 0.9 of the radii's sum apart,
  // so the two discs overlap in a waist 7.9 mm wide.
  const Eigen::Vector2d m = s.valves[0].centre, a = s.valves[1].centre;
  s.valves[1].centre = m + 0.9 * (s.valves[0].radius + s.valves[1].radius) * (a - m).normalized();
  return s;
}

BiventricularVolumes volumes(const BiventricularShape& s, double step) {
  const double h = step;
  const double sc = s.scale;
  const double x0 = -s.lv_epi_rs * sc, x1 = (s.rv_x + s.rv_ax + s.rv_wall) * sc;
  const double y0 = -std::max(s.lv_epi_rs, s.rv_ay + s.rv_wall) * sc, y1 = -y0;
  const double z0 = -s.lv_epi_rl * sc, z1 = (s.base_z + (s.open_base ? 0 : s.cap)) * sc;
  BiventricularVolumes v;
  const double dv = h * h * h;
  for (double z = z0 + h / 2; z < z1; z += h)
    for (double y = y0 + h / 2; y < y1; y += h)
      for (double x = x0 + h / 2; x < x1; x += h) switch (s.at({x, y, z})) {
          case Tissue::LVBlood:
            v.lv += dv;
            break;
          case Tissue::RVBlood:
            v.rv += dv;
            break;
          case Tissue::Myocardium:
            v.myocardium += dv;
            break;
          default:
            break;
        }
  return v;
}

Image biventricular_image(const BiventricularShape& s, const Labels& labels,
                          const Eigen::Vector3d& spacing, const Eigen::Matrix3d& direction,
                          double slice_shift, unsigned seed) {
  for (int a = 0; a < 3; ++a)
    if (!(spacing[a] > 0)) fail_input("voxel spacing must be positive");
  if (!(slice_shift >= 0)) fail_input("the slice shift must not be negative");
  Image img;
  img.spacing = spacing;
  img.direction = direction;
  img.pixel = PixelType::UInt8;
  // Bounding box of the heart in the grid's frame, with a margin of three voxels.
  const double sc = s.scale;
  const double top = (s.base_z + (s.open_base ? 0 : s.cap)) * sc;
  const Eigen::Vector3d lo(-s.lv_epi_rs * sc, -std::max(s.lv_epi_rs, s.rv_ay + s.rv_wall) * sc,
                           -s.lv_epi_rl * sc);
  const Eigen::Vector3d hi((s.rv_x + s.rv_ax + s.rv_wall) * sc, -lo.y(), top);
  Eigen::Vector3d glo = Eigen::Vector3d::Constant(1e9), ghi = -glo;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                                 c & 4 ? hi.z() : lo.z());
    const Eigen::Vector3d g = direction.transpose() * corner;
    glo = glo.cwiseMin(g);
    ghi = ghi.cwiseMax(g);
  }
  glo -= 3 * spacing;
  ghi += 3 * spacing;
  if (s.open_base && direction.isIdentity(1e-12)) {
    // A slice centred in the basal plate, as a stack that ends at the base has one.
    const double centre = (s.base_z - s.plate / 2) * sc;
    glo.z() -= spacing.z() - std::fmod(centre - glo.z(), spacing.z());
  }
  img.origin = direction * glo;
  for (int a = 0; a < 3; ++a)
    img.size[a] = static_cast<int>(std::ceil((ghi[a] - glo[a]) / spacing[a])) + 1;
  // Per-slice in-plane offsets: a small linear congruential generator, the same on every
  // platform (std::uniform_real_distribution is not).
  std::vector<Eigen::Vector3d> shift(img.size[2], Eigen::Vector3d::Zero());
  std::uint64_t state = seed;
  auto uniform = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0 * 2 - 1;  // [-1, 1)
  };
  if (slice_shift > 0)
    for (auto& d : shift) {
      d.x() = slice_shift * uniform();
      d.y() = slice_shift * uniform();
    }
  img.data.resize(img.voxels());
  for (int k = 0; k < img.size[2]; ++k)
    for (int j = 0; j < img.size[1]; ++j)
      for (int i = 0; i < img.size[0]; ++i)
        img.data[img.offset(i, j, k)] = static_cast<float>(
            labels.of(s.at(img.index_to_point(Eigen::Vector3d(i, j, k)) + direction * shift[k])));
  return img;
}

}  // namespace heart::phantom
