#include "harmex/field/screened_solve.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "field/multigrid.hpp"
#include "field/operator.hpp"
#include "field/thread_scope.hpp"
#include "field/workspace.hpp"
#include "harmex/core/error.hpp"
#include "harmex/field/face_weights.hpp"
#include "harmex/map/frontier.hpp"

namespace harmex::field {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Unknowns below this solve on one thread: SolverParams::parallel_min_unknowns' default, for
// its reason (OpenMP's barriers cost more than short loops on a loaded machine).
const int kParallelMinUnknowns = SolverParams().parallel_min_unknowns;

using detail::ThreadScope;

// The worst local relative residual over the rows whose value is at least `floor` (all rows
// when floor is 0 or below): the stop rule of the header.
double worst_local_residual(const detail::Csr& a, detail::CVec x, detail::CVec r, double floor) {
  double worst = 0.0;
  for (int i = 0; i < a.n; ++i) {
    if (floor > 0.0 && !(x[i] >= floor)) continue;
    const double scale = a.diag[i] * std::abs(x[i]);
    const double rel = scale > 0.0 ? std::abs(r[i]) / scale
                                   : (r[i] == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
    if (std::isnan(rel)) return rel;
    worst = std::max(worst, rel);
  }
  return worst;
}

}  // namespace

void ScreenedSolveParams::validate() const {
  if (!(std::isfinite(kappa_per_m) && kappa_per_m > 0.0)) {
    throw InvalidArgument("screened solve: kappa_per_m must be positive, got " +
                          std::to_string(kappa_per_m));
  }
  multigrid.validate();
  if (multigrid.krylov != Krylov::kNone) {
    throw InvalidArgument(
        "screened solve: multigrid.krylov must be none (a Krylov method's inner products lose "
        "the precision of the small values)");
  }
  if (!(local_tolerance > 0.0 && local_tolerance < 1.0)) {
    throw InvalidArgument("screened solve: local_tolerance must be in (0, 1), got " +
                          std::to_string(local_tolerance));
  }
  if (!(relevance_ratio > 0.0 && relevance_ratio <= 1.0)) {
    throw InvalidArgument("screened solve: relevance_ratio must be in (0, 1], got " +
                          std::to_string(relevance_ratio));
  }
  if (max_cycles < 1) {
    throw InvalidArgument("screened solve: max_cycles must be at least 1, got " +
                          std::to_string(max_cycles));
  }
  if (threads < 0) {
    throw InvalidArgument("screened solve: threads must be 0 (automatic) or positive, got " +
                          std::to_string(threads));
  }
}

SolveSummary solve_screened(HarmonicField& field, const ScreenedSolveParams& params,
                            const map::CellIndex& reference, SolverWorkspace* workspace) {
  params.validate();
  if (!field.contains(reference)) {
    throw InvalidArgument("screened solve: the reference cell is outside the field");
  }
  const auto t0 = Clock::now();
  SolveSummary s;
  s.solver = SolverType::kMultigrid;
  s.stop_rule = StopRule::kRelativeResidual;
  s.neumann = params.neumann;
  std::optional<SolverWorkspace> local;
  if (!workspace) workspace = &local.emplace();
  detail::WorkspaceData& ws = detail::WorkspaceAccess::data(*workspace);
  detail::DomainOperator& op = ws.op;
  detail::build_operator(field, params.neumann, op, ws.index);
  const int n = op.a.n;
  // The screening term kappa^2 h^2 on every row's diagonal, kept apart as the reaction so
  // that multigrid's coarse rows carry it too (without it the coarse correction of the
  // smooth modes, those below kappa^2 h^2 in the Laplacian's spectrum, would overshoot).
  const double screening = std::pow(params.kappa_per_m * field.cell_m(), 2);
  op.a.reaction.assign(static_cast<std::size_t>(n), screening);
  for (int i = 0; i < n; ++i) {
    op.a.diag[i] += screening;
    op.a.inv_diag[i] = 1.0 / op.a.diag[i];
  }
  s.interior_cells = static_cast<std::size_t>(n);
  s.frontier_cells = field.count(CellRole::kFrontier);
  s.domain_cells = s.interior_cells + s.frontier_cells + field.count(CellRole::kSource);
  const int threads = params.threads > 0 ? params.threads : (n < kParallelMinUnknowns ? 1 : 0);
  ThreadScope thread_scope(threads);
  s.threads = omp_get_max_threads();
  auto x = ws.x.view(n);
  auto r = ws.r.view(n);
  x.setZero();
  const int ref_row = ws.index[field.linear(reference)];
  if (n == 0 || op.b_norm == 0.0) {
    detail::scatter(op, x, field);
    s.status = SolveStatus::kConverged;
    s.relative_residual = 0.0;
    s.time_s = seconds_since(t0);
    s.message = "screened solve: nothing to solve";
    return s;
  }
  r = op.b();  // the zero field's residual
  double entries = 0.0, setup_entries = 0.0;
  ws.mg.build(op, params.multigrid, setup_entries);
  s.levels = ws.mg.levels();
  s.setup_time_s = seconds_since(t0);
  entries += setup_entries;
  double worst = std::numeric_limits<double>::infinity();
  while (s.iterations < params.max_cycles) {
    ws.mg.correct(op.b(), r, x, entries);
    ++s.iterations;
    const double ref = ref_row >= 0 ? x[ref_row] : 0.0;
    if (ref_row >= 0 && !(ref > 0.0)) continue;  // the reference not yet resolved
    worst = worst_local_residual(op.a, x, r, ref * params.relevance_ratio);
    entries += n;
    if (std::isnan(worst)) break;
    if (worst <= params.local_tolerance) break;
  }
  detail::scatter(op, x, field);
  s.relative_residual = worst;
  if (std::isnan(worst)) {
    s.status = SolveStatus::kBreakdown;
  } else {
    s.status =
        worst <= params.local_tolerance ? SolveStatus::kConverged : SolveStatus::kMaxIterations;
  }
  const double unit = op.a.entries();
  s.work_units = entries / unit;
  s.setup_work_units = setup_entries / unit;
  s.voxel_updates = static_cast<std::uint64_t>(std::llround(s.work_units * n));
  s.time_s = seconds_since(t0);
  s.message = "screened solve: " + std::string(to_string(s.status)) + " after " +
              std::to_string(s.iterations) + " cycles, worst local residual " +
              std::to_string(worst);
  return s;
}

double screened_local_residual(const HarmonicField& field, double kappa_per_m, NeumannForm form,
                               const map::CellIndex& c) {
  if (!field.contains(c) || field.role(c) != CellRole::kInterior) {
    throw InvalidArgument("screened residual: the cell is not an interior cell of the field");
  }
  const FaceWeights w = face_weights(field, c, form);
  double d = std::pow(kappa_per_m * field.cell_m(), 2);
  double sum = 0.0;
  for (int k = 0; k < 6; ++k) {
    if (w[k] == 0.0) continue;
    d += w[k];
    sum += w[k] * field.phi(c + map::kFaceNeighbours[k]);
  }
  const double scale = d * std::abs(field.phi(c));
  const double res = std::abs(d * field.phi(c) - sum);
  if (scale == 0.0) return res == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return res / scale;
}

}  // namespace harmex::field
