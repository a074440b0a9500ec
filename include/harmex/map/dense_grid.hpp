// The regular voxel grid the finite-difference solver works on (paper section VI): the
// octree resampled over a bounding box at its own resolution or a coarser one (2^k).
// Cells outside the box read as occupied, so a user box confines exploration.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "harmex/map/grid_geometry.hpp"
#include "harmex/map/occupancy_map.hpp"

namespace harmex::map {

/// Cell states over a GridGeometry (whose indexing and point maps it is).
class DenseGrid : public GridGeometry {
 public:
  DenseGrid() = default;
  /// A grid of dims cells of edge cell_m whose first cell's min corner is origin_m. Throws
  /// InvalidArgument for bad geometry.
  DenseGrid(const Eigen::Vector3i& dims, const Eigen::Vector3d& origin_m, double cell_m,
            CellState fill = CellState::kUnknown);

  const GridGeometry& geometry() const { return *this; }

  /// State of a cell; anything outside the grid is a wall (occupied).
  CellState state(int x, int y, int z) const {
    return contains(x, y, z) ? cells_[linear(x, y, z)] : CellState::kOccupied;
  }
  CellState state(const CellIndex& c) const { return state(c.x(), c.y(), c.z()); }
  CellState state(std::size_t i) const { return cells_[i]; }
  void set(const CellIndex& c, CellState s) { cells_[linear(c)] = s; }
  void set(std::size_t i, CellState s) { cells_[i] = s; }

  std::size_t count(CellState s) const;
  const std::vector<CellState>& cells() const { return cells_; }

 private:
  std::vector<CellState> cells_;
};

/// How to resample the octree into a grid.
struct GridParams {
  int coarsen_levels = 0;  ///< cell edge = resolution * 2^coarsen_levels (0..8)
  /// Box to extract; nullopt: the known voxels' box. A user box is clamped to cell bounds.
  std::optional<Eigen::AlignedBox3d> bounds;
  /// Clamp the user box to the known box (the paper's bounding box) instead of using it
  /// as given.
  bool clamp_to_known = false;
  void validate() const;
};

/// Resamples the map. A coarse cell is occupied if any leaf in it is, else free if any is
/// free, else unknown (OctoMap's inner-node max rule). Throws InvalidArgument for bad
/// params or an empty map with no user box.
DenseGrid extract_grid(const OccupancyMap& map, const GridParams& params = {});

/// Extracts a grid one cell thick through the plane z = z_m, for the 2D mode.
DenseGrid extract_slice(const OccupancyMap& map, double z_m, const GridParams& params = {});

}  // namespace harmex::map
