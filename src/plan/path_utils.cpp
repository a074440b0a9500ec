#include "harmex/plan/path_utils.hpp"

#include <chrono>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "harmex/core/error.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/map/grid_traversal.hpp"
#include "harmex/plan/astar.hpp"

namespace harmex::plan {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

std::optional<CellIndex> sensor_cell(const DenseGrid& grid, const Eigen::Vector3d& position) {
  if (!position.allFinite()) return std::nullopt;  // a NaN height too, though 2D ignores it
  return grid.cell_at_units(grid.plane_units(position));
}

FreeSpace analyse_free_space(const DenseGrid& grid, const CellIndex& sensor) {
  FreeSpace fs;
  fs.sensor_cell = sensor;
  fs.reachable = plan::reachable_mask(grid, sensor);
  // The sensor's own cell counts as reachable only if it is free (A* may leave it anyway).
  if (grid.contains(sensor) && grid.state(sensor) != CellState::kFree) {
    fs.reachable[grid.linear(sensor)] = 0;
  }
  fs.frontier.assign(grid.size(), 0);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid.state(i) != CellState::kFree || !map::is_frontier(grid, grid.unlinear(i))) continue;
    fs.frontier[i] = 1;
    ++fs.frontier_cells;
    if (fs.reachable[i]) ++fs.reachable_frontier_cells;
  }
  return fs;
}

Eigen::Vector3d into_unknown(const DenseGrid& grid, const CellIndex& c) {
  return map::unknown_neighbour_direction(grid, c).value_or(Eigen::Vector3d::Zero());
}

std::vector<Eigen::Vector3d> waypoints(const DenseGrid& grid, const std::vector<CellIndex>& cells,
                                       const Eigen::Vector3d& sensor_position) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(cells.size() + 1);
  out.push_back(sensor_position);
  for (std::size_t i = 1; i < cells.size(); ++i) {
    Eigen::Vector3d p = grid.center(cells[i]);
    if (grid.is_2d()) p.z() = sensor_position.z();
    out.push_back(p);
  }
  return out;
}

std::vector<Eigen::Vector3d> stay_path(const DenseGrid& grid, const CellIndex& cell,
                                       const Eigen::Vector3d& sensor_position) {
  Eigen::Vector3d centre = grid.center(cell);
  if (grid.is_2d()) centre.z() = sensor_position.z();
  // Within a tenth of a cell of the centre every neighbour is in front of some ray.
  if ((centre - sensor_position).cwiseAbs().maxCoeff() <= 0.1 * grid.cell_m()) {
    return {sensor_position};
  }
  return {sensor_position, centre};
}

bool segment_is_free(const DenseGrid& grid, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     const std::optional<CellIndex>& exempt) {
  if (!a.allFinite() || !b.allFinite()) return false;
  map::GridRay ray = map::segment_ray(grid, a, b);
  // A crossing within 1e-9 of the segment counts as exact: segments between cell centres
  // and corners cross edges and corners that rounding would otherwise split.
  ray.tie_t = 1e-9;
  ray.min_direction = 1e-15;
  return map::traverse(ray, map::CornerRule::kAllCellsAtCorner, [&](const map::CellVisit& v) {
    return (exempt && v.cell == *exempt) || grid.state(v.cell) == CellState::kFree;
  });
}

bool path_is_free(const DenseGrid& grid, const std::vector<Eigen::Vector3d>& path,
                  std::string* why) {
  if (path.empty()) return true;
  const std::optional<CellIndex> start = sensor_cell(grid, path.front());
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!segment_is_free(grid, path[i - 1], path[i], start)) {
      if (why) {
        std::ostringstream s;
        s << "segment " << i - 1 << " (" << path[i - 1].transpose() << ") -> ("
          << path[i].transpose() << ") leaves free space";
        *why = s.str();
      }
      return false;
    }
  }
  return true;
}

namespace {

// The opening itself (begin_plan times it).
PlanningStart open_plan(const PlanRequest& request, const std::string& planner) {
  if (!request.sensor_position.allFinite()) {
    throw InvalidArgument(planner + " planner: the sensor position has a NaN");
  }
  PlanningStart ps;
  const DenseGrid& grid = request.grid;
  const std::optional<CellIndex> start = sensor_cell(grid, request.sensor_position);
  if (!start) {
    ps.done = PlanResult{};
    ps.done->path = {request.sensor_position};
    ps.done->status = PlanStatus::kUnreachable;
    ps.done->message = "the sensor is outside the planning grid";
    return ps;
  }
  ps.cell = *start;
  ps.free_space = analyse_free_space(grid, *start);
  if (ps.free_space.reachable_frontier_cells == 0) {
    ps.done = PlanResult{};
    ps.done->path = {request.sensor_position};
    ps.done->status = PlanStatus::kNoFrontier;
    ps.done->message = "no frontier cell is reachable from the sensor (" +
                       std::to_string(ps.free_space.frontier_cells) + " frontier cells elsewhere)";
    return ps;
  }
  if (ps.free_space.reachable_frontier(grid.linear(*start))) {
    // Standing on a frontier: stay and look at this cell's unknown neighbours.
    ps.done = PlanResult{};
    ps.done->status = PlanStatus::kPath;
    ps.done->path = stay_path(grid, *start, request.sensor_position);
    ps.done->target = *start;
    ps.done->goal_view_direction = into_unknown(grid, *start);
    ps.done->message = "the sensor's cell is a frontier: looking into it";
  }
  return ps;
}

}  // namespace

PlanningStart begin_plan(const PlanRequest& request, const std::string& planner) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanningStart ps = open_plan(request, planner);
  if (ps.done) {
    ps.done->solve_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return ps;
}

std::vector<Eigen::Vector3d> stop_short(const std::vector<Eigen::Vector3d>& path,
                                        const Eigen::Vector3d& aim, double standoff_m) {
  if (path.empty()) return {};
  std::vector<Eigen::Vector3d> kept{path.front()};
  if ((path.front() - aim).norm() < standoff_m) return kept;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if ((path[i] - aim).norm() >= standoff_m) {
      kept.push_back(path[i]);
      continue;
    }
    // |a + t d - aim| = standoff_m at the smallest t in (0, 1]: a is outside, b inside.
    const Eigen::Vector3d a = path[i - 1];
    const Eigen::Vector3d d = path[i] - a;
    const Eigen::Vector3d m = a - aim;
    const double qa = d.squaredNorm();
    const double qb = 2.0 * m.dot(d);
    const double qc = m.squaredNorm() - standoff_m * standoff_m;
    const double disc = std::max(qb * qb - 4.0 * qa * qc, 0.0);
    const double t = std::clamp((-qb - std::sqrt(disc)) / (2.0 * qa), 0.0, 1.0);
    if (t > 0.0) kept.push_back(a + t * d);
    break;
  }
  return kept;
}

}  // namespace harmex::plan
