#include "harmex/plan/harmonic_planner.hpp"

#include <chrono>
#include <string>

#include "harmex/plan/harmonic_plan.hpp"
#include "harmex/plan/path_utils.hpp"

namespace harmex::plan {

void HarmonicPlannerParams::validate() const {
  solver.validate();
  streamline.validate();
}

HarmonicPlanner::HarmonicPlanner(const HarmonicPlannerParams& params) : params_(params) {
  params_.validate();
}

PlanResult HarmonicPlanner::plan(const PlanRequest& request) {
  PlanResult result;
  const auto cell = request.grid.cell_of(request.sensor_position);
  if (!cell || request.grid.state(*cell) != map::CellState::kFree) {
    // Nothing is known around the sensor (e.g. a blank first scan): no domain to solve on.
    result.status = PlanStatus::kUnreachable;
    result.message = "the sensor's cell is not known free space";
    return result;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const field::HarmonicField* warm = params_.warm_start && !field_.empty() ? &field_ : nullptr;
  plan::HarmonicPlan hp = plan::plan_harmonic_path(
      request.grid, request.sensor_position, params_.solver, params_.streamline, warm, &workspace_);
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  field_ = std::move(hp.field);

  result.planning_ops = hp.voxel_updates;
  result.fallbacks = hp.total_fallbacks;
  result.solves = hp.solves;
  result.solve_iterations = hp.summary.iterations;
  result.solve_time_s = std::min(hp.summary.time_s * hp.solves, total_s);
  result.plan_time_s = std::max(total_s - result.solve_time_s, 0.0);
  const plan::Streamline& s = hp.streamline;
  switch (s.status) {
    case plan::StreamlineStatus::kNoFrontier:
      result.status = PlanStatus::kNoFrontier;
      result.message = s.message;
      return result;
    case plan::StreamlineStatus::kReachedFrontier:
      result.status = PlanStatus::kPath;
      break;
    case plan::StreamlineStatus::kStalled:
    case plan::StreamlineStatus::kMaxSteps:
      // The guard already tightened the solve; a path that still stalls is followed as far
      // as it goes (it only ever moves through free cells) and the loop re-plans there.
      result.status = s.points.size() > 1 ? PlanStatus::kPath : PlanStatus::kUnreachable;
      result.message = std::string(plan::to_string(s.status)) + ": " + s.message;
      break;
  }
  result.path = s.points;
  if (result.path.empty()) result.path.push_back(request.sensor_position);
  result.goal_view_direction = s.end_view_direction;
  if (s.reached_frontier) {
    result.target = s.target_cell;
    result.ends_in_target = true;
    // Look into the unexplored region (the paper: perpendicular to the boundary): toward the
    // target's unknown neighbours, whose direction -grad phi only approximates where the
    // frontier is a thin strip along a wall.
    const Eigen::Vector3d into = into_unknown(request.grid, s.target_cell);
    if (into.norm() > 0.5) result.goal_view_direction = into;
  }
  return result;
}

std::optional<double> HarmonicPlanner::potential_at(const map::CellIndex& cell) const {
  if (field_.empty() || !field_.contains(cell) || !field::in_domain(field_.role(cell))) {
    return std::nullopt;
  }
  return field_.phi(cell);
}

}  // namespace harmex::plan
