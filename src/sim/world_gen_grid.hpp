// The world generator's canvas: a dense solid/free voxel grid on the map's lattice (cell
// (0, 0, 0) spans [0, res)^3), the layouts paint boxes of cells into it, and the tools the
// generator finishes a world with: free components, the start's clearance and the greedy
// merging of solid cells into few boxes.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace harmex::sim::detail {

/// The cells [lo, hi) (half-open per axis).
struct CellBox {
  Eigen::Vector3i lo = Eigen::Vector3i::Zero();
  Eigen::Vector3i hi = Eigen::Vector3i::Zero();
  bool empty() const { return (hi.array() <= lo.array()).any(); }
};

class CellGrid {
 public:
  /// All free.
  explicit CellGrid(const Eigen::Vector3i& dims);

  const Eigen::Vector3i& dims() const { return dims_; }
  std::size_t size() const { return solid_.size(); }
  bool inside(const Eigen::Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
  }
  std::size_t linear(const Eigen::Vector3i& c) const {
    return (static_cast<std::size_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  }
  Eigen::Vector3i cell(std::size_t linear_index) const;

  /// Cells outside the grid read as solid: the world ends there.
  bool solid(const Eigen::Vector3i& c) const { return !inside(c) || solid_[linear(c)] != 0; }
  bool solid(std::size_t linear_index) const { return solid_[linear_index] != 0; }
  void set(const Eigen::Vector3i& c, bool solid) { solid_[linear(c)] = solid ? 1 : 0; }
  void set(std::size_t linear_index, bool solid) { solid_[linear_index] = solid ? 1 : 0; }
  /// Sets the part of the box inside the grid.
  void fill(const CellBox& box, bool solid);
  /// Solid envelope: the outermost layer on the x and y sides, and at z = 0 and the top
  /// (with_ceiling) layer.
  void fill_envelope(bool with_ceiling);
  std::size_t count_solid() const;

 private:
  Eigen::Vector3i dims_;
  std::vector<std::uint8_t> solid_;
};

/// The free cells' components under 6-connectivity (the ground truth's flood fill).
struct FreeComponents {
  std::vector<int> label;          ///< per cell: -1 solid, else the component's index
  std::vector<std::size_t> size;   ///< cells per component
  std::vector<std::size_t> first;  ///< each component's lowest linear cell index
  /// The largest component (the lowest first cell among equals), or -1 if none.
  int largest() const;
};
FreeComponents free_components(const CellGrid& grid);

/// Per cell: 1 if every cell within r of it (a cube of side 2r + 1) lies in the grid and is
/// free. Separable: eroded along x, then y, then z.
std::vector<std::uint8_t> clear_cells(const CellGrid& grid, int r);

/// The solid cells as disjoint boxes that cover exactly them. Greedy, in scan order (x
/// fastest, then y, then z): from the first solid cell not yet covered, a run along x as
/// long as it goes, widened along y while every cell of the next row is solid and not
/// covered, then raised along z the same way with the whole rectangle. Walls and slabs
/// become one box each; a voxel field becomes hundreds, not one box per voxel.
std::vector<CellBox> merge_solid_boxes(const CellGrid& grid);

}  // namespace harmex::sim::detail
