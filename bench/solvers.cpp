// Solver benchmark (issue 3): time and work units of every solver to the same accuracy
// (relative residual 1e-6) on the paper's 51^3 room and on the real map geb079 at coarsening
// 1, side by side in one run, each as a ratio to the paper's Gauss-Seidel; and what the
// paper's own stop rule (Eq. (10), 1e-4) leaves behind. Multigrid runs twice: with fresh
// allocations (as plan_harmonic_path solves today) and with a field::SolverWorkspace reused
// from a solve of another problem (memory reused, never a solution: still a cold solve).
// Every time includes the problem and operator construction. A plain table: `make bench`.
//
//   build/bench/harmex_bench_solvers [--quick]
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "../tests/field/worlds.hpp"
#include "harmex/field/solve.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/plan/harmonic_plan.hpp"

namespace {

using namespace harmex;

struct Row {
  std::string name;
  field::SolveSummary s;
  plan::Streamline line;
};

struct Case {
  std::string name;
  map::DenseGrid grid;
  Eigen::Vector3d sensor;
  Eigen::Vector3d moved_sensor;           // the next replan's sensor, about 1 m away
  std::optional<map::DenseGrid> smaller;  // the map before it grew (warm start across grids)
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

void print_table(const Case& c, const std::vector<Row>& rows, const Row& baseline) {
  std::printf("\n== %s: grid %d x %d x %d (%zu cells), %zu unknowns, %zu frontier cells\n",
              c.name.c_str(), c.grid.nx(), c.grid.ny(), c.grid.nz(), c.grid.size(),
              baseline.s.interior_cells, baseline.s.frontier_cells);
  std::printf("%-34s %7s %9s %7s %9s %9s %8s %8s %9s %9s %9s %4s\n", "solver", "iters", "work",
              "setup", "time_s", "setup_s", "x time", "x work", "init_res", "rel_res", "max_chg",
              "thr");
  for (const Row& r : rows) {
    std::printf("%-34s %7d %9.1f %7.1f %9.4f %9.4f %8.1f %8.1f %9.2e %9.2e %9.2e %4d\n",
                r.name.c_str(), r.s.iterations, r.s.work_units, r.s.setup_work_units, r.s.time_s,
                r.s.setup_time_s, baseline.s.time_s / r.s.time_s,
                baseline.s.work_units / r.s.work_units, r.s.initial_relative_residual,
                r.s.relative_residual, r.s.max_relative_change, r.s.threads);
  }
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

void bench_case(const Case& c, bool quick) {
  const int reps = quick ? 1 : 5;
  std::vector<Row> rows;
  field::SolverParams paper;
  paper.type = field::SolverType::kGaussSeidel;  // kAuto: Eq. (10) with epsilon_t = 1e-4
  field::HarmonicField paper_field;
  rows.push_back(
      run("gauss-seidel, paper Eq.10 1e-4", c.grid, c.sensor, paper, 1, nullptr, &paper_field));
  rows.push_back(run("gauss-seidel, residual 1e-6", c.grid, c.sensor,
                     params(field::SolverType::kGaussSeidel), 1));
  const Row baseline = rows.back();
  // Default threads (0: automatic, serial below SolverParams::parallel_min_unknowns, so one
  // thread on both grids here), and two threads forced (the machine's cores).
  rows.push_back(
      run("sor (red-black, auto omega)", c.grid, c.sensor, params(field::SolverType::kSor), reps));
  field::SolverParams sor2 = params(field::SolverType::kSor);
  sor2.threads = 2;
  rows.push_back(run("sor, 2 threads", c.grid, c.sensor, sor2, reps));
  // Multigrid without a workspace (every array freshly allocated, as plan_harmonic_path
  // does today) and with one reused from a solve of the other sensor's problem.
  field::SolverWorkspace ws;
  field::HarmonicField mg_field;
  const field::SolverParams mg = params(field::SolverType::kMultigrid);
  rows.push_back(run("multigrid cycles (default)", c.grid, c.sensor, mg, reps, nullptr, &mg_field));
  rows.push_back(
      run_reused("  ... reused workspace", c.grid, c.sensor, c.moved_sensor, mg, reps, ws));
  field::SolverParams two = mg;
  two.threads = 2;
  rows.push_back(run("multigrid cycles, 2 threads", c.grid, c.sensor, two, reps));
  field::SolverParams gm = mg;
  gm.multigrid.krylov = field::Krylov::kGmres;
  rows.push_back(run("multigrid + GMRES", c.grid, c.sensor, gm, reps));
  rows.push_back(
      run_reused("  ... reused workspace", c.grid, c.sensor, c.moved_sensor, gm, reps, ws));
  // The finite-volume wall (SolverParams::neumann face, another discrete problem): V-cycles,
  // and CG with the symmetric cycle (the face form's matrix is symmetric).
  field::SolverParams face = mg;
  face.neumann = field::NeumannForm::kFace;
  rows.push_back(run("multigrid cycles, face walls", c.grid, c.sensor, face, reps));
  field::SolverParams face_cg = face;
  face_cg.multigrid.krylov = field::Krylov::kCg;
  rows.push_back(run("multigrid + CG, face walls", c.grid, c.sensor, face_cg, reps));
  // Warm starts the explorer sees: the same map re-solved tighter (from the paper-rule field),
  // the sensor moved about 1 m (replan after a move), and the map grown (other dims/origin).
  rows.push_back(run("multigrid warm: from paper field", c.grid, c.sensor, mg, reps, &paper_field));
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
  print_table(c, rows, baseline);

  // What the paper's stop rule leaves behind, against a tightly converged field.
  const Row ref =
      run("reference 1e-10", c.grid, c.sensor, params(field::SolverType::kMultigrid, 1e-10), 1);
  const Row& pr = rows.front();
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

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::printf(
      "harmex solver benchmark: every solver to relative residual 1e-6 (x time, x work:"
      " ratio to gauss-seidel at 1e-6 in the same run)\n");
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
  map::GridParams gp;
  gp.coarsen_levels = 1;
  Case geb{
      "geb079.bt at coarsening 1 (real laser map)", map::extract_grid(m, gp), {}, {}, std::nullopt};
  geb.sensor = geb.grid.center(*testing::free_cell_near(geb.grid, {10.0, 0.0, 1.0}));
  geb.moved_sensor = geb.grid.center(*testing::free_cell_near(geb.grid, {11.0, 0.0, 1.0}));
  // The map before it grew: the part west of x = 20 m.
  map::GridParams small = gp;
  small.bounds = Eigen::AlignedBox3d(
      geb.grid.box().min(),
      Eigen::Vector3d(20.0, geb.grid.box().max().y(), geb.grid.box().max().z()));
  geb.smaller = map::extract_grid(m, small);
  bench_case(geb, quick);
  return 0;
}
