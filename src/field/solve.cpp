#include "harmex/field/solve.hpp"

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <deque>
#include <optional>
#include <string>

#include "field/operator.hpp"
#include "field/solvers.hpp"
#include "field/thread_scope.hpp"
#include "field/workspace.hpp"
#include "harmex/core/error.hpp"
#include "harmex/map/frontier.hpp"

namespace harmex::field {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string cell_string(const map::CellIndex& c) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "(" + std::string.
  std::string s(1, '(');
  s += std::to_string(c.x());
  s += ", ";
  s += std::to_string(c.y());
  s += ", ";
  s += std::to_string(c.z());
  s += ')';
  return s;
}

int face_neighbours(const HarmonicField& f) { return f.is_2d() ? 4 : 6; }

// Interior cells take the earlier field's value at their centre's world position; cells new
// to the domain take the mean of their already-valued neighbours, layer by layer outwards
// (breadth first), so a grown region starts as a smooth continuation of the old field.
// Returns the cells where the source moved: interior cells that were the earlier field's
// source, and the source cell if it was not.
std::vector<map::CellIndex> apply_warm_start(const HarmonicField& warm, HarmonicField& field) {
  const std::size_t n = field.size();
  std::vector<std::uint8_t> state(n, 0);  // 0 no value, 1 queued, 2 valued
  std::deque<std::size_t> queue;
  std::vector<map::CellIndex> moved_source;
  for (std::size_t i = 0; i < n; ++i) {
    const CellRole r = field.role(i);
    if (!in_domain(r)) continue;
    if (r == CellRole::kInterior) {
      const auto wc = warm.cell_of(field.center(field.unlinear(i)));
      if (!wc || !in_domain(warm.role(*wc)) || !std::isfinite(warm.phi(*wc))) continue;
      field.set_phi(i, warm.phi(*wc));
      if (warm.role(*wc) == CellRole::kSource) moved_source.push_back(field.unlinear(i));
    } else if (r == CellRole::kSource) {
      const auto wc = warm.cell_of(field.center(field.unlinear(i)));
      if (!wc || warm.role(*wc) != CellRole::kSource) moved_source.push_back(field.unlinear(i));
    }
    state[i] = 2;
    queue.push_back(i);
  }
  const int nn = face_neighbours(field);
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const map::CellIndex c = field.unlinear(i);
    if (state[i] == 1) {
      double sum = 0.0;
      int count = 0;
      for (int k = 0; k < nn; ++k) {
        const map::CellIndex m = c + map::kFaceNeighbours[k];
        if (!field.contains(m)) continue;
        const std::size_t j = field.linear(m);
        if (state[j] == 2 && in_domain(field.role(j))) {
          sum += field.phi(j);
          ++count;
        }
      }
      field.set_phi(i, count > 0 ? sum / count : 0.0);
      state[i] = 2;
    }
    for (int k = 0; k < nn; ++k) {
      const map::CellIndex m = c + map::kFaceNeighbours[k];
      if (!field.contains(m)) continue;
      const std::size_t j = field.linear(m);
      if (state[j] == 0 && field.role(j) == CellRole::kInterior) {
        state[j] = 1;
        queue.push_back(j);
      }
    }
  }
  return moved_source;
}

// After the sensor moved, the warm field is off by O(1) next to the old and the new source
// cell (the old one still holds phi = 1, the new one's neighbours the old, smaller values),
// and that local error makes nearly all of the residual (1.85 ||b|| on the room against
// the zero field's 1). A few Gauss-Seidel sweeps over the unknowns within
// kWarmRelaxRadius cells of either remove it for a small fraction of a sweep: measured on
// the room, 8 sweeps over 9^3 boxes (0.47 units) bring it to 0.096, which saves one to two
// V-cycles. Returns the entries touched.
constexpr int kWarmRelaxRadius = 4;
constexpr int kWarmRelaxSweeps = 8;

double relax_around(const detail::DomainOperator& op, const HarmonicField& field,
                    const std::vector<int>& index, const std::vector<map::CellIndex>& seeds,
                    detail::Vec x, std::vector<int>& rows) {
  rows.clear();
  const Eigen::Vector3i lo_bound = Eigen::Vector3i::Zero();
  const Eigen::Vector3i hi_bound = field.dims() - Eigen::Vector3i::Ones();
  for (const map::CellIndex& c : seeds) {
    const Eigen::Vector3i lo = (c.array() - kWarmRelaxRadius).matrix().cwiseMax(lo_bound);
    const Eigen::Vector3i hi = (c.array() + kWarmRelaxRadius).matrix().cwiseMin(hi_bound);
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int xx = lo.x(); xx <= hi.x(); ++xx) {
          const int row = index[field.linear(map::CellIndex(xx, y, z))];
          if (row >= 0) rows.push_back(row);
        }
      }
    }
  }
  std::sort(rows.begin(), rows.end());  // lexicographic, as the paper's sweep
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  const detail::Csr& a = op.a;
  const auto b = op.b();
  double touched = 0.0;
  for (int s = 0; s < kWarmRelaxSweeps; ++s) {
    for (const int i : rows) {
      double v = b[i];
      for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) v += a.w[k] * x[a.col[k]];
      x[i] = v * a.inv_diag[i];  // Eq. (8) / (9): the stencil average
      touched += 1.0 + (a.ptr[i + 1] - a.ptr[i]);
    }
  }
  return touched;
}

// Every unknown must reach a Dirichlet cell, or the system is a singular pure-Neumann one.
bool every_unknown_reaches_dirichlet(const detail::DomainOperator& op,
                                     std::vector<std::uint8_t>& seen, std::vector<int>& stack) {
  const detail::Csr& a = op.a;
  seen.assign(a.n, 0);
  stack.clear();
  for (int i = 0; i < a.n; ++i) {
    double s = 0.0;
    for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) s += a.w[k];
    if (a.diag[i] > s) {
      seen[i] = 1;
      stack.push_back(i);
    }
  }
  std::size_t reached = stack.size();
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
      const int j = a.col[k];
      if (!seen[j]) {
        seen[j] = 1;
        ++reached;
        stack.push_back(j);
      }
    }
  }
  return reached == static_cast<std::size_t>(a.n);
}

using detail::ThreadScope;

}  // namespace

namespace {

void check_sensor(const map::DenseGrid& grid, const map::CellIndex& sensor) {
  if (!grid.contains(sensor)) {
    throw InvalidArgument("field: sensor cell " + cell_string(sensor) + " is outside the grid of " +
                          cell_string(grid.dims()) + " cells");
  }
  if (grid.state(sensor) != map::CellState::kFree) {
    throw InvalidArgument("field: sensor cell " + cell_string(sensor) + " is " +
                          map::to_string(grid.state(sensor)) + ", expected a free cell");
  }
}

// The exploration problem into f, reusing f's arrays and the queue's. Neighbours by stride
// and coordinate bounds rather than through grid.state(CellIndex) (each a bounds test and
// an index computation): about 3x faster on geb079's 0.46 M cells.
void build_exploration_problem(const map::DenseGrid& grid, const map::CellIndex& sensor,
                               HarmonicField& f, ProblemStats* stats,
                               std::vector<map::CellIndex>& queue) {
  check_sensor(grid, sensor);
  f.reset(grid);
  const std::vector<map::CellState>& cells = grid.cells();
  const std::size_t size = cells.size();
  std::size_t free_cells = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (cells[i] == map::CellState::kOccupied) {
      f.set_role(i, CellRole::kWall);
    } else if (cells[i] == map::CellState::kFree) {
      ++free_cells;
    }
  }
  const Eigen::Vector3i dims = grid.dims();
  const std::ptrdiff_t stride[3] = {1, dims.x(), static_cast<std::ptrdiff_t>(dims.x()) * dims.y()};
  const int axes = grid.is_2d() ? 2 : 3;
  // map::is_frontier: a free cell with an unknown face neighbour (outside the grid reads as
  // occupied, so the box edge is never a frontier).
  const auto frontier = [&](const map::CellIndex& c, std::size_t i) {
    for (int a = 0; a < axes; ++a) {
      if (c[a] + 1 < dims[a] && cells[i + stride[a]] == map::CellState::kUnknown) return true;
      if (c[a] > 0 && cells[i - stride[a]] == map::CellState::kUnknown) return true;
    }
    return false;
  };
  // Flood over free cells from the sensor. A frontier cell joins the domain as a Dirichlet
  // phi = 0 cell but the flood does not pass it: beyond it the field is identically 0.
  const std::size_t s0 = grid.linear(sensor);
  f.set(sensor, CellRole::kSource, 1.0);
  queue.clear();
  queue.push_back(sensor);
  std::size_t head = 0;
  std::size_t domain = 1;
  std::size_t frontier_cells = 0;
  while (head < queue.size()) {
    const map::CellIndex c = queue[head++];
    const std::size_t i = grid.linear(c);
    for (int a = 0; a < axes; ++a) {
      for (int side = 0; side < 2; ++side) {
        map::CellIndex m = c;
        m[a] += side == 0 ? 1 : -1;
        if (m[a] < 0 || m[a] >= dims[a]) continue;
        const std::size_t j = side == 0 ? i + stride[a] : i - stride[a];
        if (cells[j] != map::CellState::kFree || f.role(j) != CellRole::kUnknown) continue;
        ++domain;
        if (frontier(m, j)) {
          f.set_role(j, CellRole::kFrontier);  // phi = 0 (Eq. (3)), as reset left it
          ++frontier_cells;
        } else {
          f.set_role(j, CellRole::kInterior);
          queue.push_back(m);
        }
      }
    }
  }
  if (stats) {
    stats->domain_cells = domain;
    stats->frontier_cells = frontier_cells;
    stats->cut_off_free_cells = free_cells - domain;
    stats->sensor_on_frontier = frontier(sensor, s0);
  }
}

}  // namespace

HarmonicField make_exploration_problem(const map::DenseGrid& grid, const map::CellIndex& sensor,
                                       ProblemStats* stats) {
  HarmonicField f;
  std::vector<map::CellIndex> queue;
  build_exploration_problem(grid, sensor, f, stats, queue);
  return f;
}

namespace {

// flooded: the field is an exploration problem, its domain flooded from the source cell, so
// every unknown reaches a Dirichlet cell (the source) by construction and the check, a
// search over the whole operator, is skipped (kept as an assertion in checked builds).
SolveSummary solve_dirichlet_impl(HarmonicField& field, const SolverParams& params,
                                  const HarmonicField* warm_start, SolverWorkspace* workspace,
                                  bool flooded) {
  params.validate();
  const auto t0 = Clock::now();
  SolveSummary s;
  s.solver = params.type;
  s.stop_rule = params.effective_stop_rule();
  s.neumann = params.neumann;

  // Without a caller's workspace, a fresh one for this solve: the same code path, so a
  // workspace can change the time but never the result.
  std::optional<SolverWorkspace> local;
  if (!workspace) workspace = &local.emplace();
  detail::WorkspaceData& ws = detail::WorkspaceAccess::data(*workspace);
  detail::DomainOperator& op = ws.op;
  detail::build_operator(field, params.neumann, op, ws.index);
  // Serial below parallel_min_unknowns (see solver_params.hpp). Eigen's dense and sparse LU
  // of multigrid's coarsest level read the same OpenMP setting.
  int threads = params.threads;
  if (threads == 0 && op.a.n < params.parallel_min_unknowns) threads = 1;
  if (params.type == SolverType::kGaussSeidel) threads = 1;
  ThreadScope thread_scope(threads);
  s.threads = omp_get_max_threads();
  assert(!flooded || every_unknown_reaches_dirichlet(op, ws.seen, ws.stack));
  if (!flooded && !every_unknown_reaches_dirichlet(op, ws.seen, ws.stack)) {
    throw InvalidArgument(
        "field: some interior cells reach no Dirichlet cell (a pure Neumann region has no "
        "unique solution)");
  }
  s.interior_cells = static_cast<std::size_t>(op.a.n);
  s.frontier_cells = field.count(CellRole::kFrontier);
  s.domain_cells = s.interior_cells + s.frontier_cells + field.count(CellRole::kSource);
  std::vector<map::CellIndex> moved_source;
  if (warm_start && !warm_start->empty()) moved_source = apply_warm_start(*warm_start, field);
  auto x = ws.x.view(op.a.n);
  double warm_entries = 0.0;
  if (warm_start) {
    detail::gather(op, field, x);
    if (params.type == SolverType::kMultigrid && !moved_source.empty()) {
      warm_entries = relax_around(op, field, ws.index, moved_source, x, ws.stack);
    }
  } else {
    x.setZero();
  }
  const double operator_time = seconds_since(t0);

  if (op.a.n == 0 || op.b_norm == 0.0) {
    // Nothing to solve, or all Dirichlet values zero: phi = 0 exactly.
    x.setZero();
    detail::scatter(op, x, field);
    s.status = SolveStatus::kConverged;
    s.relative_residual = 0.0;
    s.initial_relative_residual = 0.0;
    s.max_relative_change = 0.0;
    s.setup_time_s = operator_time;
    s.time_s = seconds_since(t0);
    return s;
  }
  auto r = ws.r.view(op.a.n);
  const bool parallel = params.type != SolverType::kGaussSeidel;
  // The solvers' first residual check: computed once here, counted as work by the solver.
  s.initial_relative_residual = detail::residual(op.a, op.b(), x, r, parallel) / op.b_norm;
  if (warm_start && params.type == SolverType::kMultigrid && s.initial_relative_residual > 1.0) {
    // The zero field's residual is b itself, relative residual exactly 1, known without a
    // product: a warm start worse than that (after the sensor moved, the old source cell
    // still holds phi = 1 next to values near 1 / r: 1.85 on the room, 2.5 on geb079) would
    // only cost multigrid cycles, which cut the residual by a factor each whatever the
    // start, so it starts from zero instead. (Not for the stationary solvers: there the
    // warm field's smooth part, which the residual barely sees, is what saves sweeps.)
    x.setZero();
    r = op.b();
    s.initial_relative_residual = 1.0;
  }

  detail::SolverRun run;
  switch (params.type) {
    case SolverType::kGaussSeidel:
      run = detail::run_gauss_seidel(op, params, s.initial_relative_residual, x, r, ws);
      break;
    case SolverType::kSor:
      run = detail::run_sor(op, params, s.initial_relative_residual, x, r, ws);
      break;
    case SolverType::kMultigrid:
      run = detail::run_multigrid(op, params, s.initial_relative_residual, x, r, ws);
      break;
  }
  detail::scatter(op, x, field);
  s.status = run.status;
  s.message = run.message;
  s.iterations = run.iterations;
  const double unit = op.a.entries();
  s.work_units = (run.entries + warm_entries) / unit;
  s.setup_work_units = run.setup_entries / unit;
  s.check_work_units = run.check_entries / unit;
  s.voxel_updates = static_cast<std::uint64_t>(std::llround(s.work_units * op.a.n));
  // The true residual of the returned field: the solver's own last check when it computed
  // one from exactly this x (b - A x, not a recursive estimate), else computed here.
  s.relative_residual = std::isfinite(run.final_rel)
                            ? run.final_rel
                            : detail::residual(op.a, op.b(), x, r, parallel) / op.b_norm;
  if (params.type == SolverType::kGaussSeidel) {
    s.max_relative_change = run.last_change;  // the paper's stop statistic, Eq. (10)
  } else {
    // The change one Gauss-Seidel sweep would make to the returned field: Eq. (10) measured
    // the same way for every solver (an over-relaxed or a multigrid step is not comparable).
    auto probe = ws.probe.view(op.a.n);
    probe = x;
    s.max_relative_change = detail::gauss_seidel_sweep(op.a, op.b(), probe);
  }
  s.levels = run.levels;
  s.omega = run.omega;
  s.setup_time_s = operator_time + run.setup_time_s;
  s.time_s = seconds_since(t0);
  if (s.message.empty()) {
    s.message = std::string(to_string(params.type)) + ": " + to_string(s.status) + " after " +
                std::to_string(s.iterations) + " iterations";
  }
  return s;
}

}  // namespace

SolveSummary solve_dirichlet(HarmonicField& field, const SolverParams& params,
                             const HarmonicField* warm_start, SolverWorkspace* workspace) {
  return solve_dirichlet_impl(field, params, warm_start, workspace, false);
}

SolveSummary solve_harmonic(const map::DenseGrid& grid, const map::CellIndex& sensor,
                            const SolverParams& params, HarmonicField& out,
                            const HarmonicField* warm_start, SolverWorkspace* workspace) {
  params.validate();
  const auto t0 = Clock::now();
  HarmonicField warm_copy;
  if (warm_start == &out) {  // the caller's previous field doubles as the output
    warm_copy = out;
    warm_start = &warm_copy;
  }
  std::optional<SolverWorkspace> local;
  if (!workspace) workspace = &local.emplace();
  ProblemStats stats;
  // Into out's own arrays (a caller that keeps its field keeps their pages).
  build_exploration_problem(grid, sensor, out, &stats,
                            detail::WorkspaceAccess::data(*workspace).queue);
  const double problem_time = seconds_since(t0);
  SolveSummary s;
  if (stats.sensor_on_frontier || stats.frontier_cells == 0) {
    s.solver = params.type;
    s.stop_rule = params.effective_stop_rule();
    s.neumann = params.neumann;
    s.domain_cells = stats.domain_cells;
    s.frontier_cells = stats.frontier_cells;
    s.interior_cells = out.count(CellRole::kInterior);
    s.relative_residual = 0.0;
    s.max_relative_change = 0.0;
    if (stats.sensor_on_frontier) {
      s.status = SolveStatus::kSensorOnFrontier;
      s.message = "field: the sensor cell " + cell_string(sensor) +
                  " is a frontier: it borders unknown space";
    } else {
      // Only Neumann walls and the source: the harmonic field is the constant 1.
      for (std::size_t i = 0; i < out.size(); ++i) {
        if (in_domain(out.role(i))) out.set_phi(i, 1.0);
      }
      s.status = SolveStatus::kNoFrontier;
      s.message = "field: no frontier is reachable from the sensor cell " + cell_string(sensor);
    }
  } else {
    s = solve_dirichlet_impl(out, params, warm_start, workspace, true);
  }
  s.cut_off_free_cells = stats.cut_off_free_cells;
  s.setup_time_s += problem_time;
  s.time_s = seconds_since(t0);
  return s;
}

namespace detail {

std::size_t WorkspaceData::reserved_bytes() const {
  std::size_t bytes = 0;
  const auto add = [&bytes](const auto& v) { bytes += v.capacity() * sizeof(v[0]); };
  add(index);
  bytes += op.a.reserved_bytes();
  add(op.dirichlet);
  add(op.rhs);
  add(op.cell);
  add(op.coord);
  add(op.red);
  add(op.black);
  add(queue);
  add(seen);
  add(stack);
  bytes += mg.reserved_bytes() + x.bytes() + r.bytes() + previous.bytes() + probe.bytes() +
           w.bytes() + before.bytes() + cg_p.bytes() + cg_z.bytes();
  for (const Buffer& b : krylov_v) bytes += b.bytes();
  for (const Buffer& b : krylov_z) bytes += b.bytes();
  return bytes;
}

}  // namespace detail

SolverWorkspace::SolverWorkspace() : data_(std::make_unique<detail::WorkspaceData>()) {}
SolverWorkspace::~SolverWorkspace() = default;
SolverWorkspace::SolverWorkspace(SolverWorkspace&&) noexcept = default;
SolverWorkspace& SolverWorkspace::operator=(SolverWorkspace&&) noexcept = default;

std::size_t SolverWorkspace::reserved_bytes() const { return data_ ? data_->reserved_bytes() : 0; }

void SolverWorkspace::release() { data_ = std::make_unique<detail::WorkspaceData>(); }

}  // namespace harmex::field
