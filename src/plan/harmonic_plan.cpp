#include "harmex/plan/harmonic_plan.hpp"

#include <chrono>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/field/solve.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/flux_streamline.hpp"

namespace harmex::plan {

namespace {

// A tighter solve after a stall: the residual target and Eq. (10)'s threshold by the factor,
// and more room to iterate.
field::SolverParams tighten(field::SolverParams p, double factor) {
  p.tolerance = std::max(p.tolerance * factor, 1e-14);
  p.max_relative_change = std::max(p.max_relative_change * factor, 1e-14);
  if (p.max_iterations > 0) p.max_iterations *= 10;
  return p;
}

}  // namespace

HarmonicPlan plan_harmonic_path(const map::DenseGrid& grid, const Eigen::Vector3d& sensor_position,
                                const field::SolverParams& solver,
                                const StreamlineParams& streamline,
                                const field::HarmonicField* warm_start,
                                field::SolverWorkspace* workspace) {
  solver.validate();
  streamline.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const auto cell = grid.cell_of(sensor_position);
  if (!cell) {
    throw InvalidArgument("plan: the sensor position (" + std::to_string(sensor_position.x()) +
                          ", " + std::to_string(sensor_position.y()) + ", " +
                          std::to_string(sensor_position.z()) + ") is outside the grid");
  }
  HarmonicPlan plan;
  field::SolverParams params = solver;
  // The caller's field warm-starts the first solve as it is (no copy on the per-scan path);
  // only a tightened re-solve needs a copy, of the field it is about to overwrite.
  const field::HarmonicField* warm = warm_start && !warm_start->empty() ? warm_start : nullptr;
  field::HarmonicField retry_start;
  for (int attempt = 0; attempt <= streamline.max_tightenings; ++attempt) {
    plan.summary = field::solve_harmonic(grid, *cell, params, plan.field, warm, workspace);
    ++plan.solves;
    plan.total_work_units += plan.summary.work_units;
    plan.voxel_updates += plan.summary.voxel_updates;
    if (plan.summary.status == field::SolveStatus::kNoFrontier) {
      plan.streamline = Streamline{};
      plan.streamline.status = StreamlineStatus::kNoFrontier;
      plan.streamline.points = {sensor_position};
      plan.streamline.message = "no frontier is reachable: exploration is complete";
      break;
    }
    if (plan.summary.status == field::SolveStatus::kSensorOnFrontier) {
      // Already at a frontier: stay, and look into the unknown space next to the sensor.
      Streamline s;
      s.status = StreamlineStatus::kReachedFrontier;
      s.reached_frontier = true;
      s.points = {sensor_position};
      s.target_cell = *cell;
      s.end_view_direction =
          map::unknown_neighbour_direction(grid, *cell).value_or(Eigen::Vector3d::UnitX());
      s.message = "the sensor is at a frontier";
      plan.streamline = s;
      break;
    }
    const bool flux = streamline.tracer == StreamlineTracer::kFlux;
    plan.streamline =
        flux ? trace_flux_streamline(grid, plan.field, sensor_position, solver.neumann, streamline)
             : follow_streamline(grid, plan.field, sensor_position, streamline);
    // Every step not taken through the flux counts: the guards' discrete steps, and the
    // gradient tracer's corner turns.
    plan.total_fallbacks += plan.streamline.fallbacks + plan.streamline.corner_turns;
    // The flux path is good when the solve balances the flux of every cell it passes.
    const bool resolved = !flux || streamline.path_balance_ratio <= 0.0 ||
                          worst_path_balance(plan.field, plan.streamline, solver.neumann) <=
                              streamline.path_balance_ratio;
    if ((plan.streamline.reached_frontier && resolved) || attempt == streamline.max_tightenings) {
      break;
    }
    params = tighten(params, streamline.tighten_factor);
    retry_start = plan.field;
    warm = &retry_start;
  }
  plan.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace harmex::plan
