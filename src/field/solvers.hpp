// Private: the three solvers behind solve_dirichlet, each improving x for A x = b in place,
// and the Krylov methods the multigrid solver hands over to.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

#include "field/operator.hpp"
#include "field/workspace.hpp"
#include "harmex/field/solve_summary.hpp"
#include "harmex/field/solver_params.hpp"

namespace harmex::field::detail {

/// What a solver reports back; solve_dirichlet turns entries into work units.
struct SolverRun {
  SolveStatus status = SolveStatus::kMaxIterations;
  std::string message;
  int iterations = 0;
  double entries = 0.0;        ///< stencil/vector entries touched, all included
  double setup_entries = 0.0;  ///< of which the multigrid hierarchy
  double check_entries = 0.0;  ///< of which residual checks
  double setup_time_s = 0.0;
  double last_change = 0.0;  ///< Eq. (10) of the last iteration
  /// ||b - A x|| / ||b|| of the returned x when the solver computed it from exactly that x
  /// (NaN otherwise: solve_dirichlet then computes it).
  double final_rel = std::numeric_limits<double>::quiet_NaN();
  int levels = 1;
  double omega = 1.0;
};

int default_max_iterations(const SolverParams& params);

/// When a stationary method (one sweep per iteration) next checks its residual: often enough
/// to stop within a few percent of the first sweep that meets the target, rarely enough that
/// the checks cost a few percent. From the rate seen between checks it predicts the sweep
/// that meets the target and checks there, never later than 1/16 of the sweeps so far.
class ResidualSchedule {
 public:
  explicit ResidualSchedule(double tolerance) : tolerance_(tolerance) {}
  /// Records the relative residual found at sweep `sweep`; returns the next sweep to check.
  int record(int sweep, double rel);

 private:
  double tolerance_;
  int last_sweep_ = -1;
  double last_rel_ = 0.0;
};

/// Each improves x in place; initial_rel is ||b - A x|| / ||b|| of the x passed in (computed
/// by the caller, counted as the solver's first residual check), r holds that residual
/// b - A x on entry and is scratch afterwards. Work memory comes from ws (x and r may be
/// views of ws.x and ws.r; the solvers use neither buffer directly).
SolverRun run_gauss_seidel(const DomainOperator& op, const SolverParams& params, double initial_rel,
                           Vec x, Vec r, WorkspaceData& ws);
SolverRun run_sor(const DomainOperator& op, const SolverParams& params, double initial_rel, Vec x,
                  Vec r, WorkspaceData& ws);
SolverRun run_multigrid(const DomainOperator& op, const SolverParams& params, double initial_rel,
                        Vec x, Vec r, WorkspaceData& ws);

/// Conjugate gradients from x preconditioned by mg's symmetric cycle (mg built with krylov
/// kCg on a symmetric operator). r holds b - A x on entry and that of the returned x on exit;
/// true_rel is its norm over ||b||. Returns the iterations (cycles) used.
int conjugate_gradient(const DomainOperator& op, const Multigrid& mg, double tol,
                       int max_iterations, Vec x, Vec r, WorkspaceData& ws, double& entries,
                       double& true_rel);

/// The relaxation factor chosen for sor when params.sor_omega is 0.
double auto_sor_omega(const DomainOperator& op, bool two_d);

}  // namespace harmex::field::detail
