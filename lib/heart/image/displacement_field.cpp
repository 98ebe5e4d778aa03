#include "heart/image/displacement_field.h"

#include <cmath>

#include "heart/core/error.h"
#include "heart/core/units.h"

namespace heart {

DisplacementField::DisplacementField(Image image, VectorFrame frame, std::string source)
    : image_(std::move(image)), source_(std::move(source)) {
  if (image_.components != 3)
    fail_input("{}: a displacement field needs 3 components per voxel, the image has {}", source_,
               image_.components);
  const float flip = frame == VectorFrame::RAS ? -1.0f : 1.0f;  // RAS -> LPS negates x and y
  for (std::size_t v = 0; v < image_.voxels(); ++v) {
    float* u = &image_.data[3 * v];
    u[0] *= flip * static_cast<float>(units::mm);
    u[1] *= flip * static_cast<float>(units::mm);
    u[2] *= static_cast<float>(units::mm);
  }
}

std::optional<Eigen::Vector3d> DisplacementField::at(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d c = image_.point_to_index(p);
  constexpr double tol = 1e-6;  // in voxels: points on the grid's faces are inside
  int i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const int n = image_.size[a];
    if (c[a] < -tol || c[a] > n - 1 + tol) return std::nullopt;
    const double x = std::clamp(c[a], 0.0, static_cast<double>(n - 1));
    i0[a] = std::min(static_cast<int>(std::floor(x)), std::max(n - 2, 0));
    f[a] = n > 1 ? x - i0[a] : 0.0;
  }
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (int corner = 0; corner < 8; ++corner) {
    int idx[3];
    double w = 1;
    for (int a = 0; a < 3; ++a) {
      const int bit = (corner >> a) & 1;
      idx[a] = std::min(i0[a] + bit, image_.size[a] - 1);
      w *= bit ? f[a] : 1 - f[a];
    }
    if (w == 0) continue;
    const float* v = &image_.data[3 * image_.offset(idx[0], idx[1], idx[2])];
    u += w * Eigen::Vector3d(v[0], v[1], v[2]);
  }
  return u;
}

Points warp_points(const DisplacementField& field, const Points& points) {
  Points out(3, points.cols());
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const auto u = field.at(points.col(i));
    if (!u) {
      const Eigen::Vector3d p = points.col(i) / units::mm;
      fail_input(
          "{}: point {} at ({:.3f}, {:.3f}, {:.3f}) mm lies outside the field's grid; "
          "the field must cover the end-diastolic mesh",
          field.source(), i, p[0], p[1], p[2]);
    }
    out.col(i) = points.col(i) + *u;
  }
  return out;
}

}  // namespace heart
