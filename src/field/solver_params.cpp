#include "harmex/field/solver_params.hpp"

#include <cmath>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/field/solve_summary.hpp"

namespace harmex::field {

const char* to_string(SolverType type) {
  switch (type) {
    case SolverType::kGaussSeidel:
      return "gauss-seidel";
    case SolverType::kSor:
      return "sor";
    case SolverType::kMultigrid:
      return "multigrid";
  }
  return "?";
}

SolverType parse_solver_type(const std::string& name) {
  for (SolverType t : {SolverType::kGaussSeidel, SolverType::kSor, SolverType::kMultigrid}) {
    if (name == to_string(t)) return t;
  }
  throw InvalidArgument("solver: unknown solver '" + name +
                        "' (expected gauss-seidel, sor or multigrid)");
}

const char* to_string(Krylov krylov) {
  switch (krylov) {
    case Krylov::kNone:
      return "none";
    case Krylov::kGmres:
      return "gmres";
    case Krylov::kBiCGStab:
      return "bicgstab";
    case Krylov::kCg:
      return "cg";
  }
  return "?";
}

Krylov parse_krylov(const std::string& name) {
  for (Krylov k : {Krylov::kNone, Krylov::kGmres, Krylov::kBiCGStab, Krylov::kCg}) {
    if (name == to_string(k)) return k;
  }
  throw InvalidArgument("solver: unknown Krylov method '" + name +
                        "' (expected none, gmres, bicgstab or cg)");
}

const char* to_string(StopRule rule) {
  switch (rule) {
    case StopRule::kAuto:
      return "auto";
    case StopRule::kRelativeResidual:
      return "relative-residual";
    case StopRule::kMaxRelativeChange:
      return "max-relative-change";
  }
  return "?";
}

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged:
      return "converged";
    case SolveStatus::kMaxIterations:
      return "max-iterations";
    case SolveStatus::kSensorOnFrontier:
      return "sensor-on-frontier";
    case SolveStatus::kNoFrontier:
      return "no-frontier";
    case SolveStatus::kBreakdown:
      return "breakdown";
  }
  return "?";
}

void SymmetricCycleParams::validate() const {
  // At least one sweep: without smoothing the cycle P A_c^-1 P^T is singular, and CG stalls.
  if (smoothing < 1 || smoothing > 20) {
    throw InvalidArgument("multigrid.cg.smoothing must be in 1..20, got " +
                          std::to_string(smoothing));
  }
  if (!(smoother_omega > 0.0 && smoother_omega < 2.0)) {
    throw InvalidArgument("multigrid.cg.smoother_omega must be in (0, 2), got " +
                          std::to_string(smoother_omega));
  }
}

void MultigridParams::validate() const {
  if (pre_smoothing < 0 || pre_smoothing > 20) {
    throw InvalidArgument("multigrid.pre_smoothing must be in 0..20, got " +
                          std::to_string(pre_smoothing));
  }
  if (post_smoothing < 0 || post_smoothing > 20) {
    throw InvalidArgument("multigrid.post_smoothing must be in 0..20, got " +
                          std::to_string(post_smoothing));
  }
  if (pre_smoothing + post_smoothing < 1) {
    throw InvalidArgument("multigrid: pre_smoothing + post_smoothing must be at least 1");
  }
  if (!(smoother_omega > 0.0 && smoother_omega < 2.0)) {
    throw InvalidArgument("multigrid.smoother_omega must be in (0, 2), got " +
                          std::to_string(smoother_omega));
  }
  if (cycle_index < 1 || cycle_index > 2) {
    throw InvalidArgument("multigrid.cycle_index must be 1 (V) or 2 (W), got " +
                          std::to_string(cycle_index));
  }
  if (max_levels < 1 || max_levels > 64) {
    throw InvalidArgument("multigrid.max_levels must be in 1..64, got " +
                          std::to_string(max_levels));
  }
  if (coarsest_max_cells < 1 || coarsest_max_cells > 20000) {
    throw InvalidArgument("multigrid.coarsest_max_cells must be in 1..20000, got " +
                          std::to_string(coarsest_max_cells));
  }
  if (gmres_restart < 1 || gmres_restart > 500) {
    throw InvalidArgument("multigrid.gmres_restart must be in 1..500, got " +
                          std::to_string(gmres_restart));
  }
  cg.validate();
  if (!(switch_to_krylov_above > 0.0 && switch_to_krylov_above <= 1.0)) {
    throw InvalidArgument("multigrid.switch_to_krylov_above must be in (0, 1], got " +
                          std::to_string(switch_to_krylov_above));
  }
}

void SolverParams::validate() const {
  if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0)) {
    throw InvalidArgument("solver.tolerance (relative residual) must be in (0, 1), got " +
                          std::to_string(tolerance));
  }
  if (!(std::isfinite(max_relative_change) && max_relative_change > 0.0)) {
    throw InvalidArgument("solver.max_relative_change (Eq. 10 epsilon_t) must be > 0, got " +
                          std::to_string(max_relative_change));
  }
  if (max_iterations < 0) {
    throw InvalidArgument("solver.max_iterations must be >= 0 (0: default), got " +
                          std::to_string(max_iterations));
  }
  if (!(sor_omega == 0.0 || (sor_omega > 0.0 && sor_omega < 2.0))) {
    throw InvalidArgument("solver.sor_omega must be 0 (auto) or in (0, 2), got " +
                          std::to_string(sor_omega));
  }
  if (threads < 0 || threads > 1024) {
    throw InvalidArgument("solver.threads must be in 0..1024 (0: automatic), got " +
                          std::to_string(threads));
  }
  if (parallel_min_unknowns < 0) {
    throw InvalidArgument("solver.parallel_min_unknowns must be >= 0, got " +
                          std::to_string(parallel_min_unknowns));
  }
  if (stop_rule == StopRule::kMaxRelativeChange && type == SolverType::kMultigrid) {
    throw InvalidArgument(
        "solver.stop_rule max-relative-change (Eq. 10) applies to gauss-seidel and sor only; "
        "multigrid stops on the relative residual");
  }
  if (neumann != NeumannForm::kMirror && neumann != NeumannForm::kFace) {
    throw InvalidArgument("solver.neumann must be mirror or face");
  }
  if (multigrid.krylov == Krylov::kCg && neumann != NeumannForm::kFace) {
    // Refused rather than replaced by GMRES: a caller asking for CG gets CG or an error.
    throw InvalidArgument(
        "solver: multigrid.krylov cg needs a symmetric matrix, solver.neumann face; the "
        "mirror of Eq. (9) is not symmetric (use krylov gmres, or neumann face)");
  }
  multigrid.validate();
}

StopRule SolverParams::effective_stop_rule() const {
  if (stop_rule != StopRule::kAuto) return stop_rule;
  return type == SolverType::kGaussSeidel ? StopRule::kMaxRelativeChange
                                          : StopRule::kRelativeResidual;
}

}  // namespace harmex::field
