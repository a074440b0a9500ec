#include "harmex/map/grid_geometry.hpp"

#include <string>

#include "harmex/core/error.hpp"

namespace harmex::map {

GridGeometry::GridGeometry(const Eigen::Vector3i& dims, const Eigen::Vector3d& origin_m,
                           double cell_m)
    : dims_(dims), origin_m_(origin_m), cell_m_(cell_m) {
  if ((dims.array() <= 0).any()) {
    throw InvalidArgument("grid: dimensions must be positive, got " + std::to_string(dims.x()) +
                          " x " + std::to_string(dims.y()) + " x " + std::to_string(dims.z()));
  }
  if (!(std::isfinite(cell_m) && cell_m > 0.0)) {
    throw InvalidArgument("grid: cell size must be positive, got " + std::to_string(cell_m));
  }
  if (!origin_m.allFinite()) throw InvalidArgument("grid: the origin has a NaN");
  const double cells = static_cast<double>(dims.x()) * dims.y() * dims.z();
  if (cells > static_cast<double>(kMaxCells)) {
    throw InvalidArgument("grid: " + std::to_string(dims.x()) + " x " + std::to_string(dims.y()) +
                          " x " + std::to_string(dims.z()) + " cells is more than the " +
                          std::to_string(kMaxCells) +
                          " a grid may hold; use smaller bounds or a coarser grid (--coarsen)");
  }
}

bool GridGeometry::same_geometry(const GridGeometry& other) const {
  return dims_ == other.dims_ && cell_m_ == other.cell_m_ &&
         (origin_m_ - other.origin_m_).cwiseAbs().maxCoeff() <= 1e-9 * cell_m_;
}

CellIndex GridGeometry::unlinear(std::size_t i) const {
  const auto nx = static_cast<std::size_t>(dims_.x());
  const auto ny = static_cast<std::size_t>(dims_.y());
  return {static_cast<int>(i % nx), static_cast<int>((i / nx) % ny),
          static_cast<int>(i / (nx * ny))};
}

std::optional<CellIndex> GridGeometry::cell_at_units(const Eigen::Vector3d& u) const {
  if (!u.allFinite()) return std::nullopt;
  const CellIndex c = floor_cell(u);
  if (!contains(c)) return std::nullopt;
  return c;
}

}  // namespace harmex::map
