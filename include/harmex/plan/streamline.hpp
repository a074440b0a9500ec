// The streamline of max flow from the sensor (paper section IV-D): the path down the
// gradient of the harmonic field phi, which ends in a frontier cell because phi has no local
// minima. Integrated with RK4 on the unit direction -grad phi / |grad phi| (so the step is
// arc length and phi's scale, 1e-12 far from the sensor or not, does not matter), the
// gradient interpolated trilinearly between cell centres with walls mirrored (tangential to
// walls). Every step is checked cell by cell against the grid: the path never enters an
// occupied or unknown cell (a blocked step slides along the wall it would cross).
//
// Guard for an inexact field: if the continuous path stalls (relative gradient below a
// floor, or phi not falling over a window of steps: a cycle), it falls back to discrete
// steepest descent over face neighbours for a few cells and then resumes; each switch is a
// counted fallback. If the discrete descent stalls too (a local minimum of an unconverged
// field), the status says so and plan_harmonic_path re-solves tighter.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "harmex/field/harmonic_field.hpp"
#include "harmex/map/dense_grid.hpp"

namespace harmex::plan {

enum class StreamlineStatus {
  kReachedFrontier,  ///< the path entered a frontier cell (also when it started in one)
  kNoFrontier,       ///< the field has no frontier (exploration complete); the path is empty
  kStalled,          ///< the discrete descent found no lower neighbour (an inexact field)
  kMaxSteps,         ///< max_steps taken without reaching a frontier
};

const char* to_string(StreamlineStatus status);

/// How the streamline is drawn from the field.
enum class StreamlineTracer {
  kFlux,      ///< through the cell-face fluxes (flux_streamline.hpp), exact per cell
  kGradient,  ///< RK4 on the interpolated gradient with walls mirrored (the older tracer)
};

const char* to_string(StreamlineTracer tracer);

struct StreamlineParams {
  StreamlineTracer tracer = StreamlineTracer::kFlux;
  /// RK4 step as a fraction of a cell edge, in (0, 0.5].
  double step_cells = 0.5;
  /// A stall when h |grad phi| / max |phi| over the interpolation cells falls below this:
  /// relative, so it holds where phi is 1e-12 as well as near the sensor.
  double gradient_floor = 1e-6;
  /// A stall (a cycle) when phi has not fallen over this many steps.
  int progress_window_steps = 12;
  /// Discrete steepest-descent cells taken per fallback before the RK4 path resumes.
  int fallback_cells = 2;
  /// After this many fallbacks in one streamline the rest of the path is discrete descent:
  /// where an inexact far field makes the continuous path stall again each time it resumes
  /// (seen once in 1555 plans on geb079), the strictly falling discrete path still ends in a
  /// frontier (or stalls on a true local minimum) within the domain's cells.
  int max_fallbacks = 8;
  /// 0: 4 x the domain cells / step_cells + 100.
  int max_steps = 0;
  /// plan_harmonic_path: re-solves with tolerance x tighten_factor after a stall, at most
  /// this many times.
  int max_tightenings = 3;
  double tighten_factor = 1e-2;
  /// Flux tracer, plan_harmonic_path: the solve is good enough for the path when every
  /// interior cell the path passes balances its flux to this fraction of its outflow
  /// (|sum_j F_ij| <= ratio x sum of the outflows, the stopping rule sized to what the
  /// tracer reads); else it re-solves tighter (max_tightenings, tighten_factor). 0: off.
  double path_balance_ratio = 1e-2;

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

struct Streamline {
  StreamlineStatus status = StreamlineStatus::kStalled;
  std::string message;
  /// World points from the start to the end, at most step_cells apart.
  std::vector<Eigen::Vector3d> points;
  /// Unit view direction at the end: -grad phi there, i.e. into the unexplored region.
  Eigen::Vector3d end_view_direction = Eigen::Vector3d::UnitX();
  bool reached_frontier = false;
  map::CellIndex target_cell = map::CellIndex::Constant(-1);  ///< the frontier cell reached
  double length_m = 0.0;
  int fallbacks = 0;  ///< switches to discrete descent (0 on a converged field)
  /// One-cell descents round the stagnation point of a concave wall corner (the mirrored
  /// stencil's walls run through the centres of the cells beside them, so a path along a
  /// wall meets that point); normal on a converged field.
  int corner_turns = 0;
  /// Flux tracer: particles moved off a stagnation plane by a tie-break (a start at the
  /// centre of a symmetric cell), by 1e-9 of a cell; not a fallback.
  int ties = 0;
  int steps = 0;  ///< steps (RK4), or cells traced (flux)
  /// Flux tracer: the cells the path passes through, in order (the last the target).
  std::vector<map::CellIndex> cells;
  /// Diagnostics: the smallest phi and relative gradient met along the continuous path.
  double min_phi = 1.0;
  double min_relative_gradient = 1.0;
};

/// Follows the streamline from `start` (a world point in a domain cell of `field`, which must
/// share the grid's geometry). Throws InvalidArgument if the geometries differ or the start
/// is not in the field's domain.
Streamline follow_streamline(const map::DenseGrid& grid, const field::HarmonicField& field,
                             const Eigen::Vector3d& start, const StreamlineParams& params = {});

}  // namespace harmex::plan
