// The planner interface (paper section II, "Plan path"): given the planning grid and the
// sensor pose, choose where to go next. The exploration loop knows nothing of which
// planner it runs; harmonic, frontier and nearest-frontier all implement this.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "harmex/core/camera.hpp"
#include "harmex/map/dense_grid.hpp"

namespace harmex::plan {

/// What a planner sees. The grid covers the exploration bounds; frontier cells the loop has
/// given up on are already walled off (occupied), and obstacles are inflated by the robot
/// radius, so a planner treats it as the truth.
struct PlanRequest {
  const map::DenseGrid& grid;
  Eigen::Vector3d sensor_position;
  double sensor_yaw_deg = 0.0;
  double sensor_pitch_deg = 0.0;
};

enum class PlanStatus {
  kPath,         ///< a path to a frontier (or a view into one) was found
  kNoFrontier,   ///< no frontier cell is reachable from the sensor: exploration is done
  kUnreachable,  ///< frontiers exist in the sensor's free space but none could be planned to
};

const char* to_string(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::kNoFrontier;
  /// Waypoints in metres from the sensor position to the goal; every segment lies in free
  /// cells of the request's grid. One point means "stay and look".
  std::vector<Eigen::Vector3d> path;
  /// Where the camera looks at the goal: into the unexplored region (unit vector).
  Eigen::Vector3d goal_view_direction = Eigen::Vector3d::UnitX();
  /// The frontier cell the path leads to (or the one viewed).
  std::optional<map::CellIndex> target;
  /// True where the path ends inside the target cell (the streamline, the wavefront): the
  /// loop may then stop short of it and look at it (ExplorerParams::view_standoff_m). False
  /// where the path ends at a viewing pose the planner chose itself (frontier).
  bool ends_in_target = false;
  /// The frontier cells of the cluster the target belongs to, where the planner aims at a
  /// cluster rather than a cell (frontier-tour): the loop then drops the course once
  /// replan_seen_fraction of these cells are no longer frontier cells (FUEL's replan rule,
  /// Zhou et al. 2021: a fifth of the target cluster seen), not when the target cell alone
  /// is. Empty for the other planners: only the target cell counts, as before.
  std::vector<map::CellIndex> target_cluster;
  double replan_seen_fraction = 0.0;  ///< in (0, 1] where target_cluster is set
  /// Table I's planning ops, in the paper's units: the harmonic planner's solver cell updates
  /// (every free cell once per sweep, section VII-A), the frontier planner's rays cast to
  /// score its N hypothesised poses (N * W * H; its A* is left out, as the paper leaves it
  /// out: "the cost of A* is negligible"), the nearest-frontier planner's wavefront
  /// expansions (the paper has no such planner; the search is all its planning); the
  /// gain-field and frontier-tour planners' solver cell updates plus their searches'
  /// expansions (the tour's Dijkstra, the fallbacks' A*), which search_expansions repeats.
  std::uint64_t planning_ops = 0;
  std::uint64_t planning_cell_steps = 0;  ///< cells the frontier's scoring rays visited
  std::uint64_t search_expansions = 0;    ///< A*, wavefront and Dijkstra expansions
  int fallbacks = 0;                      ///< streamline guard fallbacks (harmonic only)
  int solves = 0;                         ///< field solves made (harmonic: 1 + tightened re-solves)
  int solve_iterations = 0;
  double solve_time_s = 0.0;  ///< the field solve (harmonic) or pose scoring (frontier)
  double plan_time_s = 0.0;   ///< path extraction (streamline, A*)
  std::string message;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  virtual PlanResult plan(const PlanRequest& request) = 0;
  /// The potential phi at a cell of the last request's grid, for the field figure; planners
  /// without a field return nullopt.
  virtual std::optional<double> potential_at(const map::CellIndex& /*cell*/) const {
    return std::nullopt;
  }
};

/// What every planner may need to know of the camera and the run.
struct PlannerConfig {
  PinholeIntrinsics intrinsics = PinholeIntrinsics::from_hfov(128, 96, 65.0);
  double max_range_m = 5.0;
  std::uint64_t seed = 0;
};

}  // namespace harmex::plan
