// Where the cells of a regular grid lie in the world: the origin (the first cell's min
// corner), the cell edge and the cell counts, with the maps between world points, grid units
// and cell indices. One definition that the occupancy grid (map::DenseGrid) and the harmonic
// field over it (field::HarmonicField) both are, so that a cell index means the same place
// in both.
//
// Grid units: cell (i, j, k) spans [i, i + 1) x [j, j + 1) x [k, k + 1), so floor gives the
// cell and a point on a face belongs to the cell above it.
//
// 2D grids (one cell thick in z, the paper's 2D mode) follow one rule, decided here: the
// geometry itself is plain 3D, so grid_units and cell_of treat the one layer like any cell
// (a point above or below it is outside), and a point's height survives the round trip
// through grid units. Code that works in the plane of the slice (the sensor's cell, segment
// checks, visibility rays) uses plane_units instead, which ignores the height: the slice
// stands for the plane at the sensor's height.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <optional>

namespace harmex::map {

using CellIndex = Eigen::Vector3i;

class GridGeometry {
 public:
  GridGeometry() = default;
  /// dims cells of edge cell_m whose first cell's min corner is origin_m. Throws
  /// InvalidArgument for a non-positive dimension or cell size, a NaN origin, or more than
  /// kMaxCells cells (before anything is allocated for them).
  GridGeometry(const Eigen::Vector3i& dims, const Eigen::Vector3d& origin_m, double cell_m);

  /// The most cells a grid may have: 2^27 (134 million). A solve over it holds about a dozen
  /// arrays of doubles per cell, 13 GB at this size; a larger box is a typo or needs
  /// coarsening, and is refused with a message rather than an out-of-memory kill.
  static constexpr std::size_t kMaxCells = std::size_t{1} << 27;

  const Eigen::Vector3i& dims() const { return dims_; }
  int nx() const { return dims_.x(); }
  int ny() const { return dims_.y(); }
  int nz() const { return dims_.z(); }
  /// The number of cells.
  std::size_t size() const { return static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z(); }
  double cell_m() const { return cell_m_; }
  const Eigen::Vector3d& origin_m() const { return origin_m_; }
  /// A grid one cell thick in z: the 2D mode (4-neighbour stencil, Eq. (7)).
  bool is_2d() const { return dims_.z() == 1; }
  /// The same cells: equal dims and cell size, origins equal to 1e-9 of a cell.
  bool same_geometry(const GridGeometry& other) const;

  bool contains(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < dims_.x() && y < dims_.y() && z < dims_.z();
  }
  bool contains(const CellIndex& c) const { return contains(c.x(), c.y(), c.z()); }
  /// Index of a cell in x-fastest order (the order of every per-cell array).
  std::size_t linear(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_.y() + y) * dims_.x() + x;
  }
  std::size_t linear(const CellIndex& c) const { return linear(c.x(), c.y(), c.z()); }
  CellIndex unlinear(std::size_t i) const;

  Eigen::Vector3d center(const CellIndex& c) const {
    return origin_m_ + (c.cast<double>() + Eigen::Vector3d::Constant(0.5)) * cell_m_;
  }
  Eigen::AlignedBox3d box() const {
    return {origin_m_, origin_m_ + dims_.cast<double>() * cell_m_};
  }

  /// A world point in grid units: (p - origin_m) / cell_m, every axis as it is.
  Eigen::Vector3d grid_units(const Eigen::Vector3d& p) const { return (p - origin_m_) / cell_m_; }
  /// grid_units in the plane of a 2D grid: z is the middle of the one layer (0.5) whatever
  /// the point's height. In a 3D grid, grid_units.
  Eigen::Vector3d plane_units(const Eigen::Vector3d& p) const {
    Eigen::Vector3d u = grid_units(p);
    if (is_2d()) u.z() = 0.5;
    return u;
  }
  /// The cell holding a point given in grid units, not checked against the grid's bounds.
  static CellIndex floor_cell(const Eigen::Vector3d& u) {
    return {static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y())),
            static_cast<int>(std::floor(u.z()))};
  }
  /// The grid's cell holding a point given in grid units; nullopt outside or for a NaN.
  std::optional<CellIndex> cell_at_units(const Eigen::Vector3d& u) const;
  /// The cell holding a world point, or nullopt outside the grid (or for a NaN).
  std::optional<CellIndex> cell_of(const Eigen::Vector3d& p) const {
    return cell_at_units(grid_units(p));
  }

 private:
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  Eigen::Vector3d origin_m_ = Eigen::Vector3d::Zero();
  double cell_m_ = 1.0;
};

}  // namespace harmex::map
