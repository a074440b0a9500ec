// Ground truth for measuring exploration (paper section VII-A, Table I "Explored"): the
// world rasterised on the map's own lattice, OctoMap's key grid at resolution_m (cell k
// spans [k * res, (k + 1) * res) per axis), inside the bounds (cells whose centre lies in
// them). Solid cells overlap a solid's volume (for meshes: a triangle passes through
// them); reachable free cells are flood-filled from the start cell with 6-connectivity
// (4 within the start's z layer in 2D mode); the observable surface is the solid cells
// 6-adjacent (4 in 2D) to a reachable free cell. Exploration is complete when the map
// holds every surface cell occupied and every reachable cell free.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "harmex/map/occupancy_map.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::sim {

/// How much of the ground truth a map has seen.
struct Coverage {
  double surface_fraction = 0.0;  ///< explored_surface_fraction: surface held occupied
  double volume_fraction = 0.0;   ///< explored_volume_fraction: reachable cells held free
  std::size_t surface_cells = 0;
  std::size_t surface_seen = 0;
  std::size_t free_cells = 0;
  std::size_t free_seen = 0;
};

class GroundTruth {
 public:
  /// Cell flags.
  static constexpr std::uint8_t kSolid = 1;
  static constexpr std::uint8_t kReachable = 2;
  static constexpr std::uint8_t kSurface = 4;

  /// Rasterises the world at its resolution_m. Throws InvalidArgument if the grid is too
  /// large (over kMaxCells) or the start's cell overlaps a solid.
  explicit GroundTruth(const World& world);
  static GroundTruth build(const World& world) { return GroundTruth(world); }
  static constexpr std::size_t kMaxCells = std::size_t{1} << 27;

  /// Fractions of the surface held occupied and of the reachable cells held free. The map
  /// must have the world's resolution (InvalidArgument otherwise). A fraction whose
  /// denominator is 0 is 1 (nothing to see). Walks the map's leaves inside the bounds
  /// once, so it costs O(known cells in the bounds), not a tree search per cell.
  Coverage coverage(const map::OccupancyMap& map) const;

  /// Surface cell centres the map does not hold occupied (to show what was missed).
  std::vector<Eigen::Vector3d> unseen_surface(const map::OccupancyMap& map) const;

  /// Cells inside a solid that the map holds free (a beam cleared a wall's voxel); same
  /// resolution rule and walk as coverage().
  std::size_t solid_cells_held_free(const map::OccupancyMap& map) const;

  double resolution_m() const { return resolution_m_; }
  /// Lattice index of the first cell; cell (i, j, k) of the grid is lattice min_index + ijk.
  const Eigen::Vector3i& min_index() const { return min_index_; }
  const Eigen::Vector3i& dims() const { return dims_; }
  std::size_t num_cells() const { return flags_.size(); }
  /// The box the grid's cells cover.
  Eigen::AlignedBox3d grid_box() const;
  bool is_2d() const { return is_2d_; }
  /// Lattice index of the start cell.
  const Eigen::Vector3i& start_index() const { return start_index_; }

  std::size_t solid_cells() const { return solid_cells_; }
  std::size_t reachable_cells() const { return reachable_cells_; }
  std::size_t surface_cells() const { return surface_cells_; }
  double reachable_volume_m3() const;

  /// Flags of the cell with lattice index k (0 outside the grid).
  std::uint8_t flags(const Eigen::Vector3i& lattice_index) const;
  /// Lattice index of the cell holding p (same rounding as OctoMap's coordToKey).
  Eigen::Vector3i index_of(const Eigen::Vector3d& p) const;
  Eigen::Vector3d center(const Eigen::Vector3i& lattice_index) const;

 private:
  bool in_grid(const Eigen::Vector3i& ijk) const;
  std::size_t linear(const Eigen::Vector3i& ijk) const {
    return (static_cast<std::size_t>(ijk.z()) * dims_.y() + ijk.y()) * dims_.x() + ijk.x();
  }
  template <typename Visit>
  void visit_known(const map::OccupancyMap& map, Visit&& visit) const;

  double resolution_m_ = 0.2;
  Eigen::Vector3i min_index_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i start_index_ = Eigen::Vector3i::Zero();
  bool is_2d_ = false;
  std::vector<std::uint8_t> flags_;
  std::size_t solid_cells_ = 0;
  std::size_t reachable_cells_ = 0;
  std::size_t surface_cells_ = 0;
};

}  // namespace harmex::sim
