// The exploration loop (paper section II): Scan, Integrate, Boundaries, Solve, Plan path,
// Move, repeated until no reachable frontier voxel is left. The loop takes a DepthSource
// (the simulated camera, later the stereo pipeline) and a Planner, and knows nothing of
// which planner or sensor it runs.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "harmex/core/camera.hpp"
#include "harmex/explore/planner.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/map/occupancy_map.hpp"

namespace harmex::explore {

/// One scan from a DepthSource: the depth image and the pose it is integrated at and
/// planned from. That is the true pose for a source that knows it (the simulator), or the
/// source's own estimate (visual odometry, paper section V-2).
struct Scan {
  DepthImage depth;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  /// False if the source lost its pose (e.g. tracking failed on a blank view): the depth is
  /// not integrated and the loop keeps its last pose.
  bool pose_valid = true;
};

/// Where depth comes from. The loop moves the true camera; capture() is called at every scan
/// pose and pass_through() at the poses in between (every pass_spacing_m() and
/// pass_spacing_deg() of motion), so a source that tracks its own pose sees the motion in
/// small steps. Both take the true pose T_world_camera (the simulator renders from it).
class DepthSource {
 public:
  virtual ~DepthSource() = default;
  virtual PinholeIntrinsics intrinsics() const = 0;
  virtual double max_range_m() const = 0;
  virtual Scan capture(const Eigen::Isometry3d& T_world_camera) = 0;
  /// A pose the camera passes between scans; sources that do not track ignore it.
  virtual void pass_through(const Eigen::Isometry3d& /*T_world_camera*/) {}
  /// Spacing of pass_through() calls along the motion; 0: none (the default).
  virtual double pass_spacing_m() const { return 0.0; }
  virtual double pass_spacing_deg() const { return 0.0; }
};

/// Ground-truth coverage, measured by the caller's simulator against the true world.
struct CoverageSample {
  double surface_fraction = 0.0;
  double volume_fraction = 0.0;
};
using CoverageProbe = std::function<CoverageSample(const map::OccupancyMap&)>;

struct ExplorerParams {
  map::MapParams map;               ///< resolution_m comes from the world
  Eigen::AlignedBox3d bounds;       ///< the part to explore; cells outside are walls
  double scan_spacing_m = 0.5;      ///< take a scan every this much path
  int max_scans = 3000;             ///< stop with `max_scans` after this many scans
  double time_limit_s = 0.0;        ///< stop with `time_limit` after this long (0: none)
  bool mode_2d = false;             ///< explore the horizontal plane of the start (Eq. 7)
  double robot_radius_m = 0.0;      ///< obstacles inflated by this for motion (0: a point)
  int max_arrivals_per_target = 5;  ///< arrivals at a frontier that stays one before it is
                                    ///< given up (marked unreachable)
  double give_up_radius_m = 1.0;    ///< giving up a target gives up the frontier cells
                                    ///< connected to it within this distance
  /// A course that ends in its target frontier cell (harmonic, nearest-frontier) may stop
  /// this far (straight line) short of the cell's unknown side and look at it from there,
  /// instead of from inside the cell, a tenth of a cell from the unseen surface. Halved after
  /// each arrival that left the cell a frontier, so a cell that is only visible from close by
  /// is still reached. 0 (the paper: the streamline's end, looking into the unknown): with
  /// look_at_target the camera already sees the target on the way, and a standoff took more
  /// scans, measured on paper_room (harmonic): 78 scans at 0, 90 at 1 m, 97 at 1.5 m, 127
  /// at 2 m (the path 35.7, 36.1, 28.9 and 31.4 m).
  double view_standoff_m = 0.0;
  /// On the way to a course's target the camera looks at the target's unknown side at every
  /// scan where that lies within the camera's range and the known free space gives a line
  /// of sight to the target cell, and along the path elsewhere. A scan along the path sees
  /// mostly what the last one saw; one at the target may clear it early (the course then
  /// ends). Measured with the harmonic planner: paper_room 78 scans and 35.7 m against 231
  /// and 108.6 m looking along the path, paper_room_51 713 and 351.7 m against 1033 and
  /// 506.4 m. Every planner's courses follow the same rule.
  bool look_at_target = true;
  double relocate_radius_m = 0.6;  ///< an estimated pose that drifted into a wall or unknown
                                   ///< cell of the map plans from the nearest free cell
                                   ///< within this distance (0: never)
  int snapshot_every = 0;          ///< keep a field snapshot every K scans (0: none)
  void validate() const;
};

enum class Termination { kComplete, kMaxScans, kTimeLimit, kUnreachableFrontiers };
const char* to_string(Termination t);

/// One pose along the travelled path (the true pose the camera was moved to).
struct PathPose {
  Eigen::Vector3d position;
  /// Where the loop believed the camera was (the DepthSource's estimate; equal to position
  /// with true poses). Set at scan poses.
  Eigen::Vector3d estimated_position = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  bool scan = false;
  double length_m = 0.0;  ///< cumulative path length at this pose
};

/// One row per scan, for the coverage plots.
struct TraceRow {
  int scan = 0;
  double length_m = 0.0;
  std::size_t frontier_cells = 0;
  double surface_fraction = 0.0;
  double volume_fraction = 0.0;
  int solve_iterations = 0;
  double solve_time_s = 0.0;
  std::uint64_t planning_ops = 0;
  std::uint64_t integration_ops = 0;
  int fallbacks = 0;  ///< streamline fallbacks of this scan's plan
};

/// A horizontal slice through the planning grid at a scan, for the field figure (Fig. 2c).
struct Snapshot {
  int scan = 0;
  double z_m = 0.0;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();
  double cell_m = 0.0;
  int nx = 0;
  int ny = 0;
  Eigen::Vector3d sensor = Eigen::Vector3d::Zero();
  std::vector<double> phi;          ///< ny * nx, row-major in y; NaN outside the domain
  std::vector<std::uint8_t> state;  ///< 0 unknown, 1 free, 2 occupied, 3 frontier
  std::vector<Eigen::Vector3d> streamline;
};

/// Per-stage wall time in seconds.
struct StageTimes {
  double sense = 0.0;
  double integrate = 0.0;
  double grid = 0.0;
  double solve = 0.0;
  double plan = 0.0;
  double total = 0.0;
};

struct ExplorationResult {
  Termination termination = Termination::kComplete;
  std::string message;
  double path_length_m = 0.0;
  int scans = 0;
  int replans = 0;
  std::uint64_t integration_ops = 0;
  std::uint64_t planning_ops = 0;
  double explored_surface_fraction = 0.0;
  double explored_volume_fraction = 0.0;
  std::size_t frontier_cells_left = 0;
  std::size_t unreachable_frontier_cells = 0;
  int fallbacks = 0;
  /// Pose estimation (0 with true poses): RMSE of estimated against true scan positions, both
  /// in the world frame (the estimate starts at the true start pose), the final position
  /// error as a percentage of the path length, and the scans whose pose was lost.
  double ate_m = 0.0;
  double drift_percent = 0.0;
  int pose_failures = 0;
  /// Plans started from the nearest free cell because the estimated pose was not in one.
  int relocations = 0;
  StageTimes time_s;
  std::vector<PathPose> path;
  std::vector<TraceRow> trace;
  std::vector<Snapshot> snapshots;
  map::OccupancyMap map;
};

/// Called after every scan with the partial result (for a progress line).
using ProgressCallback = std::function<void(const ExplorationResult&)>;

/// The planning grid the loop hands a planner: the map over the bounds (a slice at the
/// sensor's height in 2D), with the unknown cells behind given-up frontiers walled off
/// (`walled_off`) and obstacles inflated by
/// the robot radius (never over the sensor's own cell). A sensor cell with no free neighbour
/// has nowhere to move: its unknown neighbours are walled, so an enclosed start is complete.
map::DenseGrid planning_grid(const map::OccupancyMap& map, const ExplorerParams& params,
                             const Eigen::Vector3d& sensor_position,
                             const std::vector<map::CellIndex>& walled_off);

class Explorer {
 public:
  Explorer(const ExplorerParams& params, DepthSource& sensor, Planner& planner,
           CoverageProbe coverage = {});

  /// Runs from the start pose to termination; always terminates (max_scans bounds it).
  ExplorationResult run(const Eigen::Vector3d& start_position, double start_yaw_deg,
                        double start_pitch_deg, const ProgressCallback& progress = {});

 private:
  /// Hands the source the poses between path[begin] and path.back() (see DepthSource).
  void pass_through_motion(const std::vector<PathPose>& path, std::size_t begin);

  ExplorerParams params_;
  DepthSource& sensor_;
  Planner& planner_;
  CoverageProbe coverage_;
};

}  // namespace harmex::explore
