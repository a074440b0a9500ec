#include "harmex/map/grid_traversal.hpp"

#include <cmath>

namespace harmex::map {

namespace detail {

Walk start_walk(const GridRay& ray) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Walk w;
  w.cell = GridGeometry::floor_cell(ray.start);
  w.step = CellIndex::Zero();
  for (int k = 0; k < 3; ++k) {
    const double d = ray.direction[k];
    if (!(std::abs(d) >= ray.min_direction)) {  // not moving along k (or a NaN)
      w.t_max[k] = kInf;
      w.t_delta[k] = kInf;
      continue;
    }
    w.step[k] = d > 0 ? 1 : -1;
    const double boundary = d > 0 ? w.cell[k] + 1.0 : static_cast<double>(w.cell[k]);
    w.t_max[k] = (boundary - ray.start[k]) * ray.cell_length / d;
    w.t_delta[k] = ray.cell_length / std::abs(d);
  }
  return w;
}

}  // namespace detail

GridRay segment_ray(const GridGeometry& grid, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  GridRay ray;
  ray.start = grid.plane_units(a);
  ray.direction = grid.plane_units(b) - ray.start;
  return ray;
}

}  // namespace harmex::map
