// Yamauchi's classic frontier exploration (1997), the simplest baseline: go to the nearest
// reachable frontier and look into it. A Dijkstra wavefront over the free cells (26-
// connected, Euclidean cost, no corner cutting: plan::nearest_path) stops at the first
// frontier cell it reaches, which is the nearest cell of the nearest frontier cluster
// (map::frontier_clusters); the camera there looks into the unknown (view_direction).
//
// Planning ops: the wavefront's expansions.
#pragma once

#include "harmex/plan/planner.hpp"

namespace harmex::plan {

class NearestFrontierPlanner : public Planner {
 public:
  /// Throws InvalidArgument for a bad config (max_range_m).
  explicit NearestFrontierPlanner(const PlannerConfig& config);

  std::string name() const override { return "nearest-frontier"; }
  /// kPath with a path to the nearest reachable frontier cell; if the sensor's own cell is
  /// a frontier, a stay_path (one point, or a step to the cell's centre) looking at that
  /// cell's unknown neighbours.
  /// kNoFrontier if no frontier cell is reachable from the sensor's cell, kUnreachable if
  /// the sensor is outside the grid. Throws InvalidArgument for a NaN sensor position.
  PlanResult plan(const PlanRequest& request) override;

  /// The view direction at a goal frontier cell: the cluster's unknown side near the goal
  /// (the mean of into_unknown over the goal's cluster cells within kLookRadiusCells
  /// of it), which looks square into the unknown rather than along the frontier, if it is
  /// within kMaxLookOffsetDeg of the goal's own unknown side (so the goal stays in view and
  /// gets cleared); else the goal's own unknown side. Unit; horizontal in a 2D grid.
  static Eigen::Vector3d view_direction(const map::DenseGrid& grid, const map::CellIndex& goal);

  /// How far along its cluster the view direction at a goal looks for the unknown side.
  static constexpr int kLookRadiusCells = 5;
  /// How far the view may turn from the goal's own unknown side: under half the default
  /// camera's vertical field of view (51 deg for 128 x 96 at 65 deg horizontal).
  static constexpr double kMaxLookOffsetDeg = 20.0;

 private:
  PlannerConfig config_;
};

}  // namespace harmex::plan
