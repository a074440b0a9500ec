#include "harmex/plan/gain_field_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/field/screened_solve.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/flux_streamline.hpp"
#include "harmex/plan/geodesic.hpp"
#include "harmex/plan/path_utils.hpp"

namespace harmex::plan {

using field::CellRole;
using map::CellIndex;
using map::CellState;
using map::DenseGrid;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The ascent of phi: the flux streamline of -phi (see the header), the field restored after.
Streamline ascend(const DenseGrid& grid, field::HarmonicField& f, const Eigen::Vector3d& start,
                  field::NeumannForm form) {
  const auto negate = [&f] {
    for (std::size_t i = 0; i < f.size(); ++i) f.set_phi(i, -f.phi(i));
  };
  negate();
  Streamline s = trace_flux_streamline(grid, f, start, form);
  negate();
  return s;
}

}  // namespace

field::ScreenedSolveParams GainFieldPlannerParams::screened() const {
  field::ScreenedSolveParams p;
  p.kappa_per_m = kappa_per_m;
  p.neumann = neumann;
  p.local_tolerance = local_tolerance;
  p.relevance_ratio = relevance_ratio;
  p.max_cycles = max_cycles;
  return p;
}

void GainFieldPlannerParams::validate() const {
  if (!(std::isfinite(gain_exponent) && gain_exponent >= 0.0)) {
    throw InvalidArgument("gain-field planner: gain_exponent must be >= 0, got " +
                          std::to_string(gain_exponent));
  }
  if (!(replan_seen_fraction >= 0.0 && replan_seen_fraction <= 1.0)) {
    throw InvalidArgument("gain-field planner: replan_seen_fraction must be in [0, 1], got " +
                          std::to_string(replan_seen_fraction));
  }
  if (!(min_resolved_phi > 0.0 && min_resolved_phi < 1.0)) {
    throw InvalidArgument("gain-field planner: min_resolved_phi must be in (0, 1), got " +
                          std::to_string(min_resolved_phi));
  }
  clusters.validate();
  screened().validate();  // kappa_per_m, the stop rule
}

std::vector<double> GainFieldPlanner::gains(const std::vector<FrontierCluster>& clusters,
                                            double exponent) {
  std::size_t largest = 1;
  for (const FrontierCluster& c : clusters) largest = std::max(largest, c.size());
  std::vector<double> g;
  g.reserve(clusters.size());
  for (const FrontierCluster& c : clusters) {
    g.push_back(std::pow(static_cast<double>(c.size()) / static_cast<double>(largest), exponent));
  }
  return g;
}

field::HarmonicField make_gain_problem(const DenseGrid& grid, const CellIndex& sensor,
                                       const std::vector<int>& labels,
                                       const std::vector<double>& gains) {
  if (!grid.contains(sensor) || grid.state(sensor) != CellState::kFree ||
      map::is_frontier(grid, sensor)) {
    throw InvalidArgument("gain field: the sensor cell must be a free cell that is no frontier");
  }
  if (labels.size() != grid.size()) {
    throw InvalidArgument("gain field: the label array does not match the grid");
  }
  field::HarmonicField f(grid);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid.state(i) == CellState::kOccupied) f.set_role(i, CellRole::kWall);
  }
  // As the exploration problem (field/solve.hpp): the flood stops at frontier cells, which
  // hold their cluster's gain; beyond them no ascent from the sensor goes.
  f.set(sensor, CellRole::kInterior, 0.0);
  std::vector<CellIndex> queue{sensor};
  const int n = map::num_face_neighbours(grid);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const CellIndex c = queue[head];
    for (int k = 0; k < n; ++k) {
      const CellIndex m = c + map::kFaceNeighbours[k];
      if (grid.state(m) != CellState::kFree || f.role(m) != CellRole::kUnknown) continue;
      const std::size_t j = grid.linear(m);
      if (map::is_frontier(grid, m)) {
        const int k_label = labels[j];
        if (k_label < 0 || k_label >= static_cast<int>(gains.size())) {
          throw InvalidArgument("gain field: a reachable frontier cell has no cluster");
        }
        f.set(m, CellRole::kFrontier, gains[k_label]);
      } else {
        f.set_role(j, CellRole::kInterior);
        queue.push_back(m);
      }
    }
  }
  return f;
}

GainFieldPlanner::GainFieldPlanner(const GainFieldPlannerParams& params) : params_(params) {
  params_.validate();
}

PlanResult GainFieldPlanner::plan(const PlanRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanningStart ps = begin_plan(request, "gain-field");
  if (ps.done) return *ps.done;
  const DenseGrid& grid = request.grid;
  std::vector<std::uint8_t> mask(grid.size(), 0);
  for (std::size_t i = 0; i < grid.size(); ++i) mask[i] = ps.free_space.reachable_frontier(i);
  const std::vector<FrontierCluster> clusters = cluster_frontier(grid, mask, params_.clusters);
  const std::vector<int> labels = cluster_labels(grid, clusters);
  const std::vector<double> g = gains(clusters, params_.gain_exponent);

  PlanResult result;
  result.path = {request.sensor_position};
  std::optional<int> chosen;  // the cluster the path leads to
  std::ostringstream msg;
  bool resolved = false;
  if (grid.state(ps.cell) == CellState::kFree) {
    field_ = make_gain_problem(grid, ps.cell, labels, g);
    const field::SolveSummary sum =
        solve_screened(field_, params_.screened(), ps.cell, &workspace_);
    result.solves = 1;
    result.solve_iterations = sum.iterations;
    result.planning_ops = sum.voxel_updates;
    result.solve_time_s = seconds_since(t0);
    const double phi_sensor = field_.phi(ps.cell);
    resolved = sum.converged() && phi_sensor >= params_.min_resolved_phi;
    msg << "gain field: " << sum.message << ", phi at the sensor " << phi_sensor;
    if (resolved) {
      const auto t1 = std::chrono::steady_clock::now();
      const Streamline s = ascend(grid, field_, request.sensor_position, params_.neumann);
      result.plan_time_s = seconds_since(t1);
      resolved = s.reached_frontier;
      if (resolved) {
        result.path = s.points;
        result.target = s.target_cell;
        chosen = labels[grid.linear(s.target_cell)];
        result.fallbacks = s.fallbacks;
      } else {
        msg << "; the ascent stopped: " << s.message;
      }
    }
  } else {
    field_ = field::HarmonicField();
    msg << "gain field: the sensor's cell is not free (inflated): no field";
  }
  if (!resolved) {
    // Varadhan's limit: -log(g_k exp(-kappa d_k)) / kappa = d_k - ln(g_k) / kappa.
    const auto t1 = std::chrono::steady_clock::now();
    const GroupDistances d =
        nearest_in_groups(grid, ps.cell, labels, static_cast<int>(clusters.size()));
    result.planning_ops += d.expansions;
    result.search_expansions += d.expansions;
    int best = -1;
    double best_cost = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < clusters.size(); ++k) {
      const double cost = d.distance_m[k] - std::log(g[k]) / params_.kappa_per_m;
      if (d.distance_m[k] < std::numeric_limits<double>::infinity() && cost < best_cost) {
        best_cost = cost;
        best = static_cast<int>(k);
      }
    }
    const AStarResult a =
        best >= 0 ? path_to_cells(grid, ps.cell, clusters[best].cells) : AStarResult{};
    result.planning_ops += a.expansions;
    result.search_expansions += a.expansions;
    result.plan_time_s += seconds_since(t1);
    ++result.fallbacks;
    if (!a.found()) {
      result.status = PlanStatus::kUnreachable;
      result.message = msg.str() + "; no path reaches a frontier cluster";
      return result;
    }
    result.path = waypoints(grid, a.cells, request.sensor_position);
    result.target = a.cells.back();
    chosen = best;
    msg << "; Varadhan's limit chose cluster " << best << " (" << d.distance_m[best] << " m)";
  }
  result.status = PlanStatus::kPath;
  result.ends_in_target = true;
  result.goal_view_direction = cluster_view_direction(grid, clusters[*chosen], *result.target);
  if (params_.replan_seen_fraction > 0.0) {
    result.target_cluster = clusters[*chosen].cells;
    result.replan_seen_fraction = params_.replan_seen_fraction;
  }
  result.message = msg.str();
  return result;
}

std::optional<double> GainFieldPlanner::potential_at(const CellIndex& cell) const {
  if (field_.empty() || !field_.contains(cell) || !field::in_domain(field_.role(cell))) {
    return std::nullopt;
  }
  return field_.phi(cell);
}

}  // namespace harmex::plan
