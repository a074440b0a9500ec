// The OctoMap key lattice at a resolution: cell k spans [k * res, (k + 1) * res) per axis.
// Helpers shared by the world's voxel sets and the ground truth.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace harmex::sim::detail {

/// The same rounding as octomap::OcTree::coordToKey: floor(coordinate / resolution), with
/// the division done as a multiplication by the inverse.
inline int lattice_index(double coordinate, double inv_resolution) {
  return static_cast<int>(std::floor(inv_resolution * coordinate));
}

inline Eigen::Vector3i lattice_index(const Eigen::Vector3d& p, double inv_resolution) {
  return {lattice_index(p.x(), inv_resolution), lattice_index(p.y(), inv_resolution),
          lattice_index(p.z(), inv_resolution)};
}

/// Relative tolerance (in cells) under which a solid's face counts as lying on a cell face:
/// world files give grid-aligned coordinates like 0.6 that are not exact in binary.
inline constexpr double kAlignTolerance = 1e-6;

/// The first and last cell (inclusive) overlapping [lo, hi] with positive length.
inline void overlap_range(double lo, double hi, double resolution, int& first, int& last) {
  first = static_cast<int>(std::floor(lo / resolution + kAlignTolerance));
  last = static_cast<int>(std::ceil(hi / resolution - kAlignTolerance)) - 1;
}

/// The first and last cell (inclusive) whose centre lies in [lo, hi].
inline void centre_range(double lo, double hi, double resolution, int& first, int& last) {
  first = static_cast<int>(std::ceil(lo / resolution - 0.5 - kAlignTolerance));
  last = static_cast<int>(std::floor(hi / resolution - 0.5 + kAlignTolerance));
}

}  // namespace harmex::sim::detail
