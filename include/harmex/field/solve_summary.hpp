// What a harmonic-field solve did: a status (never an exception for "did not converge"),
// the cost in comparable units and the accuracy reached.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "harmex/field/solver_params.hpp"

namespace harmex::field {

enum class SolveStatus {
  kConverged,         ///< the stop rule was met
  kMaxIterations,     ///< stopped by max_iterations; the field is the last iterate
  kSensorOnFrontier,  ///< the sensor cell is itself a frontier: nothing to solve, look around
  kNoFrontier,        ///< no frontier reachable from the sensor: exploration is complete
  kBreakdown,         ///< a numerical breakdown (NaN, divergence); the field is the best iterate
};

const char* to_string(SolveStatus status);

struct SolveSummary {
  SolveStatus status = SolveStatus::kMaxIterations;
  std::string message;
  SolverType solver = SolverType::kMultigrid;
  StopRule stop_rule = StopRule::kRelativeResidual;  ///< the rule in force (kAuto resolved)
  NeumannForm neumann = NeumannForm::kMirror;        ///< the wall form of the system solved

  /// Sweeps (gauss-seidel, sor), V-cycles or BiCGStab iterations (multigrid).
  int iterations = 0;
  /// Cost in sweep-equivalents: one unit is one Gauss-Seidel sweep over the unknowns (every
  /// stencil entry touched once). Multigrid counts every level's smoothing, residuals,
  /// transfers, its setup and BiCGStab's extra products and vector operations, each by the
  /// entries it touches divided by the finest level's stencil entries.
  double work_units = 0.0;
  double setup_work_units = 0.0;  ///< the part of work_units spent building the hierarchy
  /// Residual checks (gauss-seidel/sor with the residual rule), included in work_units.
  double check_work_units = 0.0;
  /// The paper's "planning ops": round(work_units * interior_cells), voxel updates.
  std::uint64_t voxel_updates = 0;

  double time_s = 0.0;        ///< wall time of the whole solve, set-up included
  double setup_time_s = 0.0;  ///< domain operator (and multigrid hierarchy) construction

  /// True relative residual ||b - A phi|| / ||b|| of the returned field (0 when b = 0).
  double relative_residual = std::numeric_limits<double>::quiet_NaN();
  /// ... and of the field the solver started from (multigrid drops a warm start whose
  /// residual exceeds the zero field's, 1, and reports 1).
  double initial_relative_residual = std::numeric_limits<double>::quiet_NaN();
  /// The paper's Eq. (10), max_i |phi_i^k - phi_i^(k-1)| / |phi_i^(k-1)| over interior cells:
  /// for gauss-seidel that of its last sweep (its stop statistic); for sor and multigrid that
  /// of one Gauss-Seidel sweep applied to the returned field (not counted as work), so the
  /// number means the same for every solver. Infinite if a zero value would change.
  double max_relative_change = std::numeric_limits<double>::quiet_NaN();

  std::size_t domain_cells = 0;        ///< free cells connected to the sensor (Dirichlet included)
  std::size_t interior_cells = 0;      ///< the unknowns: domain cells that are not Dirichlet
  std::size_t frontier_cells = 0;      ///< Dirichlet phi = 0 cells in the domain
  std::size_t cut_off_free_cells = 0;  ///< free cells outside the domain (other components)
  int levels = 0;                      ///< multigrid levels (1 for the single-grid solvers)
  double omega = 1.0;                  ///< relaxation factor used (sor)
  int threads = 1;                     ///< OpenMP threads used

  bool converged() const { return status == SolveStatus::kConverged; }
};

}  // namespace harmex::field
