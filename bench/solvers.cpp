// Solver benchmark (issue 3): time and work units of every solver to the same accuracy
// (relative residual 1e-6) on the paper's 51^3 room and on the real map geb079 at coarsening
// 1, side by side in one run, each as a ratio to the paper's Gauss-Seidel; and what the
// paper's own stop rule (Eq. (10), 1e-4) leaves behind. Multigrid runs twice: with fresh
// allocations (as plan_harmonic_path solves today) and with a field::SolverWorkspace reused
// from a solve of another problem (memory reused, never a solution: still a cold solve).
// Every time includes the problem and operator construction. A plain table: `make bench`.
//
// Beside ours, hypre's BoomerAMG (issue 16, item 4; bench/hypre_boomeramg.hpp) on the very
// system ours solve, as a solver and as GMRES's preconditioner, timed the same way (problem,
// operator, its matrix assembly and setup included), its residual checked here with ours.
// One thread each for a fair comparison: hypre on one MPI rank (Debian builds it without
// OpenMP) and our multigrid rows pinned to threads = 1 (only the "2 threads" rows are not).
// A third case, geb079 at coarsening 0 (the real 0.08 m map, 8 times the unknowns); --quick
// skips its Gauss-Seidel rows (13-42 s a solve there) and takes ratios to our multigrid.
//
//   build/bench/harmex_bench_solvers [--quick]
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "../tests/field/worlds.hpp"
#include "field/operator.hpp"
#include "harmex/field/solve.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/plan/harmonic_plan.hpp"
#include "hypre_boomeramg.hpp"

namespace {

using namespace harmex;

// Who solved a row: the hypre comparison sets our cold, fresh-memory, one-thread solves
// against hypre's (which allocates everything per solve too and starts from zero).
enum class Entrant { kOther, kOurs, kHypre };

struct Row {
  std::string name;
  field::SolveSummary s;
  plan::Streamline line;
  Entrant entrant = Entrant::kOther;
};

struct Case {
  std::string name;
  map::DenseGrid grid;
  Eigen::Vector3d sensor;
  Eigen::Vector3d moved_sensor;           // the next replan's sensor, about 1 m away
  std::optional<map::DenseGrid> smaller;  // the map before it grew (warm start across grids)
  bool gauss_seidel = true;               // false: too slow here, its rows are skipped
};

field::SolverParams params(field::SolverType type, double tol = 1e-6) {
  field::SolverParams p;
  p.type = type;
  p.tolerance = tol;
  p.stop_rule = field::StopRule::kRelativeResidual;
  return p;
}

// Runs a plan; for fast solvers the best of `repeats` runs (the machine may be shared).
Row run(const std::string& name, const map::DenseGrid& g, const Eigen::Vector3d& sensor,
        const field::SolverParams& p, int repeats, const field::HarmonicField* warm = nullptr,
        field::HarmonicField* keep = nullptr) {
  Row best;
  for (int r = 0; r < repeats; ++r) {
    plan::HarmonicPlan pl = plan::plan_harmonic_path(g, sensor, p, {}, warm);
    if (r == 0 || pl.summary.time_s < best.s.time_s) {
      best = {name, pl.summary, pl.streamline};
      if (keep) *keep = pl.field;
    }
  }
  return best;
}

// A cold solve (zero start, hierarchy built from scratch) that reuses a workspace and output
// field: before each timed run the workspace solves another problem (the other sensor), so
// what it reuses is memory, never a solution. The best of `repeats`.
Row run_reused(const std::string& name, const map::DenseGrid& g, const Eigen::Vector3d& sensor,
               const Eigen::Vector3d& other, const field::SolverParams& p, int repeats,
               field::SolverWorkspace& ws, const field::HarmonicField* warm = nullptr) {
  Row best;
  field::HarmonicField out;
  for (int r = 0; r < repeats; ++r) {
    field::solve_harmonic(g, *g.cell_of(other), p, out, nullptr, &ws);
    const field::SolveSummary s = field::solve_harmonic(g, *g.cell_of(sensor), p, out, warm, &ws);
    if (r == 0 || s.time_s < best.s.time_s) best = {name, s, {}};
  }
  return best;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// hypre from scratch, timed as ours are (exploration problem and operator included), the
// best of `repeats`; then, untimed, the residual and the Eq. (10) probe computed with our
// kernels on the solution hypre returns.
Row run_hypre(const std::string& name, const Case& c, bench::HypreMethod method, int repeats) {
  bench::HypreParams hp;
  hp.method = method;
  Row best{name, {}, {}, Entrant::kHypre};
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    field::HarmonicField f = field::make_exploration_problem(c.grid, *c.grid.cell_of(c.sensor));
    const field::detail::DomainOperator op = field::detail::build_operator(f);
    const double operator_s = seconds_since(t0);
    const bench::HypreRun h = bench::solve_with_hypre(op, hp);
    field::detail::scatter(op, h.x, f);
    field::SolveSummary s;
    s.time_s = seconds_since(t0);
    if (r > 0 && s.time_s >= best.s.time_s) continue;
    s.setup_time_s = operator_s + h.setup_s;
    s.iterations = h.iterations;
    s.work_units = s.setup_work_units = std::numeric_limits<double>::quiet_NaN();
    s.initial_relative_residual = 1.0;
    Eigen::VectorXd res(op.a.n);
    s.relative_residual = field::detail::residual(op.a, op.b(), h.x, res, false) / op.b_norm;
    res = h.x;
    s.max_relative_change = field::detail::gauss_seidel_sweep(op.a, op.b(), res);
    s.status = s.relative_residual <= hp.tolerance ? field::SolveStatus::kConverged
                                                   : field::SolveStatus::kMaxIterations;
    s.interior_cells = static_cast<std::size_t>(op.a.n);
    s.frontier_cells = f.count(field::CellRole::kFrontier);
    s.threads = 1;
    best.s = s;
  }
  return best;
}

// The sentence the issue asks for: ours against hypre, each side's fastest converged cold
// solve from fresh memory on one thread.
void print_verdict(const std::vector<Row>& rows) {
  const Row* ours = nullptr;
  const Row* hypre = nullptr;
  for (const Row& r : rows) {
    if (r.entrant == Entrant::kOther || !r.s.converged()) continue;
    const Row*& best = r.entrant == Entrant::kOurs ? ours : hypre;
    if (!best || r.s.time_s < best->s.time_s) best = &r;
  }
  if (!ours || !hypre) {
    std::printf("ours against hypre: %s did not converge\n", ours ? "hypre" : "ours");
    return;
  }
  const bool ours_win = ours->s.time_s <= hypre->s.time_s;
  const Row& win = ours_win ? *ours : *hypre;
  const Row& lose = ours_win ? *hypre : *ours;
  std::printf(
      "ours against hypre (one thread, cold, to 1e-6): %s is faster, %.2fx: %s %.4f s (%d "
      "iterations) against %s %.4f s (%d iterations)\n",
      ours_win ? "ours" : "hypre", lose.s.time_s / win.s.time_s, win.name.c_str(), win.s.time_s,
      win.s.iterations, lose.name.c_str(), lose.s.time_s, lose.s.iterations);
}

// A number, or "-" where it is unknown (hypre reports no work units).
std::string number(const char* format, double v) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

void print_table(const Case& c, const std::vector<Row>& rows, const Row& baseline) {
  std::printf("\n== %s: grid %d x %d x %d (%zu cells), %zu unknowns, %zu frontier cells\n",
              c.name.c_str(), c.grid.nx(), c.grid.ny(), c.grid.nz(), c.grid.size(),
              baseline.s.interior_cells, baseline.s.frontier_cells);
  std::printf("%-34s %7s %9s %7s %9s %9s %8s %8s %9s %9s %9s %4s\n", "solver", "iters", "work",
              "setup", "time_s", "setup_s", "x time", "x work", "init_res", "rel_res", "max_chg",
              "thr");
  for (const Row& r : rows) {
    std::printf("%-34s %7d %9s %7s %9.4f %9.4f %8.1f %8s %9.2e %9.2e %9.2e %4d%s\n", r.name.c_str(),
                r.s.iterations, number("%.1f", r.s.work_units).c_str(),
                number("%.1f", r.s.setup_work_units).c_str(), r.s.time_s, r.s.setup_time_s,
                baseline.s.time_s / r.s.time_s,
                number("%.1f", baseline.s.work_units / r.s.work_units).c_str(),
                r.s.initial_relative_residual, r.s.relative_residual, r.s.max_relative_change,
                r.s.threads, r.s.converged() ? "" : "  (not converged)");
  }
  print_verdict(rows);
}

// Which frontier cluster a cell belongs to (-1: none).
int cluster_of(const map::DenseGrid& g, const map::CellIndex& c) {
  const auto clusters = map::frontier_clusters(g);
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    for (const auto& m : clusters[k]) {
      if (m == c) return static_cast<int>(k);
    }
  }
  return -1;
}

// The cold solves from zero: Gauss-Seidel (unless the case skips it), SOR, our multigrid
// with and without GMRES, hypre. Returns the rows; the paper-rule field goes to paper_field.
std::vector<Row> cold_rows(const Case& c, int reps, field::HarmonicField& paper_field,
                           field::SolverWorkspace& ws, field::HarmonicField& mg_field) {
  std::vector<Row> rows;
  if (c.gauss_seidel) {
    field::SolverParams paper;
    paper.type = field::SolverType::kGaussSeidel;  // kAuto: Eq. (10) with epsilon_t = 1e-4
    rows.push_back(
        run("gauss-seidel, paper Eq.10 1e-4", c.grid, c.sensor, paper, 1, nullptr, &paper_field));
    rows.push_back(run("gauss-seidel, residual 1e-6", c.grid, c.sensor,
                       params(field::SolverType::kGaussSeidel), 1));
  }
  // Automatic threads (serial below SolverParams::parallel_min_unknowns), and two forced.
  rows.push_back(
      run("sor (red-black, auto omega)", c.grid, c.sensor, params(field::SolverType::kSor), reps));
  field::SolverParams sor2 = params(field::SolverType::kSor);
  sor2.threads = 2;
  rows.push_back(run("sor, 2 threads", c.grid, c.sensor, sor2, reps));
  // Multigrid on one thread (hypre's count) without a workspace (every array freshly
  // allocated, as plan_harmonic_path does today) and with one reused from a solve of the
  // other sensor's problem.
  field::SolverParams mg = params(field::SolverType::kMultigrid);
  mg.threads = 1;
  rows.push_back(run("multigrid cycles (default)", c.grid, c.sensor, mg, reps, nullptr, &mg_field));
  rows.back().entrant = Entrant::kOurs;
  rows.push_back(
      run_reused("  ... reused workspace", c.grid, c.sensor, c.moved_sensor, mg, reps, ws));
  field::SolverParams two = mg;
  two.threads = 2;
  rows.push_back(run("multigrid cycles, 2 threads", c.grid, c.sensor, two, reps));
  field::SolverParams gm = mg;
  gm.multigrid.krylov = field::Krylov::kGmres;
  rows.push_back(run("multigrid + GMRES", c.grid, c.sensor, gm, reps));
  rows.back().entrant = Entrant::kOurs;
  rows.push_back(
      run_reused("  ... reused workspace", c.grid, c.sensor, c.moved_sensor, gm, reps, ws));
  rows.push_back(run_hypre("hypre BoomerAMG", c, bench::HypreMethod::kBoomerAmg, reps));
  rows.push_back(
      run_hypre("hypre BoomerAMG + GMRES", c, bench::HypreMethod::kBoomerAmgGmres, reps));
  // The finite-volume wall (SolverParams::neumann face, another discrete problem): V-cycles,
  // and CG with the symmetric cycle (the face form's matrix is symmetric).
  field::SolverParams face = mg;
  face.neumann = field::NeumannForm::kFace;
  rows.push_back(run("multigrid cycles, face walls", c.grid, c.sensor, face, reps));
  field::SolverParams face_cg = face;
  face_cg.multigrid.krylov = field::Krylov::kCg;
  rows.push_back(run("multigrid + CG, face walls", c.grid, c.sensor, face_cg, reps));
  return rows;
}

// Warm starts the explorer sees: the same map re-solved tighter (from the paper-rule field),
// the sensor moved about 1 m (replan after a move), and the map grown (other dims/origin).
void warm_rows(const Case& c, int reps, const field::HarmonicField& paper_field,
               field::SolverWorkspace& ws, const field::HarmonicField& mg_field,
               std::vector<Row>& rows) {
  field::SolverParams mg = params(field::SolverType::kMultigrid);
  mg.threads = 1;
  if (c.gauss_seidel) {
    rows.push_back(
        run("multigrid warm: from paper field", c.grid, c.sensor, mg, reps, &paper_field));
  }
  rows.push_back(
      run("multigrid warm: sensor moved 1 m", c.grid, c.moved_sensor, mg, reps, &mg_field));
  rows.push_back(run_reused("  ... reused workspace", c.grid, c.moved_sensor, c.sensor, mg, reps,
                            ws, &mg_field));
  rows.push_back(run("multigrid cold: sensor moved 1 m", c.grid, c.moved_sensor, mg, reps));
  if (c.smaller) {
    field::HarmonicField before;
    run("(before growth)", *c.smaller, c.sensor, mg, 1, nullptr, &before);
    rows.push_back(run("multigrid warm: map grew", c.grid, c.sensor, mg, reps, &before));
  }
}

// What the paper's stop rule leaves behind, against a tightly converged field.
void paper_rule_report(const Case& c, const Row& pr) {
  const Row ref =
      run("reference 1e-10", c.grid, c.sensor, params(field::SolverType::kMultigrid, 1e-10), 1);
  const bool same_cell = pr.line.target_cell == ref.line.target_cell;
  const int cp = cluster_of(c.grid, pr.line.target_cell);
  const int cr = cluster_of(c.grid, ref.line.target_cell);
  std::printf(
      "paper rule (Eq. 10 < 1e-4): %d sweeps, relative residual %.2e; its streamline ends at "
      "cell (%d %d %d), the converged one at (%d %d %d): %s cell, %s frontier cluster, ends "
      "%.3f m apart, lengths %.2f / %.2f m\n",
      pr.s.iterations, pr.s.relative_residual, pr.line.target_cell.x(), pr.line.target_cell.y(),
      pr.line.target_cell.z(), ref.line.target_cell.x(), ref.line.target_cell.y(),
      ref.line.target_cell.z(), same_cell ? "same" : "different",
      cp == cr && cp >= 0 ? "same" : "different",
      (pr.line.points.back() - ref.line.points.back()).norm(), pr.line.length_m, ref.line.length_m);
}

void bench_case(const Case& c, bool quick) {
  const int reps = quick ? 1 : 5;
  field::HarmonicField paper_field, mg_field;
  field::SolverWorkspace ws;
  std::vector<Row> rows = cold_rows(c, reps, paper_field, ws, mg_field);
  warm_rows(c, reps, paper_field, ws, mg_field, rows);
  // The ratios' baseline: Gauss-Seidel to 1e-6, or our multigrid where it is skipped.
  const Row baseline = c.gauss_seidel ? rows[1] : rows[2];
  print_table(c, rows, baseline);
  if (c.gauss_seidel) {
    paper_rule_report(c, rows.front());
  } else {
    std::printf(
        "(gauss-seidel skipped here with --quick: 13-42 s a solve at this size; x time "
        "and x work are ratios to multigrid cycles (default))\n");
  }
}

// geb079 at a coarsening, its sensor near (10, 0, 1) m and the moved one 1 m east; with
// growth also the map before it grew (west of x = 20 m) for the warm start across grids.
Case geb079_case(const map::OccupancyMap& m, int coarsen_levels, bool with_growth,
                 bool gauss_seidel) {
  map::GridParams gp;
  gp.coarsen_levels = coarsen_levels;
  Case geb{"geb079.bt at coarsening " + std::to_string(coarsen_levels) + " (real laser map, " +
               number("%.2f", m.resolution_m() * (1 << coarsen_levels)) + " m cells)",
           map::extract_grid(m, gp),
           {},
           {},
           std::nullopt};
  geb.sensor = geb.grid.center(*testing::free_cell_near(geb.grid, {10.0, 0.0, 1.0}));
  geb.moved_sensor = geb.grid.center(*testing::free_cell_near(geb.grid, {11.0, 0.0, 1.0}));
  if (with_growth) {
    map::GridParams small = gp;
    small.bounds = Eigen::AlignedBox3d(
        geb.grid.box().min(),
        Eigen::Vector3d(20.0, geb.grid.box().max().y(), geb.grid.box().max().z()));
    geb.smaller = map::extract_grid(m, small);
  }
  geb.gauss_seidel = gauss_seidel;
  return geb;
}

}  // namespace

int main(int argc, char** argv) {
  const bench::HypreSession hypre(&argc, &argv);
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::printf(
      "harmex solver benchmark: every solver to relative residual 1e-6 (x time, x work:"
      " ratio to gauss-seidel at 1e-6 in the same run); hypre %s and our multigrid on one "
      "thread\n",
      HYPRE_RELEASE_VERSION);
  {
    Case room{"paper room 51^3 (section VII-A), partially explored",
              testing::paper_room(),
              {},
              {},
              std::nullopt};
    room.sensor = room.grid.center(testing::paper_room_sensor());
    room.moved_sensor = room.grid.center(
        *testing::free_cell_near(room.grid, room.sensor + Eigen::Vector3d(1.0, 0.0, 0.0)));
    bench_case(room, quick);
  }
  const std::string path = std::string(HARMEX_SHARED_DATA_DIR) + "/octomap/geb079.bt";
  if (!std::filesystem::exists(path)) {
    std::printf("\n(geb079 skipped: %s not found)\n", path.c_str());
    return 0;
  }
  const map::OccupancyMap m = map::OccupancyMap::load(path);
  bench_case(geb079_case(m, 1, true, true), quick);
  // Gauss-Seidel takes 13-42 s a solve on the full map: --quick leaves it out there.
  bench_case(geb079_case(m, 0, false, !quick), quick);
  return 0;
}
