// A tour over the frontier with harmonic legs (issue #18), after FUEL (Zhou et al., RA-L
// 2021): cluster the reachable frontier cells (frontier_clusters.hpp: 26-connected, split
// to ~2 m), order the clusters as an open asymmetric travelling-salesman path from the
// sensor over geodesic costs (open_tour.hpp), and travel to the first along the paper's
// streamline of a harmonic field whose only sink is that cluster (tour_leg.hpp). The loop
// keeps the leg until a fifth of the cluster has been seen or the map invalidates it
// (PlanResult::target_cluster, explore/course.hpp), so the tour is re-planned only there.
//
// Costs (geodesic.hpp), recomputed at every plan (not kept between plans: the map changes
// every scan and a plan is made only when a course ends): from the sensor, the path length
// to each cluster's nearest cell (one Dijkstra, stopped once every cluster is reached) plus
// FUEL's heading term, heading_cost_m_per_rad times the turn from the current yaw toward
// that cell; between clusters, the lengths through their Voronoi regions (one multi-source
// Dijkstra over the sensor's free space for all pairs, exact for neighbouring regions). A
// plan thus costs two Dijkstras, the clustering, an O(n^3) closure over n clusters, the tour
// and one harmonic solve.
//
// Clusters smaller than min_cluster_cells join the tour only when no larger one is
// reachable. A cluster no path reaches (walled off in a pocket the moves cannot enter) is
// left out of the tour and counted in the message; if none is reachable the plan is
// kUnreachable. If the leg's streamline does not reach the cluster (an unconverged field
// after every tightening) the leg is the Dijkstra path instead, counted as a fallback.
//
// Planning ops: the solve's voxel updates plus the Dijkstras' expansions.
#pragma once

#include <optional>

#include "harmex/field/harmonic_field.hpp"
#include "harmex/field/solver_params.hpp"
#include "harmex/field/solver_workspace.hpp"
#include "harmex/plan/frontier_clusters.hpp"
#include "harmex/plan/harmonic_planner.hpp"
#include "harmex/plan/open_tour.hpp"
#include "harmex/plan/planner.hpp"
#include "harmex/plan/streamline.hpp"

namespace harmex::plan {

struct FrontierTourPlannerParams {
  FrontierClusterParams clusters;
  /// Clusters with fewer cells join the tour only when no larger one is reachable. >= 1.
  int min_cluster_cells = 1;
  /// FUEL's heading term on the first leg: metres of travel one radian of turn from the
  /// current yaw toward a cluster is worth. >= 0.
  double heading_cost_m_per_rad = 0.0;
  /// The course is dropped once this fraction of its cluster is no longer frontier (FUEL's
  /// fifth). In (0, 1].
  double replan_seen_fraction = 0.2;
  /// Where the leg ends: the cluster's reachable cell nearest its centroid (true) or its
  /// cell nearest the sensor by path (false). The centre, chosen on the tuning set of
  /// worlds (README, "Planners against the limit"): the shorter paths and fewer scans.
  bool arrive_at_centre = true;
  OpenTourParams tour;
  /// The leg's solve and streamline (the harmonic planner's defaults; the tracer is flux).
  field::SolverParams solver = exploration_solver_params();
  StreamlineParams streamline;

  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// What the last plan decided, for tests and diagnostics.
struct TourPlan {
  std::vector<FrontierCluster> clusters;  ///< every reachable-frontier cluster
  std::vector<int> order;                 ///< the tour: indices into clusters
  std::vector<double> sensor_distance_m;  ///< per cluster, from the sensor (+inf: no path)
  std::vector<map::CellIndex> nearest;    ///< per cluster, its cell nearest the sensor
  int unreachable_clusters = 0;           ///< clusters no path reaches (left out)
  double cost_m = 0.0;                    ///< the tour's cost
  bool exact = false;                     ///< the order is optimal (Held-Karp)
};

class FrontierTourPlanner : public Planner {
 public:
  /// Throws InvalidArgument for bad params.
  explicit FrontierTourPlanner(const FrontierTourPlannerParams& params = {});
  std::string name() const override { return "frontier-tour"; }
  /// kPath along the leg to the tour's first cluster (target the streamline's end, its
  /// cluster in target_cluster); begin_plan's answers where the sensor is outside, on a
  /// frontier or no frontier is reachable; kUnreachable if no cluster can be reached.
  PlanResult plan(const PlanRequest& request) override;
  /// phi of the last leg's field.
  std::optional<double> potential_at(const map::CellIndex& cell) const override;
  const TourPlan& last_tour() const { return tour_; }

  /// The tour alone: clusters, costs and order from `sensor` (a cell of the grid; yaw for
  /// the heading term), with `frontier` the frontier cells to cluster (grid.linear).
  static TourPlan plan_tour(const map::DenseGrid& grid, const map::CellIndex& sensor,
                            double sensor_yaw_deg, const std::vector<std::uint8_t>& frontier,
                            const FrontierTourPlannerParams& params,
                            std::uint64_t* expansions = nullptr);

 private:
  FrontierTourPlannerParams params_;
  TourPlan tour_;
  field::HarmonicField field_;
  field::SolverWorkspace workspace_;
};

}  // namespace harmex::plan
