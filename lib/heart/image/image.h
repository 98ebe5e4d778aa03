#pragma once
// A 3-D image on a regular grid, placed in the patient's LPS frame in metres:
// p = origin + direction * diag(spacing) * (i, j, k). Voxel values are stored as floats
// (labels and displacement components both fit), interleaved by component, i fastest.
#include <Eigen/Core>
#include <Eigen/LU>

#include <array>
#include <cstddef>
#include <vector>

namespace heart {

enum class PixelType { UInt8, Int8, UInt16, Int16, UInt32, Int32, Float32, Float64 };

struct Image {
  std::array<int, 3> size{0, 0, 0};
  Eigen::Vector3d spacing = Eigen::Vector3d::Ones();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();  // columns: the axes' directions
  int components = 1;
  PixelType pixel = PixelType::Float32;  // how the file stores (or should store) the values
  std::vector<float> data;

  std::size_t voxels() const {
    return static_cast<std::size_t>(size[0]) * size[1] * static_cast<std::size_t>(size[2]);
  }
  std::size_t offset(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * size[1] + j) * size[0] + i;
  }
  Eigen::Vector3d index_to_point(const Eigen::Vector3d& ijk) const {
    return origin + direction * spacing.asDiagonal() * ijk;
  }
  Eigen::Vector3d point_to_index(const Eigen::Vector3d& p) const {
    return spacing.cwiseInverse().asDiagonal() * (direction.inverse() * (p - origin));
  }
};

}  // namespace heart
