// Helpers the grid-search planners (frontier, nearest-frontier) share: where the sensor is
// in the grid, which frontier cells its free space reaches (paper section II: a frontier
// voxel is a free voxel with an unknown face neighbour), which way a frontier "looks" into
// the unknown, turning an A* cell path into waypoints, and checking that a path stays in
// free cells segment by segment.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "harmex/map/dense_grid.hpp"
#include "harmex/plan/planner.hpp"

namespace harmex::plan {

/// The cell the sensor is in. In a 2D grid the slice's one layer, whatever the sensor's
/// height (the slice is taken at the sensor's plane); nullopt outside the grid.
std::optional<map::CellIndex> sensor_cell(const map::DenseGrid& grid,
                                          const Eigen::Vector3d& position);

/// What the sensor's free space holds: one byte per cell (grid.linear) each.
struct FreeSpace {
  map::CellIndex sensor_cell = map::CellIndex::Zero();
  std::vector<std::uint8_t> reachable;  ///< 1: free and connected to the sensor's cell
  std::vector<std::uint8_t> frontier;   ///< 1: a frontier cell (reachable or not)
  std::size_t frontier_cells = 0;
  std::size_t reachable_frontier_cells = 0;
  bool reachable_frontier(std::size_t i) const { return reachable[i] && frontier[i]; }
};

/// Flood-fills the free space from the sensor's cell (face-connected: the same component
/// A* reaches with corner-safe diagonal moves) and marks the frontier cells.
FreeSpace analyse_free_space(const map::DenseGrid& grid, const map::CellIndex& sensor);

/// Unit direction from a cell's centre toward the centroid of its unknown face neighbours
/// (in-plane in 2D); if they cancel out, toward the first one; zero if it has none: the
/// planners' form of map::unknown_neighbour_direction, so a frontier cell always has a way
/// to look at it.
Eigen::Vector3d into_unknown(const map::DenseGrid& grid, const map::CellIndex& c);

/// Waypoints of a cell path (cells[0] is the sensor's cell): the exact sensor position,
/// then the centres of cells[1..]. In a 2D grid every waypoint keeps the sensor's height.
std::vector<Eigen::Vector3d> waypoints(const map::DenseGrid& grid,
                                       const std::vector<map::CellIndex>& cells,
                                       const Eigen::Vector3d& sensor_position);

/// The path of a sensor that stays in its cell to look around: the sensor position alone,
/// or, when it sits off the cell's centre (on a face, as a grid-aligned start may), a step
/// to the centre as well: from a cell's face a camera cannot look into that cell's
/// neighbours beyond the face. In 2D the centre keeps the sensor's height.
std::vector<Eigen::Vector3d> stay_path(const map::DenseGrid& grid, const map::CellIndex& cell,
                                       const Eigen::Vector3d& sensor_position);

/// True if the segment a-b passes only through free cells, `exempt` aside. Where it crosses
/// exactly through a cell edge or corner, every cell meeting there must be free (a gap of
/// zero width is no gap). In a 2D grid z is ignored. Outside the grid is occupied.
bool segment_is_free(const map::DenseGrid& grid, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     const std::optional<map::CellIndex>& exempt = std::nullopt);

/// Checks every segment of a path with segment_is_free, exempting the cell of path[0]
/// (the robot is there). On failure, `why` (if given) names the segment.
bool path_is_free(const map::DenseGrid& grid, const std::vector<Eigen::Vector3d>& path,
                  std::string* why = nullptr);

/// The opening every grid planner shares: the sensor's cell and its free space, or, in
/// `done`, the finished result when the sensor is outside the grid (kUnreachable), no
/// frontier is reachable (kNoFrontier), or the sensor stands on a frontier cell (kPath: a
/// stay_path looking into that cell's unknown neighbours). Throws InvalidArgument (naming
/// `planner`) for a NaN sensor position.
struct PlanningStart {
  std::optional<PlanResult> done;
  map::CellIndex cell = map::CellIndex::Zero();
  FreeSpace free_space;
};
PlanningStart begin_plan(const PlanRequest& request, const std::string& planner);

/// The path up to its first point within standoff_m (straight line) of aim, that point
/// interpolated on the segment that crosses the sphere about aim; the start alone if it is
/// already within. What is kept is part of the path, so it stays where the path was free.
/// The loop uses it to look at a frontier cell from a standoff
/// (ExplorerParams::view_standoff_m).
std::vector<Eigen::Vector3d> stop_short(const std::vector<Eigen::Vector3d>& path,
                                        const Eigen::Vector3d& aim, double standoff_m);

}  // namespace harmex::plan
