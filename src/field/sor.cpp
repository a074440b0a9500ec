// Red-black successive over-relaxation, parallel over cores (OpenMP). The 6-point stencil
// (4 in 2D) only couples cells of opposite parity of x + y + z, so each colour relaxes in
// parallel and the ordering is consistently ordered: Young's optimal factor applies.
//
// Automatic omega: the slowest error mode lives where a cell is farthest from any Dirichlet
// cell. With L the largest such distance (face steps, by a breadth-first search), that mode
// is close to a quarter sine over L cells (Dirichlet at one end, Neumann at the other), so
// the Jacobi spectral radius is about cos(pi / (2L)) and omega = 2 / (1 + sqrt(1 - rho^2)) =
// 2 / (1 + sin(pi / (2L))). Over-estimating omega costs little; under-estimating costs much,
// and the 1D estimate errs on the high side in rooms.
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <string>

#include "field/solvers.hpp"

namespace harmex::field::detail {

double auto_sor_omega(const DomainOperator& op, bool /*two_d*/) {
  const Csr& a = op.a;
  if (a.n == 0) return 1.0;
  std::vector<int> dist(a.n, -1);
  std::deque<int> queue;
  for (int i = 0; i < a.n; ++i) {
    double s = 0.0;
    for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) s += a.w[k];
    if (a.diag[i] > s) {  // a Dirichlet neighbour
      dist[i] = 1;
      queue.push_back(i);
    }
  }
  int longest = 1;
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    longest = std::max(longest, dist[i]);
    for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
      const int j = a.col[k];
      if (dist[j] < 0) {
        dist[j] = dist[i] + 1;
        queue.push_back(j);
      }
    }
  }
  const double pi = 3.14159265358979323846;
  return 2.0 / (1.0 + std::sin(pi / (2.0 * longest + 1.0)));
}

SolverRun run_sor(const DomainOperator& op, const SolverParams& params, double initial_rel, Vec x,
                  Vec r, WorkspaceData& /*ws*/) {
  SolverRun run;
  const int max_it = default_max_iterations(params);
  const double sweep_entries = op.a.entries();
  run.omega = params.sor_omega > 0.0 ? params.sor_omega : auto_sor_omega(op, false);
  if (params.sor_omega == 0.0) {
    run.entries += sweep_entries;  // the breadth-first search
    run.setup_entries += sweep_entries;
  }
  const bool by_change = params.effective_stop_rule() == StopRule::kMaxRelativeChange;
  ResidualSchedule schedule(params.tolerance);
  int next_check = 0;
  double best = std::numeric_limits<double>::infinity();
  while (true) {
    if (!by_change && (run.iterations == next_check || run.iterations == max_it)) {
      const double rel =
          run.iterations == 0 ? initial_rel : residual(op.a, op.b(), x, r) / op.b_norm;
      run.entries += sweep_entries;
      run.check_entries += sweep_entries;
      if (!std::isfinite(rel) || rel > 1e6 * std::max(best, 1.0)) {
        run.status = SolveStatus::kBreakdown;
        run.message = "sor: diverged (omega " + std::to_string(run.omega) + ")";
        return run;
      }
      best = std::min(best, rel);
      run.final_rel = rel;
      if (rel <= params.tolerance) {
        run.status = SolveStatus::kConverged;
        return run;
      }
      if (run.iterations == max_it) break;
      next_check = std::min(schedule.record(run.iterations, rel), max_it);
    }
    if (by_change && run.iterations == max_it) break;
    const double c1 = relax_rows(op.a, op.red, op.b(), x, run.omega, true);
    const double c2 = relax_rows(op.a, op.black, op.b(), x, run.omega, true);
    run.last_change = std::max(c1, c2);
    run.final_rel = std::numeric_limits<double>::quiet_NaN();  // x moved on
    ++run.iterations;
    run.entries += sweep_entries;
    if (by_change) {
      if (std::isnan(run.last_change)) {
        run.status = SolveStatus::kBreakdown;
        run.message = "sor: NaN in the field";
        return run;
      }
      if (run.last_change < params.max_relative_change) {
        run.status = SolveStatus::kConverged;
        return run;
      }
    }
  }
  run.status = SolveStatus::kMaxIterations;
  return run;
}

}  // namespace harmex::field::detail
