#include "harmex/plan/frontier_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "harmex/core/camera.hpp"
#include "harmex/core/error.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/map/grid_traversal.hpp"
#include "harmex/plan/astar.hpp"
#include "harmex/plan/path_utils.hpp"

namespace harmex::plan {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Uniform draws written out (not std::uniform_*_distribution, whose algorithm differs
// between standard libraries) so that a seed gives the same run everywhere.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1), 53 random bits
}
std::size_t uniform_index(std::mt19937_64& rng, std::size_t n) {
  return std::min(n - 1, static_cast<std::size_t>(uniform01(rng) * static_cast<double>(n)));
}

}  // namespace

void FrontierPlannerParams::validate() const {
  if (candidates < 1) {
    throw InvalidArgument("frontier planner: candidates must be >= 1, got " +
                          std::to_string(candidates));
  }
  if (rays_w < 1 || rays_h < 1) {
    throw InvalidArgument("frontier planner: rays_w and rays_h must be >= 1, got " +
                          std::to_string(rays_w) + "x" + std::to_string(rays_h));
  }
  if (!(std::isfinite(min_pitch_deg) && std::isfinite(max_pitch_deg) &&
        min_pitch_deg <= max_pitch_deg && min_pitch_deg >= -90.0 && max_pitch_deg <= 90.0)) {
    throw InvalidArgument(
        "frontier planner: min_pitch_deg <= max_pitch_deg, both in [-90, 90], expected; got " +
        std::to_string(min_pitch_deg) + ", " + std::to_string(max_pitch_deg));
  }
}

FrontierPlanner::FrontierPlanner(const PlannerConfig& config, const FrontierPlannerParams& params)
    : config_(config), params_(params), rng_(config.seed), fallback_(config) {
  params_.validate();
  config_.intrinsics.validate();
  const PinholeIntrinsics& k = config_.intrinsics;
  // Rays through the centres of a W x H grid of image patches.
  const auto pixel = [](int i, int n, int size) { return (i + 0.5) * size / n - 0.5; };
  rays_3d_.reserve(static_cast<std::size_t>(params_.rays_w) * params_.rays_h);
  for (int j = 0; j < params_.rays_h; ++j) {
    for (int i = 0; i < params_.rays_w; ++i) {
      rays_3d_.push_back(
          k.ray(pixel(i, params_.rays_w, k.width), pixel(j, params_.rays_h, k.height))
              .normalized());
    }
  }
  for (int i = 0; i < params_.rays_w; ++i) {
    rays_2d_.push_back(k.ray(pixel(i, params_.rays_w, k.width), k.cy).normalized());
  }
}

int FrontierPlanner::score(const DenseGrid& grid, const Eigen::Vector3d& position, double yaw_deg,
                           double pitch_deg, PoseScore* stats) const {
  Scratch scratch;
  scratch.stamp.assign(grid.size(), 0);
  return score_impl(grid, position, yaw_deg, pitch_deg, nullptr, scratch, stats);
}

int FrontierPlanner::score_impl(const DenseGrid& grid, const Eigen::Vector3d& position,
                                double yaw_deg, double pitch_deg,
                                const std::vector<std::uint8_t>* frontier_mask, Scratch& scratch,
                                PoseScore* stats) const {
  if (!position.allFinite() || !std::isfinite(yaw_deg) || !std::isfinite(pitch_deg)) {
    throw InvalidArgument("frontier planner: a pose to score has a NaN");
  }
  const bool two_d = grid.is_2d();
  const Eigen::Matrix3d r = camera_pose(position, yaw_deg, two_d ? 0.0 : pitch_deg).linear();
  const std::vector<Eigen::Vector3d>& rays = two_d ? rays_2d_ : rays_3d_;
  const double range = config_.max_range_m;
  if (++scratch.current == 0) {  // the stamps wrapped around: start afresh
    std::fill(scratch.stamp.begin(), scratch.stamp.end(), 0);
    scratch.current = 1;
  }
  scratch.seen.clear();
  std::uint64_t visited = 0;
  // Rays start in the middle of a 2D grid's layer and stay in it.
  map::GridRay ray;
  ray.start = grid.plane_units(position);
  ray.cell_length = grid.cell_m();                      // t in metres along the unit ray
  ray.t_end = std::numeric_limits<double>::infinity();  // the visitor stops at the range
  ray.min_direction = 1e-12;
  // The ray sees a cell it enters within the range; it stops at an obstacle, at the first
  // unknown cell (nothing beyond it can be predicted to be visible) and at the grid's edge.
  const auto see = [&](const map::CellVisit& v) {
    if (v.t_enter > range || !grid.contains(v.cell)) return false;
    ++visited;
    const std::size_t i = grid.linear(v.cell);
    if (grid.state(i) != CellState::kFree) return false;
    const bool frontier = frontier_mask ? (*frontier_mask)[i] != 0 : map::is_frontier(grid, v.cell);
    if (frontier && scratch.stamp[i] != scratch.current) {
      scratch.stamp[i] = scratch.current;
      scratch.seen.push_back(i);
    }
    return true;
  };
  const bool inside = grid.contains(map::GridGeometry::floor_cell(ray.start));
  if (inside) {
    for (const Eigen::Vector3d& camera_ray : rays) {
      ray.direction = r * camera_ray;
      if (two_d) ray.direction.z() = 0.0;
      map::traverse(ray, map::CornerRule::kOneCell, see);
    }
  }
  scratch.visited = visited;
  scratch.rays = inside ? rays.size() : 0;
  const int count = static_cast<int>(scratch.seen.size());
  if (stats) {
    stats->frontier_cells = count;
    stats->rays = scratch.rays;
    stats->cells_visited = visited;
    std::vector<std::size_t> sorted = scratch.seen;
    std::sort(sorted.begin(), sorted.end());
    stats->seen.clear();
    for (std::size_t i : sorted) stats->seen.push_back(grid.unlinear(i));
  }
  return count;
}

PlanResult FrontierPlanner::plan(const PlanRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanningStart ps = begin_plan(request, "frontier");
  if (ps.done) return *ps.done;
  const DenseGrid& grid = request.grid;
  PlanResult result;
  result.path = {request.sensor_position};
  const std::optional<CellIndex> start = ps.cell;
  const FreeSpace& fs = ps.free_space;

  // Hypothesise N poses in the reachable free space and score each (section VII-A).
  std::vector<std::size_t> free_cells;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (fs.reachable[i]) free_cells.push_back(i);
  Scratch scratch;
  scratch.stamp.assign(grid.size(), 0);
  struct Best {
    int score = 0;
    double distance_m = std::numeric_limits<double>::infinity();
    CellIndex cell = CellIndex::Zero();
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    double yaw_deg = 0.0, pitch_deg = 0.0;
    std::vector<std::size_t> seen;
  } best;
  std::uint64_t rays_cast = 0, cells_visited = 0;
  bool best_is_kept = false;
  const auto consider = [&](const CellIndex& cell, double yaw, double pitch, bool kept) {
    Eigen::Vector3d position = grid.center(cell);
    if (grid.is_2d()) position.z() = request.sensor_position.z();
    const int s = score_impl(grid, position, yaw, pitch, &fs.frontier, scratch, nullptr);
    rays_cast += scratch.rays;
    cells_visited += scratch.visited;
    const double distance = (position - request.sensor_position).norm();
    // Most frontier cells wins; among equals the kept goal, else the nearer pose, else the
    // earlier draw.
    if (s > best.score ||
        (s == best.score && s > 0 && !best_is_kept && distance < best.distance_m)) {
      best_is_kept = kept;
      best.score = s;
      best.distance_m = distance;
      best.cell = cell;
      best.position = position;
      best.yaw_deg = yaw;
      best.pitch_deg = pitch;
      best.seen = scratch.seen;
    }
  };
  // The goal being travelled to is scored again first, on today's map: the loop replans at
  // every scan, and without this a fresh random draw would turn the robot round each time.
  if (goal_ && params_.keep_goal && grid.contains(goal_->cell) &&
      fs.reachable[grid.linear(goal_->cell)] && goal_->cell != *start) {
    consider(goal_->cell, goal_->yaw_deg, goal_->pitch_deg, true);
  }
  goal_.reset();
  for (int n = 0; n < params_.candidates; ++n) {
    const CellIndex cell = grid.unlinear(free_cells[uniform_index(rng_, free_cells.size())]);
    const double yaw = -180.0 + 360.0 * uniform01(rng_);
    const double pitch =
        grid.is_2d() ? 0.0
                     : params_.min_pitch_deg +
                           (params_.max_pitch_deg - params_.min_pitch_deg) * uniform01(rng_);
    consider(cell, yaw, pitch, false);
  }
  result.solve_time_s = seconds_since(t0);

  if (best.score == 0) {
    // No hypothesis sees a frontier (a small one far away): go to the nearest instead.
    PlanResult fallback = fallback_.plan(request);
    // The wavefront's expansions are its search_expansions; the rays cast before it are
    // this plan's planning ops.
    fallback.planning_ops = rays_cast;
    fallback.planning_cell_steps = cells_visited;
    fallback.solve_time_s += result.solve_time_s;
    fallback.message =
        "no candidate pose sees a frontier cell, nearest frontier instead: " + fallback.message;
    // Its goal is kept like a chosen pose: it sees its own frontier cell, so the next plan
    // goes on there unless a fresh pose sees more.
    if (fallback.status == PlanStatus::kPath && fallback.target) {
      double yaw = 0.0, pitch = 0.0;
      view_angles(fallback.goal_view_direction, yaw, pitch);
      goal_ = Goal{*fallback.target, yaw, grid.is_2d() ? 0.0 : pitch};
    }
    return fallback;
  }

  const auto t1 = std::chrono::steady_clock::now();
  const plan::AStarResult route = plan::astar(grid, *start, best.cell);
  result.plan_time_s = seconds_since(t1);
  result.planning_ops = rays_cast;
  result.planning_cell_steps = cells_visited;
  result.search_expansions = route.expansions;
  if (!route.found()) {
    result.status = PlanStatus::kUnreachable;
    result.message = std::string("A* to the best pose failed: ") + plan::to_string(route.status);
    return result;
  }
  result.status = PlanStatus::kPath;
  result.path = waypoints(grid, route.cells, request.sensor_position);
  goal_ = Goal{best.cell, best.yaw_deg, best.pitch_deg};
  result.goal_view_direction =
      camera_pose(best.position, best.yaw_deg, best.pitch_deg).linear().col(2);
  // The target: the seen frontier cell nearest the chosen pose (lowest index on a tie).
  std::sort(best.seen.begin(), best.seen.end());
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i : best.seen) {
    const CellIndex c = grid.unlinear(i);
    const double d = (grid.center(c) - grid.center(best.cell)).norm();
    if (d < nearest) {
      nearest = d;
      result.target = c;
    }
  }
  std::ostringstream msg;
  msg << "best of " << params_.candidates << " poses sees " << best.score << " frontier cells, "
      << route.length_m << " m away";
  result.message = msg.str();
  return result;
}

}  // namespace harmex::plan
