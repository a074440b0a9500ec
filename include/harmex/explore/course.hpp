// The path the loop is following (paper section II, "Move"), kept across scans while it stays
// good, so the camera goes where it chose to go instead of dithering between streamlines as
// the source moves; a course obstructed by newly seen obstacles is replaced (the
// discontinuities of the paper's Fig. 4).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "harmex/map/dense_grid.hpp"
#include "harmex/plan/planner.hpp"

namespace harmex::explore {

struct Course {
  std::vector<Eigen::Vector3d> path;                ///< from where the camera is to the goal
  Eigen::Vector3d view = Eigen::Vector3d::UnitX();  ///< where to look at the goal
  std::optional<map::CellIndex> target;             ///< the frontier cell it leads to
  /// The centre of the target's unknown side: what the course goes to see.
  std::optional<Eigen::Vector3d> aim;
  /// The target's cluster and the fraction of it whose clearing ends the course
  /// (PlanResult::target_cluster); empty for planners that aim at a cell.
  std::vector<map::CellIndex> target_cluster;
  double replan_seen_fraction = 0.0;

  /// The course of a plan; its aim one cell from the target into the unknown.
  static Course from_plan(const plan::PlanResult& plan, const map::DenseGrid& grid);

  /// Still worth following on a new grid: it goes somewhere, every segment lies in free
  /// cells (plan::path_is_free, exact), and its target is still a frontier cell; or, for a
  /// course to a cluster, less than replan_seen_fraction of the cluster has stopped being
  /// frontier (its target cell may be seen before the rest).
  bool still_good(const map::DenseGrid& grid) const;
  /// True once replan_seen_fraction of the target cluster is no longer frontier (false
  /// without a cluster).
  bool cluster_seen(const map::DenseGrid& grid) const;

  /// Ends the course at its last point standoff_m (straight line) from its aim, looking at
  /// the aim from there (ExplorerParams::view_standoff_m). Needs an aim.
  void stand_off(double standoff_m);
};

/// Where a walk along a path ends after at most a budget of travel.
struct Walk {
  std::vector<Eigen::Vector3d> visited;    ///< vertices passed, ending at the stop point
  std::vector<Eigen::Vector3d> remaining;  ///< the stop point and the vertices still ahead
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< travel direction at the stop
  double travelled_m = 0.0;
  bool reached_end = false;
};

/// Walks `path` from its first point for at most budget_m (the scan spacing).
Walk walk(const std::vector<Eigen::Vector3d>& path, double budget_m);

}  // namespace harmex::explore
