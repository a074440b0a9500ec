// One planning step of the paper's loop ("Solve", "Plan Path", section II): solve the
// harmonic field for the current map and sensor, follow the streamline of max flow, and if
// an inexact field makes the streamline stall, re-solve tighter (warm-started) and retry.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "harmex/field/harmonic_field.hpp"
#include "harmex/field/solve_summary.hpp"
#include "harmex/field/solver_params.hpp"
#include "harmex/field/solver_workspace.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/plan/streamline.hpp"

namespace harmex::plan {

struct HarmonicPlan {
  field::SolveSummary summary;  ///< of the last solve
  Streamline streamline;        ///< from the last solve's field
  field::HarmonicField field;   ///< the last field: pass it back as the next warm start
  int solves = 0;               ///< 1 + the tightened re-solves
  /// Steps not taken through the flux over all attempts: guard fallbacks, plus the gradient
  /// tracer's corner turns.
  int total_fallbacks = 0;
  double total_work_units = 0.0;
  std::uint64_t voxel_updates = 0;  ///< all solves: the paper's planning ops
  double time_s = 0.0;
};

/// Solves, follows the streamline from sensor_position and tightens on a stall. If the
/// sensor cell is a frontier, the streamline is just the start point with reached_frontier
/// and the view toward the unknown neighbours; with no frontier, its status is kNoFrontier.
/// Throws InvalidArgument for a sensor outside the grid, in an occupied or unknown cell, or
/// bad params. warm_start may be the previous plan's field (any grid geometry). A workspace
/// kept by the caller across plans saves the solver's allocations (same result).
HarmonicPlan plan_harmonic_path(const map::DenseGrid& grid, const Eigen::Vector3d& sensor_position,
                                const field::SolverParams& solver,
                                const StreamlineParams& streamline = {},
                                const field::HarmonicField* warm_start = nullptr,
                                field::SolverWorkspace* workspace = nullptr);

}  // namespace harmex::plan
