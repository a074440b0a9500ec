#include "harmex/plan/nearest_frontier_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "harmex/core/error.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/astar.hpp"
#include "harmex/plan/path_utils.hpp"

namespace harmex::plan {

using map::CellIndex;
using map::DenseGrid;

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

NearestFrontierPlanner::NearestFrontierPlanner(const PlannerConfig& config) : config_(config) {
  if (!(std::isfinite(config.max_range_m) && config.max_range_m > 0.0)) {
    throw InvalidArgument("nearest-frontier planner: max_range_m must be positive, got " +
                          std::to_string(config.max_range_m));
  }
}

Eigen::Vector3d NearestFrontierPlanner::view_direction(const DenseGrid& grid,
                                                       const CellIndex& goal) {
  const Eigen::Vector3d own = into_unknown(grid, goal);
  const std::vector<std::vector<CellIndex>> clusters = map::frontier_clusters(grid);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& cluster : clusters) {
    if (std::find(cluster.begin(), cluster.end(), goal) == cluster.end()) continue;
    for (const CellIndex& c : cluster) {
      if ((c - goal).cast<double>().norm() <= kLookRadiusCells) {
        sum += into_unknown(grid, c);
      }
    }
    break;
  }
  if (grid.is_2d()) sum.z() = 0.0;
  if (own.norm() < 0.5) {  // not a frontier cell: only the cluster can say
    return sum.norm() > 0.5 ? Eigen::Vector3d(sum.normalized()) : Eigen::Vector3d::UnitX();
  }
  // The cluster's side takes in more of the unknown, but only while the goal's own unknown
  // neighbours stay in view; otherwise the goal would never be cleared and the robot would
  // shuttle between neighbouring frontier cells.
  if (sum.norm() > 0.5 && sum.normalized().dot(own) >= std::cos(kMaxLookOffsetDeg * kDegToRad)) {
    return sum.normalized();
  }
  return own;
}

PlanResult NearestFrontierPlanner::plan(const PlanRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanningStart ps = begin_plan(request, "nearest-frontier");
  if (ps.done) return *ps.done;
  const DenseGrid& grid = request.grid;
  PlanResult result;
  result.path = {request.sensor_position};
  const std::optional<CellIndex> start = ps.cell;
  const FreeSpace& fs = ps.free_space;
  std::vector<std::uint8_t> goals(grid.size(), 0);
  for (std::size_t i = 0; i < grid.size(); ++i) goals[i] = fs.reachable_frontier(i) ? 1 : 0;
  result.solve_time_s = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  const plan::AStarResult wave = plan::nearest_path(grid, *start, goals);
  result.planning_ops = wave.expansions;
  result.search_expansions = wave.expansions;
  if (!wave.found()) {
    result.plan_time_s = seconds_since(t1);
    result.status = PlanStatus::kUnreachable;
    result.message =
        std::string("the wavefront reached no frontier cell: ") + plan::to_string(wave.status);
    return result;
  }
  const CellIndex goal = wave.cells.back();
  result.target = goal;
  result.status = PlanStatus::kPath;
  result.path = waypoints(grid, wave.cells, request.sensor_position);
  result.ends_in_target = true;
  result.goal_view_direction = view_direction(grid, goal);
  std::ostringstream s;
  s << "nearest frontier cell " << wave.length_m << " m away";
  result.message = s.str();
  result.plan_time_s = seconds_since(t1);
  return result;
}

}  // namespace harmex::plan
