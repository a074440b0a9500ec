#include "harmex/field/solve.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <string>

#include "field/operator.hpp"
#include "field/solvers.hpp"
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
void apply_warm_start(const HarmonicField& warm, HarmonicField& field) {
  const std::size_t n = field.size();
  std::vector<std::uint8_t> state(n, 0);  // 0 no value, 1 queued, 2 valued
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < n; ++i) {
    const CellRole r = field.role(i);
    if (!in_domain(r)) continue;
    if (r == CellRole::kInterior) {
      const auto wc = warm.cell_of(field.center(field.unlinear(i)));
      if (!wc || !in_domain(warm.role(*wc)) || !std::isfinite(warm.phi(*wc))) continue;
      field.set_phi(i, warm.phi(*wc));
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
}

// Every unknown must reach a Dirichlet cell, or the system is a singular pure-Neumann one.
bool every_unknown_reaches_dirichlet(const detail::DomainOperator& op) {
  const detail::Csr& a = op.a;
  std::vector<std::uint8_t> seen(a.n, 0);
  std::vector<int> stack;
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

// Sets OpenMP's thread count for the scope of a solve.
class ThreadScope {
 public:
  explicit ThreadScope(int threads) : previous_(omp_get_max_threads()) {
    if (threads > 0) omp_set_num_threads(threads);
  }
  ~ThreadScope() { omp_set_num_threads(previous_); }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int previous_;
};

}  // namespace

HarmonicField make_exploration_problem(const map::DenseGrid& grid, const map::CellIndex& sensor,
                                       ProblemStats* stats) {
  if (!grid.contains(sensor)) {
    throw InvalidArgument("field: sensor cell " + cell_string(sensor) + " is outside the grid of " +
                          cell_string(grid.dims()) + " cells");
  }
  if (grid.state(sensor) != map::CellState::kFree) {
    throw InvalidArgument("field: sensor cell " + cell_string(sensor) + " is " +
                          map::to_string(grid.state(sensor)) + ", expected a free cell");
  }
  HarmonicField f(grid);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid.state(i) == map::CellState::kOccupied) f.set(grid.unlinear(i), CellRole::kWall);
  }
  // Flood over free cells from the sensor. A frontier cell joins the domain as a Dirichlet
  // phi = 0 cell but the flood does not pass it: beyond it the field is identically 0.
  f.set(sensor, CellRole::kSource, 1.0);
  std::deque<map::CellIndex> queue{sensor};
  const int nn = map::num_face_neighbours(grid);
  std::size_t domain = 1;
  std::size_t frontier = 0;
  while (!queue.empty()) {
    const map::CellIndex c = queue.front();
    queue.pop_front();
    for (int k = 0; k < nn; ++k) {
      const map::CellIndex m = c + map::kFaceNeighbours[k];
      if (!grid.contains(m) || grid.state(m) != map::CellState::kFree) continue;
      if (f.role(m) != CellRole::kUnknown) continue;
      ++domain;
      if (map::is_frontier(grid, m)) {
        f.set(m, CellRole::kFrontier, 0.0);
        ++frontier;
      } else {
        f.set(m, CellRole::kInterior, 0.0);
        queue.push_back(m);
      }
    }
  }
  if (stats) {
    stats->domain_cells = domain;
    stats->frontier_cells = frontier;
    stats->cut_off_free_cells = grid.count(map::CellState::kFree) - domain;
    stats->sensor_on_frontier = map::is_frontier(grid, sensor);
  }
  return f;
}

SolveSummary solve_dirichlet(HarmonicField& field, const SolverParams& params,
                             const HarmonicField* warm_start) {
  params.validate();
  const auto t0 = Clock::now();
  SolveSummary s;
  s.solver = params.type;
  s.stop_rule = params.effective_stop_rule();

  const detail::DomainOperator op = detail::build_operator(field);
  // Serial below parallel_min_unknowns (see solver_params.hpp). Eigen's dense and sparse LU
  // of multigrid's coarsest level read the same OpenMP setting.
  int threads = params.threads;
  if (threads == 0 && op.a.n < params.parallel_min_unknowns) threads = 1;
  if (params.type == SolverType::kGaussSeidel) threads = 1;
  ThreadScope thread_scope(threads);
  s.threads = omp_get_max_threads();
  if (!every_unknown_reaches_dirichlet(op)) {
    throw InvalidArgument(
        "field: some interior cells reach no Dirichlet cell (a pure Neumann region has no "
        "unique solution)");
  }
  s.interior_cells = static_cast<std::size_t>(op.a.n);
  s.frontier_cells = field.count(CellRole::kFrontier);
  s.domain_cells = s.interior_cells + s.frontier_cells + field.count(CellRole::kSource);
  if (warm_start && !warm_start->empty()) apply_warm_start(*warm_start, field);
  Eigen::VectorXd x = warm_start ? detail::gather(op, field) : Eigen::VectorXd::Zero(op.a.n);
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
  Eigen::VectorXd r;
  const bool parallel = params.type != SolverType::kGaussSeidel;
  // The solvers' first residual check: computed once here, counted as work by the solver.
  s.initial_relative_residual = detail::residual(op.a, op.b, x, r, parallel) / op.b_norm;

  detail::SolverRun run;
  switch (params.type) {
    case SolverType::kGaussSeidel:
      run = detail::run_gauss_seidel(op, params, s.initial_relative_residual, x);
      break;
    case SolverType::kSor:
      run = detail::run_sor(op, params, s.initial_relative_residual, x);
      break;
    case SolverType::kMultigrid:
      run = detail::run_multigrid(op, params, s.initial_relative_residual, r, x);
      break;
  }
  detail::scatter(op, x, field);
  s.status = run.status;
  s.message = run.message;
  s.iterations = run.iterations;
  const double unit = op.a.entries();
  s.work_units = run.entries / unit;
  s.setup_work_units = run.setup_entries / unit;
  s.check_work_units = run.check_entries / unit;
  s.voxel_updates = static_cast<std::uint64_t>(std::llround(s.work_units * op.a.n));
  // The true residual of the returned field: the solver's own last check when it computed
  // one from exactly this x (b - A x, not a recursive estimate), else computed here.
  s.relative_residual = std::isfinite(run.final_rel)
                            ? run.final_rel
                            : detail::residual(op.a, op.b, x, r, parallel) / op.b_norm;
  if (params.type == SolverType::kGaussSeidel) {
    s.max_relative_change = run.last_change;  // the paper's stop statistic, Eq. (10)
  } else {
    // The change one Gauss-Seidel sweep would make to the returned field: Eq. (10) measured
    // the same way for every solver (an over-relaxed or a multigrid step is not comparable).
    Eigen::VectorXd probe = x;
    s.max_relative_change = detail::gauss_seidel_sweep(op.a, op.b, probe);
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

SolveSummary solve_harmonic(const map::DenseGrid& grid, const map::CellIndex& sensor,
                            const SolverParams& params, HarmonicField& out,
                            const HarmonicField* warm_start) {
  params.validate();
  const auto t0 = Clock::now();
  HarmonicField warm_copy;
  if (warm_start == &out) {  // the caller's previous field doubles as the output
    warm_copy = out;
    warm_start = &warm_copy;
  }
  ProblemStats stats;
  out = make_exploration_problem(grid, sensor, &stats);
  const double problem_time = seconds_since(t0);
  SolveSummary s;
  if (stats.sensor_on_frontier || stats.frontier_cells == 0) {
    s.solver = params.type;
    s.stop_rule = params.effective_stop_rule();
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
    s = solve_dirichlet(out, params, warm_start);
  }
  s.cut_off_free_cells = stats.cut_off_free_cells;
  s.setup_time_s += problem_time;
  s.time_s = seconds_since(t0);
  return s;
}

}  // namespace harmex::field
