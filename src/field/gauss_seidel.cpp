// The paper's solver (section IV-C): lexicographic Gauss-Seidel, each cell replaced by its
// stencil average (Eq. (8), Eq. (9) at walls) using the values already updated this sweep,
// until the largest relative change of a sweep, Eq. (10), is below epsilon_t (1e-4 in the
// paper). Kept exact to the paper: it is the baseline of every speed figure. With the
// residual rule it stops on ||b - A x|| / ||b|| instead, for equal-accuracy comparisons.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "field/solvers.hpp"

namespace harmex::field::detail {

int default_max_iterations(const SolverParams& params) {
  if (params.max_iterations > 0) return params.max_iterations;
  return params.type == SolverType::kMultigrid ? 200 : 2000000;
}

int ResidualSchedule::record(int sweep, double rel) {
  int gap = std::max(1, sweep / 16);
  if (last_sweep_ >= 0 && sweep > last_sweep_ && rel > 0.0 && rel < last_rel_) {
    // Rate per sweep between the two checks; sweeps still needed at that rate.
    const double log_rate = std::log(rel / last_rel_) / (sweep - last_sweep_);
    const double needed = std::log(tolerance_ / rel) / log_rate;
    if (std::isfinite(needed)) gap = std::clamp(static_cast<int>(std::ceil(needed)), 1, gap);
  }
  last_sweep_ = sweep;
  last_rel_ = rel;
  return sweep + gap;
}

SolverRun run_gauss_seidel(const DomainOperator& op, const SolverParams& params, double initial_rel,
                           Vec x, Vec r, WorkspaceData& /*ws*/) {
  SolverRun run;
  const int max_it = default_max_iterations(params);
  const double sweep_entries = op.a.entries();
  if (params.effective_stop_rule() == StopRule::kMaxRelativeChange) {
    while (run.iterations < max_it) {
      run.last_change = gauss_seidel_sweep(op.a, op.b(), x);
      ++run.iterations;
      run.entries += sweep_entries;
      if (std::isnan(run.last_change)) {
        run.status = SolveStatus::kBreakdown;
        run.message = "gauss-seidel: NaN in the field";
        return run;
      }
      if (run.last_change < params.max_relative_change) {
        run.status = SolveStatus::kConverged;
        return run;
      }
    }
    run.status = SolveStatus::kMaxIterations;
    return run;
  }
  ResidualSchedule schedule(params.tolerance);
  int next_check = 0;
  while (true) {
    if (run.iterations == next_check || run.iterations == max_it) {
      const double rel =
          run.iterations == 0 ? initial_rel : residual(op.a, op.b(), x, r, false) / op.b_norm;
      run.entries += sweep_entries;
      run.check_entries += sweep_entries;
      if (!std::isfinite(rel)) {
        run.status = SolveStatus::kBreakdown;
        run.message = "gauss-seidel: NaN in the field";
        return run;
      }
      run.final_rel = rel;
      if (rel <= params.tolerance) {
        run.status = SolveStatus::kConverged;
        return run;
      }
      if (run.iterations == max_it) break;
      next_check = std::min(schedule.record(run.iterations, rel), max_it);
    }
    run.last_change = gauss_seidel_sweep(op.a, op.b(), x);
    run.final_rel = std::numeric_limits<double>::quiet_NaN();  // x moved on
    ++run.iterations;
    run.entries += sweep_entries;
  }
  run.status = SolveStatus::kMaxIterations;
  return run;
}

}  // namespace harmex::field::detail
