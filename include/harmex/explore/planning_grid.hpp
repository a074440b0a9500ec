// Boundaries (paper section II): the grid a planner plans on, built from the map at each
// scan. Cells outside the exploration bounds are walls; unknown cells behind frontiers the
// loop gave up are walled off; obstacles are inflated by the robot's radius for motion.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "harmex/explore/explorer_params.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/map/occupancy_map.hpp"

namespace harmex::explore {

/// The planning grid the loop hands a planner: the map over the bounds (a slice at the
/// sensor's height in 2D), with the unknown cells behind given-up frontiers walled off
/// (`walled_off`) and obstacles inflated by
/// the robot radius (never over the sensor's own cell). A sensor cell with no free neighbour
/// has nowhere to move: its unknown neighbours are walled, so an enclosed start is complete.
map::DenseGrid planning_grid(const map::OccupancyMap& map, const ExplorerParams& params,
                             const Eigen::Vector3d& sensor_position,
                             const std::vector<map::CellIndex>& walled_off);

/// Marks the cells of `cells` that are still unknown as occupied (a later scan from
/// elsewhere may have seen one after all: that one stays as the map has it).
void wall_off(map::DenseGrid& grid, const std::vector<map::CellIndex>& cells);

/// Free cells within radius_m of an occupied cell become occupied, except `keep_free` (the
/// sensor's own cell: the robot is there).
void inflate_obstacles(map::DenseGrid& grid, double radius_m,
                       const std::optional<map::CellIndex>& keep_free);

/// The centre of the free cell nearest to p within radius_m (in 2D at p's height), p itself
/// if its own cell is free, nothing if there is none (a blank first scan knows no free cell).
std::optional<Eigen::Vector3d> nearest_free_point(const map::DenseGrid& grid,
                                                  const Eigen::Vector3d& p, double radius_m);

}  // namespace harmex::explore
