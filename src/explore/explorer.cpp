#include "harmex/explore/explorer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "harmex/core/error.hpp"
#include "harmex/explore/course.hpp"
#include "harmex/explore/give_up_policy.hpp"
#include "harmex/explore/planning_grid.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/path_utils.hpp"
#include "scan_recorder.hpp"

namespace harmex::explore {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Snapshot take_snapshot(int scan, const map::DenseGrid& grid, const Eigen::Vector3d& sensor,
                       const plan::Planner& planner,
                       const std::vector<Eigen::Vector3d>& streamline) {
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

// Hands the source the poses between path[begin] (the last scan) and path.back() (the next
// scan, captured separately), in steps of at most its pass spacing (see DepthSource).
void pass_through_motion(DepthSource& sensor, const std::vector<PathPose>& path,
                         std::size_t begin) {
  const double step_m = sensor.pass_spacing_m();
  const double step_deg = sensor.pass_spacing_deg();
  if (step_m <= 0.0 && step_deg <= 0.0) return;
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
      sensor.pass_through(camera_pose(a.position + t * (b.position - a.position),
                                      a.yaw_deg + t * dyaw, a.pitch_deg + t * dpitch));
    }
  }
}

// The true camera pose (where the simulator has moved the camera) and the loop's belief of
// it: the source's estimate (the true pose for a source that knows it). The estimate starts
// at the true start pose and, between scans, is moved by the same motion as the true camera
// (dead reckoning on the commanded path).
struct Poses {
  Eigen::Vector3d position;  ///< true
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
  /// Maps the estimate's frame to the true world: exactly the identity with true poses, so
  /// no rounding creeps in.
  Eigen::Isometry3d to_true = Eigen::Isometry3d::Identity();
  Eigen::Vector3d believed = Eigen::Vector3d::Zero();  ///< the estimate's position
  double believed_yaw_deg = 0.0;
  double believed_pitch_deg = 0.0;
  double squared_error_sum = 0.0;  ///< of believed against true scan positions

  Eigen::Isometry3d true_pose() const { return camera_pose(position, yaw_deg, pitch_deg); }

  // Takes a scan's pose as the belief (a lost pose keeps the dead-reckoned one). In 2D the
  // belief stays on the start plane.
  void believe(const Scan& scan, const std::optional<double>& plane_z) {
    if (scan.pose_valid) {
      validate_pose(scan.T_world_camera, "explorer: the depth source's pose");
      estimate = scan.T_world_camera;
    }
    believed = estimate.translation();
    if (plane_z) believed.z() = *plane_z;
    squared_error_sum += (believed - position).squaredNorm();
    const Eigen::Isometry3d truth = true_pose();
    const bool exact = estimate.matrix() == truth.matrix();
    to_true = exact ? Eigen::Isometry3d::Identity() : Eigen::Isometry3d(truth * estimate.inverse());
    believed_yaw_deg = yaw_deg;
    believed_pitch_deg = pitch_deg;
    if (!exact) view_angles(estimate.linear().col(2), believed_yaw_deg, believed_pitch_deg);
  }
};

// One run of the loop: its state, and a method for each step of the paper's loop.
class Run {
 public:
  Run(const ExplorerParams& params, DepthSource& sensor, plan::Planner& planner,
      const CoverageProbe& coverage, const ProgressCallback& progress,
      const Eigen::Vector3d& start_position, double start_yaw_deg, double start_pitch_deg);

  /// Scan at the true pose, Integrate at the pose the source reports, measure coverage.
  void scan_and_integrate();
  /// Boundaries: the planning grid from the believed (or relocated) camera position, with
  /// the frontiers given up so far walled off.
  map::DenseGrid boundaries();
  /// Solve and Plan path from where planning starts.
  plan::PlanResult plan_path(const map::DenseGrid& grid);
  /// Ends the run if the plan (none while the course is kept) or a limit says so; else
  /// records the scan and returns false.
  bool terminated(const std::optional<plan::PlanResult>& plan);
  /// True while the course stays good (ExplorerParams::plan_on_course: it is kept without
  /// planning); a course caught in a corner counts as an arrival and is dropped.
  bool keep_course(const map::DenseGrid& grid);
  /// Takes the plan's course.
  void take_course(const map::DenseGrid& grid, const plan::PlanResult& plan);
  /// Move: walks the course to the next scan pose and chooses where to look there.
  void move_along_course(const map::DenseGrid& grid);

  ExplorationResult take_result() { return std::move(r_); }
  void set_stop_request(const StopRequest* stop) { stop_ = stop; }

 private:
  std::optional<std::pair<Termination, std::string>> termination(
      const std::optional<plan::PlanResult>& plan) const;
  std::optional<std::pair<Termination, std::string>> limit_reached() const;
  void record_kept_course();
  TraceRow scan_row() const;
  void finish(Termination t, std::string message);
  Eigen::Vector3d walk_camera(const Walk& w);
  Eigen::Vector3d look_direction(const map::DenseGrid& grid, const Walk& w,
                                 const Eigen::Vector3d& at) const;

  const ExplorerParams& params_;
  DepthSource& sensor_;
  plan::Planner& planner_;
  const CoverageProbe& coverage_;
  const ProgressCallback& progress_;
  const Clock::time_point t_start_ = Clock::now();
  const PinholeIntrinsics intrinsics_;
  const double max_range_m_;
  std::optional<double> plane_z_;  ///< 2D: the start's plane
  ExplorationResult r_;
  Poses poses_;
  /// Where planning starts: the believed position, unless pose drift put it in a wall or in
  /// unknown space of its own map (see ExplorerParams::relocate_radius_m).
  Eigen::Vector3d here_ = Eigen::Vector3d::Zero();
  GiveUpPolicy give_up_;
  std::optional<Course> course_;
  TraceRow row_;
  double grid_time_s_ = 0.0;              ///< this scan's Boundaries
  std::optional<ScanRecorder> recorder_;  ///< ExplorerParams::record_scans
  const StopRequest* stop_ = nullptr;
};

Run::Run(const ExplorerParams& params, DepthSource& sensor, plan::Planner& planner,
         const CoverageProbe& coverage, const ProgressCallback& progress,
         const Eigen::Vector3d& start_position, double start_yaw_deg, double start_pitch_deg)
    : params_(params),
      sensor_(sensor),
      planner_(planner),
      coverage_(coverage),
      progress_(progress),
      intrinsics_(sensor.intrinsics()),
      max_range_m_(sensor.max_range_m()),
      give_up_(params.max_arrivals_per_target, params.give_up_radius_m) {
  r_.map = map::OccupancyMap(params_.map);
  if (params_.record_scans) {
    recorder_.emplace(r_.map, params_.bounds, intrinsics_, max_range_m_, r_.recording);
  }
  if (params_.mode_2d) plane_z_ = start_position.z();
  poses_.position = start_position;
  poses_.yaw_deg = start_yaw_deg;
  poses_.pitch_deg = params_.mode_2d ? 0.0 : start_pitch_deg;
  poses_.estimate = poses_.true_pose();
  r_.path.push_back({start_position, start_position, poses_.yaw_deg, poses_.pitch_deg, true, 0.0});
}

void Run::scan_and_integrate() {
  auto t0 = Clock::now();
  const Scan scan = sensor_.capture(poses_.true_pose());
  r_.time_s.sense += seconds_since(t0);
  if (!scan.pose_valid) ++r_.pose_failures;  // the depth is not integrated
  poses_.believe(scan, plane_z_);
  t0 = Clock::now();
  if (scan.pose_valid) {
    r_.map.integrate_depth(scan.depth, intrinsics_, poses_.estimate, max_range_m_);
  }
  r_.time_s.integrate += seconds_since(t0);
  ++r_.scans;
  const map::IntegrationStats& integrated = r_.map.integration_totals();
  r_.integration_ops = integrated.ops();
  r_.integration_traced_rays = integrated.traced_rays;
  r_.integration_cell_steps = integrated.ray_steps;
  r_.path.back().estimated_position = poses_.believed;
  if (coverage_) {
    const CoverageSample cov = coverage_(r_.map);
    r_.explored_surface_fraction = cov.surface_fraction;
    r_.explored_volume_fraction = cov.volume_fraction;
  }
}

map::DenseGrid Run::boundaries() {
  const auto t0 = Clock::now();
  here_ = poses_.believed;
  map::DenseGrid grid = planning_grid(r_.map, params_, here_, give_up_.walled_off());
  // Never with true poses, whose camera cell is always free: the rays start there.
  if (const auto free_point = nearest_free_point(grid, here_, params_.relocate_radius_m);
      free_point && *free_point != here_) {
    here_ = *free_point;
    ++r_.relocations;
    grid = planning_grid(r_.map, params_, here_, give_up_.walled_off());
  }
  give_up_.apply(grid);
  const std::vector<map::CellIndex> frontier = map::frontier_cells(grid);
  r_.frontier_cells_left = frontier.size();
  r_.unreachable_frontier_cells = give_up_.given_up_cells();
  const std::vector<map::CellIndex>& walled = give_up_.walled_off();
  for (std::size_t i = r_.given_up_cells.size(); i < walled.size(); ++i) {
    r_.given_up_cells.push_back(grid.center(walled[i]));
  }
  grid_time_s_ = seconds_since(t0);
  r_.time_s.grid += grid_time_s_;
  // The scan's pose is the path's last (the start, or where the last move ended).
  if (recorder_) {
    recorder_->record(r_.scans, r_.path.size() - 1, r_.map, grid, frontier, r_.recording);
  }
  return grid;
}

plan::PlanResult Run::plan_path(const map::DenseGrid& grid) {
  plan::PlanResult planned =
      planner_.plan({grid, here_, poses_.believed_yaw_deg, poses_.believed_pitch_deg});
  ++r_.replans;
  r_.planning_ops += planned.planning_ops;
  r_.planning_cell_steps += planned.planning_cell_steps;
  r_.planning_search_expansions += planned.search_expansions;
  r_.fallbacks += planned.fallbacks;
  r_.time_s.solve += planned.solve_time_s;
  r_.time_s.plan += planned.plan_time_s;
  r_.solves += planned.solves;
  row_ = scan_row();
  row_.planned = true;
  row_.solves = planned.solves;
  row_.solve_iterations = planned.solve_iterations;
  row_.solve_time_s = planned.solve_time_s;
  row_.plan_time_s = planned.plan_time_s;
  row_.planning_ops = planned.planning_ops;
  row_.fallbacks = planned.fallbacks;
  if (params_.snapshot_every > 0 && (r_.scans - 1) % params_.snapshot_every == 0) {
    r_.snapshots.push_back(take_snapshot(r_.scans, grid, here_, planner_, planned.path));
  }
  return planned;
}

std::optional<std::pair<Termination, std::string>> Run::termination(
    const std::optional<plan::PlanResult>& planned) const {
  if (!planned) return limit_reached();
  const plan::PlanResult& plan = *planned;
  const std::size_t given_up = give_up_.given_up_cells();
  if (plan.status == plan::PlanStatus::kNoFrontier && given_up > 0) {
    return std::pair{Termination::kUnreachableFrontiers,
                     std::to_string(given_up) +
                         " frontier cells could not be cleared from any pose reached and were "
                         "given up"};
  }
  if (plan.status == plan::PlanStatus::kNoFrontier) {
    std::ostringstream msg;
    msg << "no reachable frontier voxel is left";
    if (r_.frontier_cells_left > 0) {
      msg << " (" << r_.frontier_cells_left
          << " frontier cells lie in free space not connected to the sensor)";
    }
    return std::pair{Termination::kComplete, msg.str()};
  }
  if (plan.status == plan::PlanStatus::kUnreachable) {
    return std::pair{Termination::kUnreachableFrontiers,
                     "frontiers remain but none can be reached: " + plan.message};
  }
  return limit_reached();
}

std::optional<std::pair<Termination, std::string>> Run::limit_reached() const {
  if (stop_ != nullptr && *stop_ && (*stop_)()) {
    return std::pair{Termination::kInterrupted,
                     "interrupted after " + std::to_string(r_.scans) + " scans"};
  }
  if (r_.scans >= params_.max_scans) {
    return std::pair{Termination::kMaxScans,
                     "stopped after " + std::to_string(r_.scans) + " scans"};
  }
  if (params_.time_limit_s > 0.0 && seconds_since(t_start_) >= params_.time_limit_s) {
    return std::pair{Termination::kTimeLimit, std::string("stopped after the time limit")};
  }
  return std::nullopt;
}

bool Run::terminated(const std::optional<plan::PlanResult>& plan) {
  if (auto t = termination(plan)) {
    if (plan && plan->status == plan::PlanStatus::kUnreachable) {
      r_.unreachable_frontier_cells = r_.frontier_cells_left;
    }
    finish(t->first, std::move(t->second));
    return true;
  }
  r_.trace.push_back(row_);
  r_.time_s.total = seconds_since(t_start_);
  if (progress_) progress_(r_);
  return false;
}

void Run::finish(Termination t, std::string message) {
  r_.termination = t;
  r_.message = std::move(message);
  r_.trace.push_back(row_);
  r_.ate_m = std::sqrt(poses_.squared_error_sum / r_.scans);
  r_.drift_percent = r_.path_length_m > 0.0
                         ? 100.0 * (poses_.believed - poses_.position).norm() / r_.path_length_m
                         : 0.0;
  r_.time_s.total = seconds_since(t_start_);
  if (progress_) progress_(r_);
}

// The trace row of this scan: what the scan saw and what building the grid took.
TraceRow Run::scan_row() const {
  TraceRow row;
  row.scan = r_.scans;
  row.length_m = r_.path_length_m;
  row.frontier_cells = r_.frontier_cells_left;
  row.surface_fraction = r_.explored_surface_fraction;
  row.volume_fraction = r_.explored_volume_fraction;
  row.integration_ops = r_.integration_ops;
  row.grid_time_s = grid_time_s_;
  return row;
}

// A scan on a kept course: no plan, so its trace row says only what the scan saw.
void Run::record_kept_course() {
  ++r_.plans_skipped;
  row_ = scan_row();
}

bool Run::keep_course(const map::DenseGrid& grid) {
  const bool stuck = give_up_.stuck(here_, course_.has_value(), grid.cell_m());
  if (stuck && course_->target) give_up_.record_arrival(grid, *course_->target);
  // A kept course continues from where planning starts now.
  if (course_ && !course_->path.empty()) course_->path.front() = here_;
  if (stuck || !course_ || !course_->still_good(grid)) {
    course_.reset();
    return false;
  }
  if (params_.plan_on_course) return false;
  record_kept_course();
  return true;
}

void Run::take_course(const map::DenseGrid& grid, const plan::PlanResult& plan) {
  if (course_) return;  // still good: planned on it only to measure (plan_on_course)
  course_ = Course::from_plan(plan, grid);
  if (plan.ends_in_target && course_->aim && params_.view_standoff_m > 0.0) {
    // Halved after each arrival that left the target a frontier (ExplorerParams).
    const int tries = std::min(give_up_.arrivals_at(grid, *plan.target), 30);
    course_->stand_off(std::ldexp(params_.view_standoff_m, -tries));
  }
}

// Moves the true camera by the motion of the walk (planned in the estimate's frame) and
// records the poses passed; returns where the camera is now believed to be.
Eigen::Vector3d Run::walk_camera(const Walk& w) {
  Eigen::Vector3d prev = poses_.position;
  Eigen::Vector3d prev_believed = poses_.believed;
  for (std::size_t i = 0; i < w.visited.size(); ++i) {
    Eigen::Vector3d p = poses_.to_true * w.visited[i];
    if (plane_z_) p.z() = *plane_z_;
    r_.path_length_m += (p - prev).norm();
    prev = p;
    prev_believed = w.visited[i];
    if (i + 1 < w.visited.size()) {
      double yaw = poses_.yaw_deg, pitch = poses_.pitch_deg;
      const Eigen::Vector3d d = poses_.to_true.linear() * (w.visited[i + 1] - w.visited[i]);
      if (d.norm() > 1e-9) view_angles(d, yaw, pitch);
      r_.path.push_back({p, prev_believed, yaw, plane_z_ ? 0.0 : pitch, false, r_.path_length_m});
    }
  }
  poses_.position = prev;
  return prev_believed;
}

// At the course's end look into the unknown; on the way, at the target once it is in range
// and in sight (ExplorerParams::look_at_target), else along the path. In the estimate's frame.
Eigen::Vector3d Run::look_direction(const map::DenseGrid& grid, const Walk& w,
                                    const Eigen::Vector3d& at) const {
  if (w.reached_end) return course_->view;
  if (params_.look_at_target && course_->aim && (*course_->aim - at).norm() <= max_range_m_ &&
      plan::segment_is_free(grid, at, grid.center(*course_->target), grid.cell_of(at))) {
    return *course_->aim - at;
  }
  return w.direction;
}

void Run::move_along_course(const map::DenseGrid& grid) {
  // A relocated start is first reached from where the camera is believed to be.
  std::vector<Eigen::Vector3d> route = course_->path;
  if (poses_.believed != here_) route.insert(route.begin(), poses_.believed);
  const Walk w = walk(route, params_.scan_spacing_m);
  const std::size_t move_begin = r_.path.size() - 1;  // the scan pose the move starts from
  const Eigen::Vector3d at = walk_camera(w);
  Eigen::Vector3d look = poses_.to_true.linear() * look_direction(grid, w, at);
  if (plane_z_) look.z() = 0.0;
  if (look.norm() > 1e-9) view_angles(look, poses_.yaw_deg, poses_.pitch_deg);
  if (plane_z_) poses_.pitch_deg = 0.0;
  r_.path.push_back(
      {poses_.position, at, poses_.yaw_deg, poses_.pitch_deg, true, r_.path_length_m});
  const auto t0 = Clock::now();
  pass_through_motion(sensor_, r_.path, move_begin);
  r_.time_s.sense += seconds_since(t0);  // a tracking source renders and tracks here too
  poses_.estimate = poses_.to_true.inverse() * poses_.true_pose();
  if (!w.reached_end) {
    course_->path = w.remaining;
    return;
  }
  if (course_->target) give_up_.record_arrival(grid, *course_->target);
  course_.reset();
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
    case Termination::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

Explorer::Explorer(const ExplorerParams& params, DepthSource& sensor, plan::Planner& planner,
                   CoverageProbe coverage)
    : params_(params), sensor_(sensor), planner_(planner), coverage_(std::move(coverage)) {
  params_.validate();
}

// The paper's loop (section II): Scan, Integrate, Boundaries, Solve, Plan path, Move.
ExplorationResult Explorer::run(const Eigen::Vector3d& start_position, double start_yaw_deg,
                                double start_pitch_deg, const ProgressCallback& progress) {
  if (!start_position.allFinite() || !std::isfinite(start_yaw_deg) ||
      !std::isfinite(start_pitch_deg)) {
    throw InvalidArgument("explorer: the start pose has a NaN");
  }
  if (!params_.bounds.contains(start_position)) {
    throw InvalidArgument("explorer: the start position is outside the bounds");
  }
  Run run(params_, sensor_, planner_, coverage_, progress, start_position, start_yaw_deg,
          start_pitch_deg);
  run.set_stop_request(&stop_);
  while (true) {
    run.scan_and_integrate();
    const map::DenseGrid grid = run.boundaries();
    // Solve and Plan path only when the plan can change: not while the course is good.
    std::optional<plan::PlanResult> planned;
    if (!run.keep_course(grid)) planned = run.plan_path(grid);
    if (run.terminated(planned)) return run.take_result();
    if (planned) run.take_course(grid, *planned);
    run.move_along_course(grid);
  }
}

}  // namespace harmex::explore
