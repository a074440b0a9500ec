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
#include "harmex/explore/depth_source.hpp"
#include "harmex/explore/explorer_params.hpp"
#include "harmex/explore/scan_record.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/plan/planner.hpp"

namespace harmex::explore {

/// Ground-truth coverage, measured by the caller's simulator against the true world.
struct CoverageSample {
  double surface_fraction = 0.0;
  double volume_fraction = 0.0;
};
using CoverageProbe = std::function<CoverageSample(const map::OccupancyMap&)>;

enum class Termination { kComplete, kMaxScans, kTimeLimit, kUnreachableFrontiers, kInterrupted };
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
  std::uint64_t planning_ops = 0;     ///< this scan's plan's (ExplorationResult::planning_ops)
  std::uint64_t integration_ops = 0;  ///< all scans' so far (ExplorationResult::integration_ops)
  int fallbacks = 0;                  ///< streamline fallbacks of this scan's plan
  bool planned = false;               ///< a plan was made (not a scan on a kept course)
  int solves = 0;                     ///< field solves of this scan's plan (harmonic)
  double grid_time_s = 0.0;           ///< Boundaries: building the planning grid
  double plan_time_s = 0.0;           ///< the streamline or path search of this scan's plan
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
  int replans = 0;        ///< plans made (a solve each, for the harmonic planner)
  int plans_skipped = 0;  ///< scans on a course still good, where no plan was made
  int solves = 0;         ///< field solves over all plans (harmonic; tightenings included)
  /// Table I's integration ops: rays cast, one per valid pixel of every scan integrated
  /// (map::IntegrationStats::ops()).
  std::uint64_t integration_ops = 0;
  std::uint64_t integration_traced_rays = 0;  ///< rays OctoMap traced (fewer if discretised)
  std::uint64_t integration_cell_steps = 0;   ///< cells the traced rays stepped through
  /// Table I's planning ops (plan::PlanResult::planning_ops): solver cell updates
  /// (harmonic), rays cast to score poses (frontier), wavefront expansions (nearest-frontier).
  std::uint64_t planning_ops = 0;
  std::uint64_t planning_cell_steps = 0;         ///< cells the frontier's scoring rays visited
  std::uint64_t planning_search_expansions = 0;  ///< A* and wavefront expansions
  double explored_surface_fraction = 0.0;
  double explored_volume_fraction = 0.0;
  std::size_t frontier_cells_left = 0;
  std::size_t unreachable_frontier_cells = 0;
  /// Centres of the unknown cells walled off behind the given-up frontier cells (GiveUpPolicy),
  /// in the order they were given up: what the run chose not to see.
  std::vector<Eigen::Vector3d> given_up_cells;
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
  /// What each scan changed, to replay the run (ExplorerParams::record_scans; empty scans
  /// when off).
  ScanRecording recording;
  map::OccupancyMap map;
};

/// Called after every scan with the partial result (for a progress line).
using ProgressCallback = std::function<void(const ExplorationResult&)>;

/// Asked once per scan; true ends the run with Termination::kInterrupted and the result so
/// far (the CLI's SIGINT handler sets the flag this reads).
using StopRequest = std::function<bool()>;

class Explorer {
 public:
  Explorer(const ExplorerParams& params, DepthSource& sensor, plan::Planner& planner,
           CoverageProbe coverage = {});

  /// Runs the loop from the start pose to termination; always terminates (max_scans bounds
  /// it). Throws InvalidArgument for a start pose with a NaN or outside the bounds.
  ExplorationResult run(const Eigen::Vector3d& start_position, double start_yaw_deg,
                        double start_pitch_deg, const ProgressCallback& progress = {});

  /// Lets a run be stopped from outside (see StopRequest).
  void set_stop_request(StopRequest stop) { stop_ = std::move(stop); }

 private:
  ExplorerParams params_;
  DepthSource& sensor_;
  plan::Planner& planner_;
  CoverageProbe coverage_;
  StopRequest stop_;
};

}  // namespace harmex::explore
