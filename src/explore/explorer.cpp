#include "harmex/explore/explorer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <sstream>

#include "harmex/core/error.hpp"
#include "harmex/explore/path_utils.hpp"
#include "harmex/map/frontier.hpp"

namespace harmex::explore {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::size_t count_frontier(const map::DenseGrid& grid) { return map::frontier_cells(grid).size(); }

// Where the walk along a planned path ends after at most `budget_m` of travel.
struct WalkResult {
  std::vector<Eigen::Vector3d> visited;    // vertices passed, ending at the stop point
  std::vector<Eigen::Vector3d> remaining;  // the stop point and the vertices still ahead
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // travel direction at the stop
  double travelled_m = 0.0;
  bool reached_end = false;
};

WalkResult walk(const std::vector<Eigen::Vector3d>& path, double budget_m) {
  WalkResult w;
  if (path.empty()) {
    w.reached_end = true;
    return w;
  }
  Eigen::Vector3d here = path.front();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d step = path[i] - here;
    const double len = step.norm();
    if (len < 1e-12) continue;
    w.direction = step / len;
    const double left = budget_m - w.travelled_m;
    if (len > left + 1e-9 || (len >= left - 1e-9 && i + 1 < path.size())) {
      // The budget runs out on this segment (or exactly at a vertex before the end).
      here += step * (std::clamp(left, 0.0, len) / len);
      w.travelled_m += std::clamp(left, 0.0, len);
      w.visited.push_back(here);
      w.remaining.push_back(here);
      w.remaining.insert(w.remaining.end(), path.begin() + static_cast<std::ptrdiff_t>(i),
                         path.end());
      return w;
    }
    here = path[i];
    w.travelled_m += len;
    w.visited.push_back(here);
  }
  w.reached_end = true;
  if (w.visited.empty()) w.visited.push_back(here);
  w.remaining = {here};
  return w;
}

// A path is still good if every point along it (sampled at under half a cell) lies in a
// free cell of the new grid.
bool sampled_path_is_free(const map::DenseGrid& grid, const std::vector<Eigen::Vector3d>& path) {
  const double step = 0.4 * grid.cell_m();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector3d a = path[i];
    const Eigen::Vector3d b = i + 1 < path.size() ? path[i + 1] : path[i];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 0; k <= n; ++k) {
      const auto c = grid.cell_of(a + (b - a) * (static_cast<double>(k) / n));
      if (!c || grid.state(*c) != map::CellState::kFree) return false;
    }
  }
  return true;
}

// The centre of the free cell nearest to p within radius_m, p itself if its own cell is
// free, nothing if there is none (a blank first scan knows no free cell at all).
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
  for (int dz = -rz; dz <= rz; ++dz)
    for (int dy = -r; dy <= r; ++dy)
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
  return best;
}

// Frontier cells 6-connected (4 in 2D) to `seed` through frontier cells, within radius_m.
std::vector<map::CellIndex> connected_frontier(const map::DenseGrid& grid,
                                               const map::CellIndex& seed, double radius_m) {
  std::vector<map::CellIndex> out{seed};
  std::vector<std::uint8_t> seen(grid.size(), 0);
  seen[grid.linear(seed)] = 1;
  const double r2 = std::pow(radius_m / grid.cell_m(), 2);
  for (std::size_t head = 0; head < out.size(); ++head) {
    for (int i = 0; i < map::num_face_neighbours(grid); ++i) {
      const map::CellIndex m = out[head] + map::kFaceNeighbours[i];
      if (!grid.contains(m) || seen[grid.linear(m)]) continue;
      seen[grid.linear(m)] = 1;
      if ((m - seed).squaredNorm() > r2 || !map::is_frontier(grid, m)) continue;
      out.push_back(m);
    }
  }
  return out;
}

Snapshot take_snapshot(int scan, const map::DenseGrid& grid, const Eigen::Vector3d& sensor,
                       const Planner& planner, const std::vector<Eigen::Vector3d>& streamline) {
  Snapshot s;
  s.scan = scan;
  s.cell_m = grid.cell_m();
  s.nx = grid.nx();
  s.ny = grid.ny();
  s.origin_m = grid.origin_m().head<2>();
  s.sensor = sensor;
  s.streamline = streamline;
  const auto cell = grid.cell_of(sensor);
  const int z = cell ? cell->z() : 0;
  s.z_m = grid.center(map::CellIndex(0, 0, z)).z();
  s.phi.resize(static_cast<std::size_t>(s.nx) * s.ny);
  s.state.resize(s.phi.size());
  for (int y = 0; y < s.ny; ++y) {
    for (int x = 0; x < s.nx; ++x) {
      const map::CellIndex c(x, y, z);
      const std::size_t i = static_cast<std::size_t>(y) * s.nx + x;
      const auto phi = planner.potential_at(c);
      s.phi[i] = phi ? *phi : std::nan("");
      const map::CellState st = grid.state(c);
      s.state[i] = map::is_frontier(grid, c) ? 3 : static_cast<std::uint8_t>(st);
    }
  }
  return s;
}

}  // namespace

const char* to_string(Termination t) {
  switch (t) {
    case Termination::kComplete:
      return "complete";
    case Termination::kMaxScans:
      return "max_scans";
    case Termination::kTimeLimit:
      return "time_limit";
    case Termination::kUnreachableFrontiers:
      return "unreachable_frontiers";
  }
  return "unknown";
}

void ExplorerParams::validate() const {
  map.validate();
  if (bounds.isEmpty() || !bounds.min().allFinite() || !bounds.max().allFinite()) {
    throw InvalidArgument("explorer: bounds are empty, inverted or not finite");
  }
  if (!(std::isfinite(scan_spacing_m) && scan_spacing_m > 0.0)) {
    throw InvalidArgument("explorer: scan_spacing_m must be positive");
  }
  if (max_scans < 1) throw InvalidArgument("explorer: max_scans must be at least 1");
  if (!(std::isfinite(time_limit_s) && time_limit_s >= 0.0)) {
    throw InvalidArgument("explorer: time_limit_s must be >= 0");
  }
  if (!(std::isfinite(robot_radius_m) && robot_radius_m >= 0.0)) {
    throw InvalidArgument("explorer: robot_radius_m must be >= 0");
  }
  if (!(std::isfinite(give_up_radius_m) && give_up_radius_m >= 0.0)) {
    throw InvalidArgument("explorer: give_up_radius_m must be >= 0");
  }
  if (max_arrivals_per_target < 1) {
    throw InvalidArgument("explorer: max_arrivals_per_target must be at least 1");
  }
  if (!(std::isfinite(view_standoff_m) && view_standoff_m >= 0.0)) {
    throw InvalidArgument("explorer: view_standoff_m must be >= 0");
  }
  if (!(std::isfinite(relocate_radius_m) && relocate_radius_m >= 0.0)) {
    throw InvalidArgument("explorer: relocate_radius_m must be >= 0");
  }
  if (snapshot_every < 0) throw InvalidArgument("explorer: snapshot_every must be >= 0");
}

map::DenseGrid planning_grid(const map::OccupancyMap& map, const ExplorerParams& params,
                             const Eigen::Vector3d& sensor_position,
                             const std::vector<map::CellIndex>& walled_off) {
  map::GridParams gp;
  gp.bounds = params.bounds;
  map::DenseGrid grid = params.mode_2d ? map::extract_slice(map, sensor_position.z(), gp)
                                       : map::extract_grid(map, gp);
  for (const auto& c : walled_off) {
    // Only while still unknown: a later scan from elsewhere may have seen it after all.
    if (grid.contains(c) && grid.state(c) == map::CellState::kUnknown) {
      grid.set(c, map::CellState::kOccupied);
    }
  }
  // A sensor whose cell has no free neighbour has nowhere to move: its unknown neighbours
  // are walls for planning (a start enclosed on all sides is complete after one scan). A
  // sensor on a frontier with room to move is left to the planner, which looks around.
  if (const auto sc = grid.cell_of(sensor_position);
      sc && grid.state(*sc) == map::CellState::kFree) {
    bool free_neighbour = false;
    for (int i = 0; i < map::num_face_neighbours(grid); ++i) {
      free_neighbour |= grid.state(*sc + map::kFaceNeighbours[i]) == map::CellState::kFree;
    }
    for (int i = 0; i < map::num_face_neighbours(grid) && !free_neighbour; ++i) {
      const map::CellIndex m = *sc + map::kFaceNeighbours[i];
      if (grid.contains(m) && grid.state(m) == map::CellState::kUnknown) {
        grid.set(m, map::CellState::kOccupied);
      }
    }
  }
  if (params.robot_radius_m > 0.0) {
    // Inflate obstacles for motion: free cells within the radius of an occupied cell.
    const int r = static_cast<int>(std::ceil(params.robot_radius_m / grid.cell_m()));
    const double r2 = std::pow(params.robot_radius_m / grid.cell_m(), 2);
    const auto sensor_cell = grid.cell_of(sensor_position);
    std::vector<std::size_t> inflate;
    const int rz = grid.is_2d() ? 0 : r;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      if (grid.state(i) != map::CellState::kFree) continue;
      const map::CellIndex c = grid.unlinear(i);
      if (sensor_cell && c == *sensor_cell) continue;
      bool near = false;
      for (int dz = -rz; dz <= rz && !near; ++dz)
        for (int dy = -r; dy <= r && !near; ++dy)
          for (int dx = -r; dx <= r && !near; ++dx) {
            if (dx * dx + dy * dy + dz * dz > r2) continue;
            const map::CellIndex m = c + map::CellIndex(dx, dy, dz);
            near = grid.contains(m) && grid.state(m) == map::CellState::kOccupied;
          }
      if (near) inflate.push_back(i);
    }
    for (std::size_t i : inflate) grid.set(i, map::CellState::kOccupied);
  }
  return grid;
}

Explorer::Explorer(const ExplorerParams& params, DepthSource& sensor, Planner& planner,
                   CoverageProbe coverage)
    : params_(params), sensor_(sensor), planner_(planner), coverage_(std::move(coverage)) {
  params_.validate();
}

ExplorationResult Explorer::run(const Eigen::Vector3d& start_position, double start_yaw_deg,
                                double start_pitch_deg, const ProgressCallback& progress) {
  if (!start_position.allFinite() || !std::isfinite(start_yaw_deg) ||
      !std::isfinite(start_pitch_deg)) {
    throw InvalidArgument("explorer: the start pose has a NaN");
  }
  if (!params_.bounds.contains(start_position)) {
    throw InvalidArgument("explorer: the start position is outside the bounds");
  }
  const auto t_start = Clock::now();
  ExplorationResult r;
  r.map = map::OccupancyMap(params_.map);
  const PinholeIntrinsics intrinsics = sensor_.intrinsics();
  const double max_range = sensor_.max_range_m();

  // The true pose: where the simulator has moved the camera.
  Eigen::Vector3d position = start_position;
  double yaw = start_yaw_deg;
  double pitch = params_.mode_2d ? 0.0 : start_pitch_deg;
  // The pose the map is built at and planned from: the source's estimate (the true pose for
  // a source that knows it). It starts at the true start pose and, between scans, is moved
  // by the same motion as the true camera (dead reckoning on the commanded path).
  Eigen::Isometry3d estimate = camera_pose(position, yaw, pitch);
  r.path.push_back({position, position, yaw, pitch, true, 0.0});

  std::vector<map::CellIndex> walled_off;  // unknown cells treated as solid
  std::size_t given_up = 0;                // frontier cells given up
  std::map<std::size_t, int> arrivals;     // frontier cell (linear index) -> arrivals there
  // The path being followed. It is kept across scans while it stays good (free all along,
  // its target still a frontier), so the camera goes where it chose to go instead of
  // dithering between streamlines as the source moves; a path obstructed by newly seen
  // obstacles is replaced (the discontinuities of the paper's Fig. 4).
  struct Course {
    std::vector<Eigen::Vector3d> path;
    Eigen::Vector3d view = Eigen::Vector3d::UnitX();
    std::optional<map::CellIndex> target;
    /// The centre of the target's unknown side: what the course goes to see.
    std::optional<Eigen::Vector3d> aim;
  };
  std::optional<Course> course;
  constexpr int kStuckScans = 8;
  std::deque<Eigen::Vector3d> recent;  // the last scan positions
  double squared_error_sum = 0.0;      // of estimated against true scan positions

  while (true) {
    // Scan and Integrate, at the pose the source reports (true or estimated).
    const Eigen::Isometry3d true_pose = camera_pose(position, yaw, pitch);
    auto t0 = Clock::now();
    Scan scan = sensor_.capture(true_pose);
    r.time_s.sense += seconds_since(t0);
    if (scan.pose_valid) {
      validate_pose(scan.T_world_camera, "explorer: the depth source's pose");
      estimate = scan.T_world_camera;
    } else {
      ++r.pose_failures;  // keep the dead-reckoned estimate; the depth is not integrated
    }
    t0 = Clock::now();
    if (scan.pose_valid) r.map.integrate_depth(scan.depth, intrinsics, estimate, max_range);
    r.time_s.integrate += seconds_since(t0);
    ++r.scans;
    r.integration_ops = r.map.integration_ops();
    // Where the planner thinks the camera is, and the drift that maps that frame to the
    // true world (exactly the identity with true poses, so no rounding creeps in).
    Eigen::Vector3d here = estimate.translation();
    if (params_.mode_2d) here.z() = start_position.z();
    r.path.back().estimated_position = here;
    squared_error_sum += (here - position).squaredNorm();
    const bool exact_pose = estimate.matrix() == true_pose.matrix();
    const Eigen::Isometry3d to_true = exact_pose
                                          ? Eigen::Isometry3d::Identity()
                                          : Eigen::Isometry3d(true_pose * estimate.inverse());
    double here_yaw = yaw, here_pitch = pitch;
    if (!exact_pose) view_angles(estimate.linear().col(2), here_yaw, here_pitch);

    // Boundaries: the planning grid. Frontier cells reached often enough without being
    // cleared (e.g. no camera pose can see past them) are walled off, never looped on.
    t0 = Clock::now();
    map::DenseGrid grid = planning_grid(r.map, params_, here, walled_off);
    // Where planning starts: the believed camera position, unless pose drift has put it in
    // a wall or in unknown space of its own map, where no streamline or search can start;
    // then the nearest free cell within relocate_radius_m (the map is in the estimate's
    // frame, so that is where the camera most probably is). Never with true poses, whose
    // camera cell is always free: the rays start there.
    const Eigen::Vector3d believed = here;
    if (const auto free_point = nearest_free_point(grid, here, params_.relocate_radius_m);
        free_point && *free_point != here) {
      here = *free_point;
      ++r.relocations;
      grid = planning_grid(r.map, params_, here, walled_off);
    }
    bool walled_more = false;
    for (auto& [cell_linear, n] : arrivals) {
      if (n < params_.max_arrivals_per_target) continue;
      n = 0;
      const map::CellIndex c = grid.unlinear(cell_linear);
      if (!map::is_frontier(grid, c)) continue;
      // Giving up a frontier cell treats the unknown beyond it as solid: the free cell
      // stays free (and traversable) but no longer draws the planner.
      for (const auto& g : connected_frontier(grid, c, params_.give_up_radius_m)) {
        ++given_up;
        for (int i = 0; i < map::num_face_neighbours(grid); ++i) {
          const map::CellIndex m = g + map::kFaceNeighbours[i];
          if (grid.contains(m) && grid.state(m) == map::CellState::kUnknown) {
            walled_off.push_back(m);
          }
        }
      }
      walled_more = true;
    }
    if (walled_more) {
      for (const auto& c : walled_off) {
        if (grid.state(c) == map::CellState::kUnknown) grid.set(c, map::CellState::kOccupied);
      }
    }
    r.frontier_cells_left = count_frontier(grid);
    r.unreachable_frontier_cells = given_up;
    r.time_s.grid += seconds_since(t0);

    if (coverage_) {
      const CoverageSample cov = coverage_(r.map);
      r.explored_surface_fraction = cov.surface_fraction;
      r.explored_volume_fraction = cov.volume_fraction;
    }

    TraceRow row;
    row.scan = r.scans;
    row.length_m = r.path_length_m;
    row.frontier_cells = r.frontier_cells_left;
    row.surface_fraction = r.explored_surface_fraction;
    row.volume_fraction = r.explored_volume_fraction;
    row.integration_ops = r.integration_ops;

    auto finish = [&](Termination t, std::string msg) {
      r.termination = t;
      r.message = std::move(msg);
      r.trace.push_back(row);
      r.ate_m = std::sqrt(squared_error_sum / r.scans);
      r.drift_percent =
          r.path_length_m > 0.0 ? 100.0 * (believed - position).norm() / r.path_length_m : 0.0;
      r.time_s.total = seconds_since(t_start);
      if (progress) progress(r);
    };

    // Solve and Plan.
    const PlanResult plan = planner_.plan({grid, here, here_yaw, here_pitch});
    ++r.replans;
    r.planning_ops += plan.planning_ops;
    r.fallbacks += plan.fallbacks;
    r.time_s.solve += plan.solve_time_s;
    r.time_s.plan += plan.plan_time_s;
    row.solve_iterations = plan.solve_iterations;
    row.solve_time_s = plan.solve_time_s;
    row.planning_ops = plan.planning_ops;
    row.fallbacks = plan.fallbacks;

    if (params_.snapshot_every > 0 && (r.scans - 1) % params_.snapshot_every == 0) {
      r.snapshots.push_back(take_snapshot(r.scans, grid, here, planner_, plan.path));
    }

    if (plan.status == PlanStatus::kNoFrontier) {
      std::ostringstream msg;
      if (given_up == 0) {
        msg << "no reachable frontier voxel is left";
        if (r.frontier_cells_left > 0) {
          msg << " (" << r.frontier_cells_left
              << " frontier cells lie in free space not connected to the sensor)";
        }
        finish(Termination::kComplete, msg.str());
      } else {
        msg << given_up
            << " frontier cells could not be cleared from any pose reached and were given up";
        finish(Termination::kUnreachableFrontiers, msg.str());
      }
      return r;
    }
    if (plan.status == PlanStatus::kUnreachable) {
      finish(Termination::kUnreachableFrontiers,
             "frontiers remain but none can be reached: " + plan.message);
      r.unreachable_frontier_cells = r.frontier_cells_left;
      return r;
    }
    if (r.scans >= params_.max_scans) {
      finish(Termination::kMaxScans, "stopped after " + std::to_string(r.scans) + " scans");
      return r;
    }
    if (params_.time_limit_s > 0.0 && seconds_since(t_start) >= params_.time_limit_s) {
      finish(Termination::kTimeLimit, "stopped after the time limit");
      return r;
    }
    r.trace.push_back(row);
    r.time_s.total = seconds_since(t_start);
    if (progress) progress(r);

    // A course that keeps the camera within a cell or two for several scans (a streamline
    // caught in a corner) is treated as an arrival at its target, so it cannot loop.
    recent.push_back(here);
    if (recent.size() > static_cast<std::size_t>(kStuckScans)) recent.pop_front();
    bool stuck = false;
    if (course && recent.size() == static_cast<std::size_t>(kStuckScans)) {
      double spread = 0.0;
      for (const auto& q : recent) spread = std::max(spread, (q - recent.front()).norm());
      stuck = spread < 2.0 * grid.cell_m();
      if (stuck) {
        if (course->target) ++arrivals[grid.linear(*course->target)];
        recent.clear();
      }
    }
    // A kept course continues from where the camera is now believed to be.
    if (course && !course->path.empty()) course->path.front() = here;
    const bool keep_course = !stuck && course && course->path.size() > 1 &&
                             sampled_path_is_free(grid, course->path) &&
                             (!course->target || map::is_frontier(grid, *course->target));
    if (!keep_course) {
      course = Course{plan.path, plan.goal_view_direction, plan.target, std::nullopt};
      if (plan.target) {
        course->aim = grid.center(*plan.target) + grid.cell_m() * into_unknown(grid, *plan.target);
      }
      if (plan.ends_in_target && course->aim && params_.view_standoff_m > 0.0) {
        // Look at the target from a standoff (see ExplorerParams::view_standoff_m), from the
        // last point of the path that far from its unknown side.
        const auto it = arrivals.find(grid.linear(*plan.target));
        const int tries = it == arrivals.end() ? 0 : std::min(it->second, 30);
        const double standoff = std::ldexp(params_.view_standoff_m, -tries);
        course->path = stop_short(course->path, *course->aim, standoff);
        const Eigen::Vector3d look = *course->aim - course->path.back();
        if (look.norm() > 1e-9) course->view = look.normalized();
      }
    }

    // Move along the path to the next scan pose: the planned path is in the estimated frame,
    // the true camera makes the same motion.
    // A relocated start is first reached from where the camera is believed to be.
    std::vector<Eigen::Vector3d> route = course->path;
    if (believed != here) route.insert(route.begin(), believed);
    const WalkResult w = walk(route, params_.scan_spacing_m);
    const std::size_t move_begin = r.path.size() - 1;  // the scan pose the move starts from
    Eigen::Vector3d prev = position;
    Eigen::Vector3d prev_est = believed;
    for (std::size_t i = 0; i < w.visited.size(); ++i) {
      Eigen::Vector3d p = to_true * w.visited[i];
      if (params_.mode_2d) p.z() = start_position.z();
      r.path_length_m += (p - prev).norm();
      prev = p;
      prev_est = w.visited[i];
      if (i + 1 < w.visited.size()) {
        double y = yaw, pt = pitch;
        const Eigen::Vector3d d = to_true.linear() * (w.visited[i + 1] - w.visited[i]);
        if (d.norm() > 1e-9) view_angles(d, y, pt);
        r.path.push_back({p, prev_est, y, params_.mode_2d ? 0.0 : pt, false, r.path_length_m});
      }
    }
    position = prev;
    // At the path's end look into the unknown; on the way, at the target once it is in
    // range and in sight (see ExplorerParams::look_at_target), else along the path.
    Eigen::Vector3d look_est = w.reached_end ? course->view : w.direction;
    if (!w.reached_end && params_.look_at_target && course->aim &&
        (*course->aim - prev_est).norm() <= sensor_.max_range_m() &&
        segment_is_free(grid, prev_est, grid.center(*course->target), grid.cell_of(prev_est))) {
      look_est = *course->aim - prev_est;
    }
    Eigen::Vector3d look = to_true.linear() * look_est;
    if (params_.mode_2d) look.z() = 0.0;
    if (look.norm() > 1e-9) view_angles(look, yaw, pitch);
    if (params_.mode_2d) pitch = 0.0;
    r.path.push_back({position, prev_est, yaw, pitch, true, r.path_length_m});
    t0 = Clock::now();
    pass_through_motion(r.path, move_begin);
    r.time_s.sense += seconds_since(t0);  // a tracking source renders and tracks here too
    estimate = to_true.inverse() * camera_pose(position, yaw, pitch);
    if (w.reached_end) {
      if (course->target) ++arrivals[grid.linear(*course->target)];
      course.reset();
    } else {
      course->path = w.remaining;
    }
  }
}

void Explorer::pass_through_motion(const std::vector<PathPose>& path, std::size_t begin) {
  const double step_m = sensor_.pass_spacing_m();
  const double step_deg = sensor_.pass_spacing_deg();
  if (step_m <= 0.0 && step_deg <= 0.0) return;
  // Every pose from path[begin] (the last scan) to path.back() (the next scan, captured
  // separately), in steps of at most step_m of travel and step_deg of turn.
  for (std::size_t i = begin; i + 1 < path.size(); ++i) {
    const PathPose& a = path[i];
    const PathPose& b = path[i + 1];
    const double dyaw = std::remainder(b.yaw_deg - a.yaw_deg, 360.0);
    const double dpitch = b.pitch_deg - a.pitch_deg;
    const double dist = (b.position - a.position).norm();
    int n = 1;
    if (step_m > 0.0) n = std::max(n, static_cast<int>(std::ceil(dist / step_m)));
    if (step_deg > 0.0) {
      n = std::max(
          n, static_cast<int>(std::ceil(std::max(std::abs(dyaw), std::abs(dpitch)) / step_deg)));
    }
    const bool last = i + 2 == path.size();
    for (int k = 1; k < (last ? n : n + 1); ++k) {
      const double t = static_cast<double>(k) / n;
      sensor_.pass_through(camera_pose(a.position + t * (b.position - a.position),
                                       a.yaw_deg + t * dyaw, a.pitch_deg + t * dpitch));
    }
  }
}

}  // namespace harmex::explore
