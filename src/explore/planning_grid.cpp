#include "harmex/explore/planning_grid.hpp"

#include <algorithm>
#include <cmath>

#include "harmex/map/frontier.hpp"

namespace harmex::explore {

namespace {

// A sensor whose cell has no free neighbour has nowhere to move: its unknown neighbours are
// walls for planning (a start enclosed on all sides is complete after one scan). A sensor on
// a frontier with room to move is left to the planner, which looks around.
void wall_in_enclosed_sensor(map::DenseGrid& grid, const Eigen::Vector3d& sensor_position) {
  const auto sc = grid.cell_of(sensor_position);
  if (!sc || grid.state(*sc) != map::CellState::kFree) return;
  for (int i = 0; i < map::num_face_neighbours(grid); ++i) {
    if (grid.state(*sc + map::kFaceNeighbours[i]) == map::CellState::kFree) return;
  }
  for (int i = 0; i < map::num_face_neighbours(grid); ++i) {
    const map::CellIndex m = *sc + map::kFaceNeighbours[i];
    if (grid.contains(m) && grid.state(m) == map::CellState::kUnknown) {
      grid.set(m, map::CellState::kOccupied);
    }
  }
}

// True if an occupied cell lies within r2 (squared, in cells) of c, searching r cells out.
bool near_obstacle(const map::DenseGrid& grid, const map::CellIndex& c, int r, double r2) {
  const int rz = grid.is_2d() ? 0 : r;
  for (int dz = -rz; dz <= rz; ++dz) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy + dz * dz > r2) continue;
        const map::CellIndex m = c + map::CellIndex(dx, dy, dz);
        if (grid.contains(m) && grid.state(m) == map::CellState::kOccupied) return true;
      }
    }
  }
  return false;
}

}  // namespace

void wall_off(map::DenseGrid& grid, const std::vector<map::CellIndex>& cells) {
  for (const auto& c : cells) {
    if (grid.contains(c) && grid.state(c) == map::CellState::kUnknown) {
      grid.set(c, map::CellState::kOccupied);
    }
  }
}

void inflate_obstacles(map::DenseGrid& grid, double radius_m,
                       const std::optional<map::CellIndex>& keep_free) {
  if (radius_m <= 0.0) return;
  const int r = static_cast<int>(std::ceil(radius_m / grid.cell_m()));
  const double r2 = std::pow(radius_m / grid.cell_m(), 2);
  // Decide every cell on the grid as it was, then inflate: the result does not depend on the
  // order cells are visited in.
  std::vector<std::size_t> inflate;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid.state(i) != map::CellState::kFree) continue;
    const map::CellIndex c = grid.unlinear(i);
    if (keep_free && c == *keep_free) continue;
    if (near_obstacle(grid, c, r, r2)) inflate.push_back(i);
  }
  for (std::size_t i : inflate) grid.set(i, map::CellState::kOccupied);
}

map::DenseGrid planning_grid(const map::OccupancyMap& map, const ExplorerParams& params,
                             const Eigen::Vector3d& sensor_position,
                             const std::vector<map::CellIndex>& walled_off) {
  map::GridParams gp;
  gp.bounds = params.bounds;
  map::DenseGrid grid = params.mode_2d ? map::extract_slice(map, sensor_position.z(), gp)
                                       : map::extract_grid(map, gp);
  wall_off(grid, walled_off);
  wall_in_enclosed_sensor(grid, sensor_position);
  inflate_obstacles(grid, params.robot_radius_m, grid.cell_of(sensor_position));
  return grid;
}

std::optional<Eigen::Vector3d> nearest_free_point(const map::DenseGrid& grid,
                                                  const Eigen::Vector3d& p, double radius_m) {
  const auto cell = grid.cell_of(p);
  if (cell && grid.state(*cell) == map::CellState::kFree) return p;
  if (radius_m <= 0.0) return std::nullopt;
  // The cell p falls in, or the nearest cell of the grid if p is outside it.
  const Eigen::Vector3d g = (p - grid.origin_m()) / grid.cell_m();
  const map::CellIndex c(std::clamp(static_cast<int>(std::floor(g.x())), 0, grid.nx() - 1),
                         std::clamp(static_cast<int>(std::floor(g.y())), 0, grid.ny() - 1),
                         std::clamp(static_cast<int>(std::floor(g.z())), 0, grid.nz() - 1));
  const int r = static_cast<int>(std::ceil(radius_m / grid.cell_m()));
  const int rz = grid.is_2d() ? 0 : r;
  std::optional<Eigen::Vector3d> best;
  double best_d2 = radius_m * radius_m;
  for (int dz = -rz; dz <= rz; ++dz) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const map::CellIndex m = c + map::CellIndex(dx, dy, dz);
        if (!grid.contains(m) || grid.state(m) != map::CellState::kFree) continue;
        Eigen::Vector3d q = grid.center(m);
        if (grid.is_2d()) q.z() = p.z();
        const double d2 = (q - p).squaredNorm();
        if (d2 <= best_d2) {  // ties: the last in scan order, deterministically
          best_d2 = d2;
          best = q;
        }
      }
    }
  }
  return best;
}

}  // namespace harmex::explore
