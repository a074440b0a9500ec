// The solve's contract: statuses instead of crashes, errors for bad input, the paper's stop
// rule, warm starts across grids, and multigrid's robustness on thin walls, scattered
// Dirichlet cells and 2D grids.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "field/multigrid.hpp"
#include "field/operator.hpp"
#include "field/worlds.hpp"
#include "harmex/core/error.hpp"
#include "harmex/field/solve.hpp"
#include "test_data.hpp"

namespace harmex::field {
namespace {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

DenseGrid room_with_frontier() {
  DenseGrid g({12, 10, 6}, Eigen::Vector3d(1.0, 2.0, 0.0), 0.25, CellState::kFree);
  testing::fill_box(g, {11, 3, 1}, {11, 6, 4}, CellState::kUnknown);
  return g;
}

TEST(Solve, SensorOnAFrontierIsAStatusNotACrash) {
  DenseGrid g = room_with_frontier();
  HarmonicField f;
  const SolveSummary s = solve_harmonic(g, CellIndex(10, 4, 2), SolverParams{}, f);
  EXPECT_EQ(s.status, SolveStatus::kSensorOnFrontier);
  EXPECT_FALSE(s.message.empty());
}

TEST(Solve, NoReachableFrontierIsAStatusAndTheFieldIsConstant) {
  DenseGrid g({8, 8, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  testing::fill_box(g, {4, 0, 0}, {4, 7, 0}, CellState::kOccupied);
  g.set(CellIndex(7, 7, 0), CellState::kUnknown);  // a frontier, but in the other room
  HarmonicField f;
  const SolveSummary s = solve_harmonic(g, CellIndex(1, 1, 0), SolverParams{}, f);
  EXPECT_EQ(s.status, SolveStatus::kNoFrontier);
  EXPECT_DOUBLE_EQ(f.phi(CellIndex(3, 3, 0)), 1.0);
  EXPECT_GT(s.cut_off_free_cells, 0u);
}

TEST(Solve, BadSensorCellsAndParamsThrow) {
  DenseGrid g = room_with_frontier();
  g.set(CellIndex(2, 2, 2), CellState::kOccupied);
  g.set(CellIndex(3, 3, 3), CellState::kUnknown);
  HarmonicField f;
  EXPECT_THROW(solve_harmonic(g, CellIndex(2, 2, 2), SolverParams{}, f), InvalidArgument);
  EXPECT_THROW(solve_harmonic(g, CellIndex(3, 3, 3), SolverParams{}, f), InvalidArgument);
  EXPECT_THROW(solve_harmonic(g, CellIndex(-1, 0, 0), SolverParams{}, f), InvalidArgument);
  SolverParams p;
  p.tolerance = 0.0;
  EXPECT_THROW(p.validate(), InvalidArgument);
  p = SolverParams{};
  p.sor_omega = 2.0;
  EXPECT_THROW(p.validate(), InvalidArgument);
  p = SolverParams{};
  p.stop_rule = StopRule::kMaxRelativeChange;  // Eq. (10) is for the stationary solvers
  EXPECT_THROW(p.validate(), InvalidArgument);
  p.type = SolverType::kGaussSeidel;
  EXPECT_NO_THROW(p.validate());
  EXPECT_THROW(parse_solver_type("jacobi"), InvalidArgument);
  EXPECT_EQ(parse_solver_type("sor"), SolverType::kSor);
}

TEST(Solve, GaussSeidelStopsOnThePapersRelativeChange) {
  DenseGrid g = room_with_frontier();
  SolverParams p;
  p.type = SolverType::kGaussSeidel;  // stop_rule kAuto: Eq. (10), epsilon_t = 1e-4
  HarmonicField f;
  const SolveSummary s = solve_harmonic(g, CellIndex(2, 5, 2), p, f);
  ASSERT_TRUE(s.converged());
  EXPECT_EQ(s.stop_rule, StopRule::kMaxRelativeChange);
  EXPECT_LT(s.max_relative_change, 1e-4);
  EXPECT_DOUBLE_EQ(s.work_units, s.iterations);  // one sweep = one unit, nothing else
  ASSERT_GT(s.iterations, 2);
  // One more sweep would change it by more than 1e-4 before the last: the rule was met at
  // the first chance (checked by re-running one iteration short).
  SolverParams shorter = p;
  shorter.max_iterations = s.iterations - 1;
  const SolveSummary s2 = solve_harmonic(g, CellIndex(2, 5, 2), shorter, f);
  EXPECT_EQ(s2.status, SolveStatus::kMaxIterations);
  EXPECT_GE(s2.max_relative_change, 1e-4);
}

TEST(Solve, WarmStartFromTheSameFieldNeedsNoIteration) {
  DenseGrid g = room_with_frontier();
  HarmonicField f;
  SolverParams p;
  ASSERT_TRUE(solve_harmonic(g, CellIndex(2, 5, 2), p, f).converged());
  HarmonicField again;
  const SolveSummary s = solve_harmonic(g, CellIndex(2, 5, 2), p, again, &f);
  EXPECT_TRUE(s.converged());
  EXPECT_EQ(s.iterations, 0);
  EXPECT_LE(s.initial_relative_residual, 1e-6);
  // Only the residual check is paid: no multigrid hierarchy is built for a field that
  // already meets the target.
  EXPECT_DOUBLE_EQ(s.setup_work_units, 0.0);
  EXPECT_LE(s.work_units, 1.0 + 1e-12);
  EXPECT_EQ(s.relative_residual, s.initial_relative_residual);
}

TEST(Solve, ReportedResidualIsTheTrueResidualOfTheReturnedField) {
  // The solvers hand back the residual of their last check instead of recomputing it: it
  // must be b - A phi of exactly the field returned, for every solver and stop rule.
  const DenseGrid g = testing::random_world(5, {20, 18, 12});
  const auto sensor = testing::random_free_cell(g, 1);
  ASSERT_TRUE(sensor);
  for (const SolverType t : {SolverType::kGaussSeidel, SolverType::kSor, SolverType::kMultigrid}) {
    for (const StopRule rule : {StopRule::kAuto, StopRule::kRelativeResidual}) {
      SolverParams p;
      p.type = t;
      p.stop_rule = rule;
      p.max_iterations = t == SolverType::kMultigrid ? 3 : 40;  // also the unconverged case
      HarmonicField f;
      const SolveSummary s = solve_harmonic(g, *sensor, p, f);
      if (s.status == SolveStatus::kSensorOnFrontier || s.status == SolveStatus::kNoFrontier) {
        GTEST_SKIP() << "the random world has nothing to solve";
      }
      const detail::DomainOperator op = detail::build_operator(f);
      Eigen::VectorXd r(op.a.n);
      const double rel = detail::residual(op.a, op.b(), detail::gather(op, f), r) / op.b_norm;
      EXPECT_NEAR(s.relative_residual, rel, 1e-12 * std::max(1.0, rel)) << to_string(t);
    }
  }
}

TEST(Solve, SmallSystemsRunOnOneThreadUnlessTold) {
  const DenseGrid g = room_with_frontier();
  SolverParams p;  // threads 0: automatic
  HarmonicField f;
  EXPECT_EQ(solve_harmonic(g, CellIndex(2, 5, 2), p, f).threads, 1);
  p.parallel_min_unknowns = 0;  // always OpenMP's default
  EXPECT_EQ(solve_harmonic(g, CellIndex(2, 5, 2), p, f).threads, omp_get_max_threads());
  p.threads = 2;
  EXPECT_EQ(solve_harmonic(g, CellIndex(2, 5, 2), p, f).threads, 2);
  p.type = SolverType::kGaussSeidel;  // the paper's baseline stays serial
  EXPECT_EQ(solve_harmonic(g, CellIndex(2, 5, 2), p, f).threads, 1);
  p.parallel_min_unknowns = -1;
  EXPECT_THROW(p.validate(), InvalidArgument);
}

TEST(Solve, WarmStartMapsByWorldPositionAfterTheMapGrew) {
  // The map grows by 4 cells toward -x (the origin moves) and the frontier moves with it.
  DenseGrid small({16, 12, 8}, Eigen::Vector3d(0.0, 0.0, 0.0), 0.2, CellState::kFree);
  testing::fill_box(small, {0, 0, 0}, {0, 11, 7}, CellState::kUnknown);
  DenseGrid big({20, 12, 8}, Eigen::Vector3d(-0.8, 0.0, 0.0), 0.2, CellState::kFree);
  testing::fill_box(big, {0, 0, 0}, {0, 11, 7}, CellState::kUnknown);
  const Eigen::Vector3d sensor(2.5, 1.1, 0.7);
  SolverParams p;
  p.tolerance = 1e-9;
  HarmonicField before, cold, warm;
  ASSERT_TRUE(solve_harmonic(small, *small.cell_of(sensor), p, before).converged());
  const SolveSummary sc = solve_harmonic(big, *big.cell_of(sensor), p, cold);
  const SolveSummary sw = solve_harmonic(big, *big.cell_of(sensor), p, warm, &before);
  ASSERT_TRUE(sc.converged());
  ASSERT_TRUE(sw.converged());
  EXPECT_LT(sw.initial_relative_residual, sc.initial_relative_residual);
  for (std::size_t i = 0; i < cold.size(); ++i) EXPECT_NEAR(cold.phi(i), warm.phi(i), 1e-7);
  // A cell new to the domain started between its neighbours' values, not at 0 or 1 blindly.
  EXPECT_TRUE(warm.same_geometry(big));
}

// Multigrid on awkward domains: it converges to a tight tolerance within a bounded number of
// iterations as a GMRES preconditioner, and as V-cycles that hand over to GMRES when a cycle
// stops contracting (the comb's chain of pinhole doorways is such a case: its coarse links
// through a 1-cell doorway miss the doorway's spreading resistance, see multigrid.hpp).
void expect_multigrid_robust(const DenseGrid& g, const CellIndex& sensor, int max_iterations) {
  for (Krylov k : {Krylov::kGmres, Krylov::kNone}) {
    SolverParams p;
    p.tolerance = 1e-8;
    p.multigrid.krylov = k;
    p.max_iterations = 4 * max_iterations;
    HarmonicField f;
    const SolveSummary s = solve_harmonic(g, sensor, p, f);
    ASSERT_TRUE(s.converged()) << s.message;
    EXPECT_LE(s.iterations, k == Krylov::kGmres ? max_iterations : 4 * max_iterations);
    EXPECT_GT(s.levels, 1);
  }
}

TEST(Multigrid, RobustOnOneCellWallsAndDoorways) {
  // Comb of 1-cell walls with 1-cell doorways at alternating ends, 3D and 2D.
  for (const int nz : {1, 6}) {
    DenseGrid g({41, 30, nz}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
    for (int x = 4; x < 40; x += 4) {
      testing::fill_box(g, {x, 0, 0}, {x, 29, nz - 1}, CellState::kOccupied);
      const int y = (x / 4) % 2 ? 28 : 1;
      testing::fill_box(g, {x, y, 0}, {x, y, 0}, CellState::kFree);
    }
    testing::fill_box(g, {40, 0, 0}, {40, 29, nz - 1}, CellState::kUnknown);
    expect_multigrid_robust(g, CellIndex(1, 15, 0), 25);
  }
}

TEST(Multigrid, RobustOnScatteredDirichletCells) {
  for (const int nz : {1, 20}) {
    DenseGrid g({40, 36, nz}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
    std::mt19937_64 rng(7);
    std::bernoulli_distribution speck(0.03);
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (speck(rng)) g.set(i, CellState::kUnknown);
    }
    g.set(CellIndex(20, 18, nz / 2), CellState::kFree);
    for (int k = 0; k < (nz == 1 ? 4 : 6); ++k) {
      g.set(CellIndex(20, 18, nz / 2) + map::kFaceNeighbours[k], CellState::kFree);
    }
    expect_multigrid_robust(g, CellIndex(20, 18, nz / 2), 25);
  }
}

TEST(Multigrid, PiecesNeverSpanAWall) {
  // Every coarse piece is connected through its own links and fits a 2x2x2 box.
  DenseGrid g = testing::random_world(42, {24, 22, 16});
  const auto s = testing::random_free_cell(g, 3);
  ASSERT_TRUE(s);
  const HarmonicField problem = make_exploration_problem(g, *s);
  const detail::DomainOperator op = detail::build_operator(problem);
  double setup = 0.0;
  const detail::Multigrid mg(op, MultigridParams{}, setup);
  ASSERT_GT(mg.levels(), 1);
  const std::vector<int>& piece = mg.pieces(0);
  const int nc = mg.level_a(1).n;
  std::vector<std::vector<int>> members(nc);
  for (int i = 0; i < op.a.n; ++i) members[piece[i]].push_back(i);
  for (const auto& m : members) {
    ASSERT_FALSE(m.empty());
    Eigen::Vector3i lo = op.coord[m[0]], hi = op.coord[m[0]];
    for (int i : m) {
      lo = lo.cwiseMin(op.coord[i]);
      hi = hi.cwiseMax(op.coord[i]);
    }
    EXPECT_LE((hi - lo).maxCoeff(), 1);
    // Connected through links inside the piece.
    std::vector<int> seen{m[0]}, stack{m[0]};
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      for (int k = op.a.ptr[i]; k < op.a.ptr[i + 1]; ++k) {
        const int j = op.a.col[k];
        if (piece[j] == piece[i] && std::find(seen.begin(), seen.end(), j) == seen.end()) {
          seen.push_back(j);
          stack.push_back(j);
        }
      }
    }
    EXPECT_EQ(seen.size(), m.size());
  }
}

// The hierarchy's invariants on a random world: every unknown of a level belongs to one
// coarse unknown of the next, in its 2x2x2 block; coarse rows sum to zero exactly where no
// finest cell below them touches a Dirichlet cell (Neumann walls keep constants in the null
// space) and to more than zero where one does; prolongation rows away from Dirichlet cells
// sum to 1 (a constant correction is interpolated exactly).
TEST(Multigrid, HierarchyMapsEveryUnknownAndKeepsConstantsInTheNullSpace) {
  DenseGrid g = testing::random_world(11, {30, 26, 18});
  const auto s = testing::random_free_cell(g, 5);
  ASSERT_TRUE(s);
  const HarmonicField problem = make_exploration_problem(g, *s);
  const detail::DomainOperator op = detail::build_operator(problem);
  ASSERT_GT(op.a.n, 2000);
  double setup = 0.0;
  MultigridParams mp;
  mp.coarsest_max_cells = 8;  // several levels
  const detail::Multigrid mg(op, mp, setup);
  ASSERT_GE(mg.levels(), 3);
  EXPECT_GT(setup, 0.0);
  std::vector<char> touches(op.a.n, 0);  // some finest cell below touches a Dirichlet cell
  for (const detail::DirichletLink& l : op.dirichlet) touches[l.row] = 1;
  for (int l = 0; l + 1 < mg.levels(); ++l) {
    const std::vector<int>& piece = mg.pieces(l);
    const detail::Csr& fine = mg.level_a(l);
    const detail::Csr& coarse = mg.level_a(l + 1);
    ASSERT_EQ(static_cast<int>(piece.size()), fine.n);
    EXPECT_LT(coarse.n, fine.n);
    std::vector<int> members(coarse.n, 0);
    std::vector<char> coarse_touches(coarse.n, 0);
    for (int i = 0; i < fine.n; ++i) {
      ASSERT_GE(piece[i], 0);
      ASSERT_LT(piece[i], coarse.n);
      ++members[piece[i]];
      EXPECT_EQ(mg.coords(l + 1)[piece[i]], Eigen::Vector3i(mg.coords(l)[i].array() / 2));
      coarse_touches[piece[i]] |= touches[i];
    }
    for (int m : members) EXPECT_GT(m, 0);
    for (int J = 0; J < coarse.n; ++J) {
      double row = coarse.diag[J];
      for (int k = coarse.ptr[J]; k < coarse.ptr[J + 1]; ++k) row -= coarse.w[k];
      if (coarse_touches[J]) {
        EXPECT_GT(row, 1e-9 * coarse.diag[J]) << "level " << l + 1 << " row " << J;
      } else {
        EXPECT_NEAR(row, 0.0, 1e-12 * coarse.diag[J]) << "level " << l + 1 << " row " << J;
      }
    }
    std::vector<int> ptr, col;
    std::vector<double> w;
    mg.prolongation(l, ptr, col, w);
    ASSERT_EQ(static_cast<int>(ptr.size()), fine.n + 1);
    for (int i = 0; i < fine.n; ++i) {
      double sum = 0.0;
      for (int k = ptr[i]; k < ptr[i + 1]; ++k) {
        EXPECT_GT(w[k], 0.0);
        sum += w[k];
      }
      if (!touches[i]) {
        EXPECT_NEAR(sum, 1.0, 1e-12) << "level " << l << " row " << i;
      } else {
        EXPECT_LE(sum, 1.0 + 1e-12);
      }
    }
    touches = coarse_touches;
  }
}

// A deterministic budget on the paper's room (19,108 unknowns): open space coarsens about
// 6:1 per level, and the default solve ((1,2) W-cycles alone) meets 1e-6 within a bound
// on cycles and work units, setup included; GMRES within its own. (The old pairwise
// hierarchy needed 9 iterations and 95 units, 18 of them setup, here.)
TEST(Multigrid, PaperRoomMeetsTheTargetWithinAFixedBudget) {
  const DenseGrid g = testing::paper_room();
  HarmonicField f;
  SolverParams p;  // the default: V-cycles, GMRES only if a cycle stops contracting
  const SolveSummary v = solve_harmonic(g, testing::paper_room_sensor(), p, f);
  ASSERT_TRUE(v.converged()) << v.message;
  EXPECT_EQ(v.interior_cells, 19108u);
  EXPECT_LE(v.iterations, 6);
  EXPECT_LE(v.work_units, 40.0);
  EXPECT_GT(v.setup_work_units, 1.0);
  EXPECT_LE(v.setup_work_units, 8.0);
  EXPECT_GE(v.levels, 4);
  EXPECT_EQ(v.message.find("GMRES"), std::string::npos) << v.message;  // no hand-over here
  p.multigrid.krylov = Krylov::kGmres;
  const SolveSummary s = solve_harmonic(g, testing::paper_room_sensor(), p, f);
  ASSERT_TRUE(s.converged()) << s.message;
  EXPECT_LE(s.iterations, 8);
  EXPECT_LE(s.work_units, 70.0);
  const HarmonicField problem = make_exploration_problem(g, testing::paper_room_sensor());
  const detail::DomainOperator op = detail::build_operator(problem);
  double setup = 0.0;
  const detail::Multigrid mg(op, MultigridParams{}, setup);
  EXPECT_LE(mg.level_a(1).n, op.a.n / 5);
}

// The cycle hands back the residual of its new iterate, half of it from the last
// half-sweep (the black rows) and half from a pass over the red rows: it must be b - A x
// itself, not an estimate, since the stop test and the reported residual are this value.
// Checked cycle by cycle on a random world and a 2D one, V- and W-cycles.
TEST(Multigrid, CycleReturnsTheTrueResidualOfItsIterate) {
  for (const Eigen::Vector3i& dims : {Eigen::Vector3i(30, 26, 18), Eigen::Vector3i(60, 50, 1)}) {
    const DenseGrid g = testing::random_world(21, dims);
    const auto s = testing::random_free_cell(g, 4);
    ASSERT_TRUE(s);
    const HarmonicField problem = make_exploration_problem(g, *s);
    const detail::DomainOperator op = detail::build_operator(problem);
    ASSERT_GT(op.a.n, 1000);
    for (const int gamma : {1, 2}) {
      MultigridParams mp;
      mp.cycle_index = gamma;
      mp.coarsest_max_cells = 8;  // several levels
      double entries = 0.0;
      const detail::Multigrid mg(op, mp, entries);
      ASSERT_GE(mg.levels(), 3);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(op.a.n);
      Eigen::VectorXd r = op.b();
      Eigen::VectorXd check(op.a.n);
      double before = r.norm();
      for (int cycle = 0; cycle < 6; ++cycle) {
        const double norm = mg.correct(op.b(), r, x, entries);
        const double truth = detail::residual(op.a, op.b(), x, check);
        EXPECT_NEAR(norm, truth, 1e-12 * op.b_norm) << "cycle " << cycle;
        EXPECT_LT((r - check).lpNorm<Eigen::Infinity>(), 1e-13 * op.b_norm);
        EXPECT_LT(norm, 0.5 * before) << "cycle " << cycle << " gamma " << gamma;
        before = norm;
      }
    }
  }
}

// W-cycles (the default) and V-cycles reach the same field as a tight reference, and on the
// paper's room a W-cycle contracts the residual at least 0.15 per cycle on average.
TEST(Multigrid, WAndVCyclesReachTheSameFieldAsATightReference) {
  const DenseGrid g = testing::paper_room();
  SolverParams ref_params;
  ref_params.tolerance = 1e-11;
  HarmonicField ref;
  ASSERT_TRUE(solve_harmonic(g, testing::paper_room_sensor(), ref_params, ref).converged());
  for (const int gamma : {1, 2}) {
    SolverParams p;
    p.multigrid.cycle_index = gamma;
    p.tolerance = 1e-8;
    HarmonicField f;
    const SolveSummary s = solve_harmonic(g, testing::paper_room_sensor(), p, f);
    ASSERT_TRUE(s.converged()) << s.message;
    EXPECT_EQ(s.message.find("GMRES"), std::string::npos) << s.message;
    double diff = 0.0;
    for (std::size_t i = 0; i < f.size(); ++i)
      diff = std::max(diff, std::abs(f.phi(i) - ref.phi(i)));
    EXPECT_LT(diff, 1e-6) << "gamma " << gamma;
    if (gamma == 2) {
      EXPECT_LE(std::pow(s.relative_residual, 1.0 / s.iterations), 0.15);
    }
  }
}

// A workspace only lends memory: one reused across grids of other sizes (bigger, then
// smaller, then a 2D one, so its arrays hold stale values of every kind), every solver, warm
// starts and both Krylov choices returns bit for bit what a fresh solve returns.
TEST(Workspace, ReuseAcrossGridsIsBitIdenticalToAFreshSolve) {
  struct Case {
    DenseGrid grid;
    std::optional<CellIndex> sensor;
  };
  std::vector<Case> cases;
  for (const auto& [seed, dims] :
       std::vector<std::pair<int, Eigen::Vector3i>>{{11, {16, 14, 10}},
                                                    {12, {30, 26, 14}},
                                                    {13, {12, 9, 7}},
                                                    {14, {40, 33, 1}},
                                                    {15, {22, 20, 12}}}) {
    DenseGrid g = testing::random_world(seed, dims);
    const auto sensor = testing::random_free_cell(g, seed);
    cases.push_back({std::move(g), sensor});
  }
  cases.push_back({testing::paper_room(), testing::paper_room_sensor()});
  SolverWorkspace ws;
  HarmonicField reused;    // also reused: solve_harmonic rebuilds it in place
  HarmonicField previous;  // the last case's field: a warm start from another grid
  int solved = 0;
  for (int round = 0; round < 2; ++round) {
    for (const Case& c : cases) {
      if (!c.sensor) continue;
      const bool big = c.grid.size() > 100000;  // the stationary solvers only on small grids
      for (const SolverType t :
           {SolverType::kMultigrid, SolverType::kGaussSeidel, SolverType::kSor}) {
        for (const Krylov k : {Krylov::kGmres, Krylov::kNone}) {
          if (t != SolverType::kMultigrid && (k == Krylov::kNone || big)) continue;
          SolverParams p;
          p.type = t;
          p.stop_rule = StopRule::kRelativeResidual;
          p.multigrid.krylov = k;
          HarmonicField fresh;
          const SolveSummary a = solve_harmonic(c.grid, *c.sensor, p, fresh);
          // The warm start: the previous case's field (another grid) in the second round.
          const HarmonicField* warm = round == 1 && !previous.empty() ? &previous : nullptr;
          HarmonicField fresh_warm;
          SolveSummary aw;
          if (warm) aw = solve_harmonic(c.grid, *c.sensor, p, fresh_warm, warm);
          const SolveSummary b = solve_harmonic(c.grid, *c.sensor, p, reused, nullptr, &ws);
          ASSERT_EQ(a.status, b.status);
          EXPECT_EQ(a.iterations, b.iterations);
          EXPECT_EQ(a.work_units, b.work_units);
          EXPECT_EQ(a.relative_residual, b.relative_residual);
          ASSERT_EQ(fresh.size(), reused.size());
          EXPECT_TRUE(fresh.values() == reused.values()) << to_string(t);
          EXPECT_TRUE(fresh.roles() == reused.roles());
          if (warm) {
            HarmonicField reused_warm;
            const SolveSummary bw = solve_harmonic(c.grid, *c.sensor, p, reused_warm, warm, &ws);
            EXPECT_EQ(aw.iterations, bw.iterations);
            EXPECT_TRUE(fresh_warm.values() == reused_warm.values());
          }
          if (a.converged()) ++solved;
        }
      }
      previous = reused;
    }
  }
  EXPECT_GE(solved, 20);
  EXPECT_GT(ws.reserved_bytes(), 0u);
  // Moved, the memory goes along; the moved-from workspace still solves (from fresh memory).
  const std::size_t held = ws.reserved_bytes();
  SolverWorkspace taken = std::move(ws);
  EXPECT_EQ(taken.reserved_bytes(), held);
  const Case& room = cases.back();
  HarmonicField a, b;
  const SolveSummary sa = solve_harmonic(room.grid, *room.sensor, SolverParams{}, a, nullptr, &ws);
  const SolveSummary sb =
      solve_harmonic(room.grid, *room.sensor, SolverParams{}, b, nullptr, &taken);
  EXPECT_EQ(sa.work_units, sb.work_units);
  EXPECT_TRUE(a.values() == b.values());
  taken.release();
  EXPECT_LT(taken.reserved_bytes(), 4096u);
}

// After the sensor moved, the old field is off by O(1) next to the old and the new source
// cell; multigrid relaxes those two neighbourhoods first, so the warm start beats the cold
// one. A warm field worse than zero (here the solution tripled, same sensor) is dropped: the
// solve starts from zero, reports 1 and costs what a cold one does.
TEST(Solve, MultigridWarmStartAfterAMoveBeatsColdAndABadOneFallsBackToZero) {
  const DenseGrid g = testing::paper_room();
  const CellIndex sensor = testing::paper_room_sensor();
  const auto moved = testing::free_cell_near(g, g.center(sensor) + Eigen::Vector3d(1.0, 0.0, 0.0));
  ASSERT_TRUE(moved);
  HarmonicField before;
  ASSERT_TRUE(solve_harmonic(g, sensor, SolverParams{}, before).converged());
  HarmonicField cold_field, warm_field;
  const SolveSummary cold = solve_harmonic(g, *moved, SolverParams{}, cold_field);
  const SolveSummary warm = solve_harmonic(g, *moved, SolverParams{}, warm_field, &before);
  ASSERT_TRUE(cold.converged());
  ASSERT_TRUE(warm.converged());
  EXPECT_LT(warm.initial_relative_residual, 0.2);
  EXPECT_LT(warm.work_units, cold.work_units);
  // The same solution either way (both to 1e-6).
  double diff = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    diff = std::max(diff, std::abs(warm_field.phi(i) - cold_field.phi(i)));
  }
  EXPECT_LT(diff, 1e-4);

  HarmonicField tripled = before;
  for (std::size_t i = 0; i < tripled.size(); ++i) tripled.set_phi(i, 3.0 * tripled.phi(i));
  HarmonicField again;
  const SolveSummary same_cold = solve_harmonic(g, sensor, SolverParams{}, cold_field);
  const SolveSummary bad = solve_harmonic(g, sensor, SolverParams{}, again, &tripled);
  ASSERT_TRUE(bad.converged());
  EXPECT_EQ(bad.initial_relative_residual, 1.0);
  EXPECT_EQ(bad.iterations, same_cold.iterations);
  EXPECT_DOUBLE_EQ(bad.work_units, same_cold.work_units);
  // Gauss-Seidel keeps a warm field whatever its residual: its smooth part saves sweeps.
  SolverParams gs;
  gs.type = SolverType::kGaussSeidel;
  gs.stop_rule = StopRule::kRelativeResidual;
  gs.tolerance = 1e-3;
  HarmonicField gs_field;
  EXPECT_GT(solve_harmonic(g, sensor, gs, gs_field, &tripled).initial_relative_residual, 1.0);
}

TEST(Solve, RealMapSolvesToTheResidualTarget) {
  const std::string path = harmex::testing::shared_data("octomap/geb079.bt");
  HARMEX_REQUIRE_FILE(path);
  const DenseGrid g = testing::real_map_grid(path, testing::sanitized() ? 2 : 1);
  const auto sensor = testing::free_cell_near(g, Eigen::Vector3d(10.0, 0.0, 1.0));
  ASSERT_TRUE(sensor);
  HarmonicField f;
  const SolveSummary s = solve_harmonic(g, *sensor, SolverParams{}, f);
  ASSERT_TRUE(s.converged()) << s.message;
  EXPECT_LE(s.relative_residual, 1e-6);
  EXPECT_GT(s.frontier_cells, 1000u);
  EXPECT_GT(s.interior_cells, testing::sanitized() ? 5000u : 50000u);
}

}  // namespace
}  // namespace harmex::field
