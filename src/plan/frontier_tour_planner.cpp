#include "harmex/plan/frontier_tour_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/plan/geodesic.hpp"
#include "harmex/plan/path_utils.hpp"
#include "harmex/plan/tour_leg.hpp"

namespace harmex::plan {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The turn (radians, in [0, pi]) from the camera's yaw to the horizontal direction toward p.
double heading_change(const Eigen::Vector3d& from, double yaw_deg, const Eigen::Vector3d& p) {
  const Eigen::Vector2d d = (p - from).head<2>();
  if (d.norm() < 1e-9) return 0.0;
  const double toward = std::atan2(d.y(), d.x());
  return std::abs(std::remainder(toward - yaw_deg * kDegToRad, 2.0 * kPi));
}

// The tour's places: the reachable clusters of at least min_cells cells, or every reachable
// one if none is that large.
std::vector<int> tour_nodes(const TourPlan& t, int min_cells) {
  std::vector<int> nodes, all;
  for (std::size_t k = 0; k < t.clusters.size(); ++k) {
    if (t.sensor_distance_m[k] == kInf) continue;
    all.push_back(static_cast<int>(k));
    if (static_cast<int>(t.clusters[k].size()) >= min_cells) nodes.push_back(static_cast<int>(k));
  }
  return nodes.empty() ? all : nodes;
}

// The cluster's cell nearest its centroid among those the sensor's free space reaches
// (every toured cluster has one: its nearest cell by path).
CellIndex centre_cell(const DenseGrid& grid, const FrontierCluster& c,
                      const std::vector<std::uint8_t>& reachable, const CellIndex& fallback) {
  CellIndex best = fallback;
  double best_d = kInf;
  for (const CellIndex& x : c.cells) {
    const double d = (grid.center(x) - c.centroid_m).squaredNorm();
    if (reachable[grid.linear(x)] && d < best_d) best_d = d, best = x;
  }
  return best;
}

}  // namespace

void FrontierTourPlannerParams::validate() const {
  clusters.validate();
  tour.validate();
  solver.validate();
  streamline.validate();
  if (min_cluster_cells < 1) {
    throw InvalidArgument("frontier-tour planner: min_cluster_cells must be >= 1, got " +
                          std::to_string(min_cluster_cells));
  }
  if (!(std::isfinite(heading_cost_m_per_rad) && heading_cost_m_per_rad >= 0.0)) {
    throw InvalidArgument("frontier-tour planner: heading_cost_m_per_rad must be >= 0, got " +
                          std::to_string(heading_cost_m_per_rad));
  }
  if (!(replan_seen_fraction > 0.0 && replan_seen_fraction <= 1.0)) {
    throw InvalidArgument("frontier-tour planner: replan_seen_fraction must be in (0, 1], got " +
                          std::to_string(replan_seen_fraction));
  }
  if (streamline.tracer != StreamlineTracer::kFlux) {
    throw InvalidArgument("frontier-tour planner: streamline.tracer must be flux");
  }
}

FrontierTourPlanner::FrontierTourPlanner(const FrontierTourPlannerParams& params)
    : params_(params) {
  params_.validate();
}

TourPlan FrontierTourPlanner::plan_tour(const DenseGrid& grid, const CellIndex& sensor,
                                        double sensor_yaw_deg,
                                        const std::vector<std::uint8_t>& frontier,
                                        const FrontierTourPlannerParams& params,
                                        std::uint64_t* expansions) {
  params.validate();
  TourPlan t;
  t.clusters = cluster_frontier(grid, frontier, params.clusters);
  const int k_all = static_cast<int>(t.clusters.size());
  const GroupDistances from_sensor =
      nearest_in_groups(grid, sensor, cluster_labels(grid, t.clusters), k_all);
  if (expansions) *expansions += from_sensor.expansions;
  t.sensor_distance_m = from_sensor.distance_m;
  t.nearest = from_sensor.nearest;
  t.unreachable_clusters =
      static_cast<int>(std::count(t.sensor_distance_m.begin(), t.sensor_distance_m.end(), kInf));
  const std::vector<int> nodes = tour_nodes(t, params.min_cluster_cells);
  const int n = static_cast<int>(nodes.size());
  if (n == 0) return t;

  // Between the tour's clusters: through their Voronoi regions (one Dijkstra for all pairs).
  Eigen::MatrixXd between = Eigen::MatrixXd::Zero(n, n);
  if (n > 1) {
    std::vector<GeodesicSeed> seeds;
    for (int q = 0; q < n; ++q) {
      for (const CellIndex& c : t.clusters[nodes[q]].cells) seeds.push_back({c, q});
    }
    const GeodesicField regions = geodesic_field(grid, seeds);
    if (expansions) *expansions += regions.expansions;
    between = region_distances(grid, regions, n);
  }
  const Eigen::Vector3d here = grid.center(sensor);
  Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (int q = 0; q < n; ++q) {
    const int k = nodes[q];
    cost(0, q + 1) = t.sensor_distance_m[k] +
                     params.heading_cost_m_per_rad *
                         heading_change(here, sensor_yaw_deg, grid.center(from_sensor.nearest[k]));
    cost(q + 1, 0) = t.sensor_distance_m[k];  // not read by an open tour
    for (int r = 0; r < n; ++r) {
      if (r == q) continue;
      // No chain of regions joins them (not expected within one free space): the way back
      // through the sensor is a real path.
      const double d = between(q, r);
      cost(q + 1, r + 1) = d < kInf ? d : t.sensor_distance_m[k] + t.sensor_distance_m[nodes[r]];
    }
  }
  const OpenTour tour = open_tour(cost, params.tour);
  for (const int q : tour.order) t.order.push_back(nodes[q - 1]);
  t.cost_m = tour.cost;
  t.exact = tour.exact;
  return t;
}

PlanResult FrontierTourPlanner::plan(const PlanRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanningStart ps = begin_plan(request, "frontier-tour");
  if (ps.done) return *ps.done;
  const DenseGrid& grid = request.grid;
  // Every frontier cell, reachable or not: a cluster no path reaches is counted, not toured.
  const std::vector<std::uint8_t>& mask = ps.free_space.frontier;
  PlanResult result;
  result.path = {request.sensor_position};
  std::uint64_t expansions = 0;
  tour_ = plan_tour(grid, ps.cell, request.sensor_yaw_deg, mask, params_, &expansions);
  result.planning_ops = expansions;
  result.search_expansions = expansions;
  std::ostringstream msg;
  msg << "tour of " << tour_.order.size() << " of " << tour_.clusters.size() << " clusters ("
      << tour_.cost_m << " m" << (tour_.exact ? ", optimal" : "") << ")";
  if (tour_.unreachable_clusters > 0) msg << ", " << tour_.unreachable_clusters << " unreachable";
  if (tour_.order.empty()) {
    result.status = PlanStatus::kUnreachable;
    result.plan_time_s = seconds_since(t0);
    result.message = msg.str() + ": no frontier cluster can be reached";
    return result;
  }
  const FrontierCluster& first = tour_.clusters[tour_.order.front()];
  const double tour_time_s = seconds_since(t0);

  bool on_leg = false;
  if (grid.state(ps.cell) == CellState::kFree) {
    const CellIndex nearest = tour_.nearest[tour_.order.front()];
    const CellIndex arrive = params_.arrive_at_centre
                                 ? centre_cell(grid, first, ps.free_space.reachable, nearest)
                                 : nearest;
    HarmonicPlan leg = plan_leg(grid, request.sensor_position, ps.cell, first.cells, arrive,
                                params_.solver, params_.streamline, &workspace_);
    field_ = std::move(leg.field);
    result.solves = leg.solves;
    result.solve_iterations = leg.summary.iterations;
    result.solve_time_s = std::min(leg.summary.time_s * leg.solves, leg.time_s);
    result.planning_ops += leg.voxel_updates;
    result.fallbacks = leg.total_fallbacks;
    on_leg = leg.streamline.reached_frontier;
    if (on_leg) {
      result.path = leg.streamline.points;
      result.target = leg.streamline.target_cell;
    } else {
      msg << "; the leg's streamline did not arrive: " << leg.streamline.message;
    }
  } else {
    field_ = field::HarmonicField();
    msg << "; the sensor's cell is not free (inflated): no leg field";
  }
  if (!on_leg) {
    const AStarResult a = path_to_cells(grid, ps.cell, first.cells);
    result.planning_ops += a.expansions;
    result.search_expansions += a.expansions;
    ++result.fallbacks;
    if (!a.found()) {
      result.status = PlanStatus::kUnreachable;
      result.plan_time_s = std::max(seconds_since(t0) - result.solve_time_s, 0.0);
      result.message = msg.str() + "; no path reaches the first cluster";
      return result;
    }
    result.path = waypoints(grid, a.cells, request.sensor_position);
    result.target = a.cells.back();
  }
  result.status = PlanStatus::kPath;
  result.ends_in_target = true;
  result.target_cluster = first.cells;
  result.replan_seen_fraction = params_.replan_seen_fraction;
  result.goal_view_direction = cluster_view_direction(grid, first, *result.target);
  result.plan_time_s = std::max(seconds_since(t0) - result.solve_time_s, 0.0);
  msg << "; first " << first.size() << " cells, " << tour_.sensor_distance_m[tour_.order.front()]
      << " m away; costs and tour " << tour_time_s * 1e3 << " ms";
  result.message = msg.str();
  return result;
}

std::optional<double> FrontierTourPlanner::potential_at(const CellIndex& cell) const {
  if (field_.empty() || !field_.contains(cell) || !field::in_domain(field_.role(cell))) {
    return std::nullopt;
  }
  return field_.phi(cell);
}

}  // namespace harmex::plan
