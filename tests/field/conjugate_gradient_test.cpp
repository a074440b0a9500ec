// Conjugate gradients with the symmetric multigrid cycle as preconditioner (the face form):
// the cycle is a symmetric positive definite operator on every hierarchy, CG reaches 1e-10
// on random worlds and the paper's room in far fewer iterations than the paper's
// Gauss-Seidel, and a workspace changes none of its results.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "field/multigrid.hpp"
#include "field/operator.hpp"
#include "field/worlds.hpp"
#include "harmex/field/solve.hpp"

namespace harmex::field {
namespace {

using map::CellIndex;
using map::DenseGrid;

struct World {
  DenseGrid grid;
  CellIndex sensor;
};

std::vector<World> random_worlds(int count) {
  std::vector<World> out;
  for (int seed = 0; static_cast<int>(out.size()) < count; ++seed) {
    const Eigen::Vector3i dims =
        seed % 3 == 0 ? Eigen::Vector3i(40, 34, 1) : Eigen::Vector3i(20, 18, 14);
    DenseGrid g = testing::random_world(3000 + seed, dims);
    const auto s = testing::random_free_cell(g, seed);
    if (!s) continue;
    ProblemStats st;
    make_exploration_problem(g, *s, &st);
    if (st.frontier_cells == 0 || st.domain_cells < 200 || st.sensor_on_frontier) continue;
    out.push_back({std::move(g), *s});
  }
  return out;
}

SolverParams cg(double tol) {
  SolverParams p;
  p.neumann = NeumannForm::kFace;
  p.multigrid.krylov = Krylov::kCg;
  p.tolerance = tol;
  return p;
}

// ||b - A phi|| / ||b|| of a solved field, computed here from scratch.
double true_relative_residual(const HarmonicField& f) {
  const detail::DomainOperator op = detail::build_operator(f, NeumannForm::kFace);
  Eigen::VectorXd r(op.a.n);
  return detail::residual(op.a, op.b(), detail::gather(op, f), r) / op.b_norm;
}

// <M u, v> = <u, M v> and <u, M u> > 0 for the symmetric cycle M on every kind of hierarchy
// (constant and linear interpolation, V and W), with every level symmetric bit for bit; the
// stationary cycle (GMRES's preconditioner) on the same operator is not symmetric, so the
// check can fail.
TEST(ConjugateGradient, SymmetricCycleIsSymmetricPositiveDefinite) {
  const DenseGrid g = testing::random_world(11, {30, 26, 18});
  const auto s = testing::random_free_cell(g, 5);
  ASSERT_TRUE(s);
  const detail::DomainOperator op =
      detail::build_operator(make_exploration_problem(g, *s), NeumannForm::kFace);
  ASSERT_GT(op.a.n, 2000);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd u(op.a.n), v(op.a.n), mu(op.a.n), mv(op.a.n);
  for (int i = 0; i < op.a.n; ++i) {
    u[i] = normal(rng);
    v[i] = normal(rng);
  }
  for (const bool linear : {false, true}) {
    for (const int gamma : {1, 2}) {
      MultigridParams mp;
      mp.krylov = Krylov::kCg;
      mp.cg.linear_interpolation = linear;
      mp.cycle_index = gamma;
      mp.coarsest_max_cells = 8;  // several levels
      double entries = 0.0;
      const detail::Multigrid mg(op, mp, entries);
      ASSERT_GE(mg.levels(), 3);
      ASSERT_TRUE(mg.symmetric_cycle());
      for (int l = 0; l < mg.levels(); ++l) {
        const detail::Csr& a = mg.level_a(l);
        EXPECT_TRUE(a.symmetric) << "level " << l;
        for (int i = 0; i < a.n; ++i) {
          for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
            const int j = a.col[k];
            double back = 0.0;
            for (int q = a.ptr[j]; q < a.ptr[j + 1]; ++q) {
              if (a.col[q] == i) back = a.w[q];
            }
            ASSERT_EQ(back, a.w[k]) << "level " << l << " row " << i;
          }
        }
      }
      mg.precondition(u, mu, entries);
      mg.precondition(v, mv, entries);
      EXPECT_NEAR(mu.dot(v), u.dot(mv), 1e-11 * mu.norm() * v.norm())
          << "linear " << linear << " gamma " << gamma;
      EXPECT_GT(u.dot(mu), 0.0);
      EXPECT_GT(v.dot(mv), 0.0);
    }
  }
  MultigridParams stationary;  // V(1,2), sum restriction, linear prolongation
  stationary.krylov = Krylov::kGmres;
  double entries = 0.0;
  const detail::Multigrid mg(op, stationary, entries);
  mg.precondition(u, mu, entries);
  mg.precondition(v, mv, entries);
  EXPECT_GT(std::abs(mu.dot(v) - u.dot(mv)), 1e-3 * std::abs(mu.dot(v)));
}

TEST(ConjugateGradient, ReachesTenToTheMinusTenOnRandomWorldsFasterThanGaussSeidel) {
  for (const World& w : random_worlds(6)) {
    HarmonicField f;
    const SolveSummary s = solve_harmonic(w.grid, w.sensor, cg(1e-10), f);
    ASSERT_TRUE(s.converged()) << s.message;
    EXPECT_EQ(s.message.find("GMRES"), std::string::npos) << s.message;  // CG alone
    EXPECT_LE(s.relative_residual, 1e-10);
    EXPECT_NEAR(true_relative_residual(f), s.relative_residual, 1e-13);
    EXPECT_LE(s.iterations, 15);
    SolverParams gs = cg(1e-10);
    gs.type = SolverType::kGaussSeidel;
    gs.stop_rule = StopRule::kRelativeResidual;
    gs.multigrid.krylov = Krylov::kNone;
    HarmonicField fg;
    const SolveSummary sg = solve_harmonic(w.grid, w.sensor, gs, fg);
    ASSERT_TRUE(sg.converged()) << sg.message;
    EXPECT_LT(10 * s.iterations, sg.iterations);
    EXPECT_LT(s.work_units, sg.work_units);
  }
}

// The paper's room (19,108 unknowns) to 1e-10: CG within a budget, where the paper's
// Gauss-Seidel is still far from the target after twenty times CG's work.
TEST(ConjugateGradient, PaperRoomReachesTenToTheMinusTenWithinABudget) {
  const DenseGrid g = testing::paper_room();
  const CellIndex sensor = testing::paper_room_sensor();
  HarmonicField f;
  const SolveSummary s = solve_harmonic(g, sensor, cg(1e-10), f);
  ASSERT_TRUE(s.converged()) << s.message;
  EXPECT_EQ(s.interior_cells, 19108u);
  EXPECT_LE(s.iterations, 12);
  EXPECT_LE(s.work_units, 100.0);
  EXPECT_NEAR(true_relative_residual(f), s.relative_residual, 1e-13);
  SolverParams gs = cg(1e-10);
  gs.type = SolverType::kGaussSeidel;
  gs.stop_rule = StopRule::kRelativeResidual;
  gs.multigrid.krylov = Krylov::kNone;
  gs.max_iterations = static_cast<int>(20.0 * s.work_units);
  HarmonicField fg;
  const SolveSummary sg = solve_harmonic(g, sensor, gs, fg);
  EXPECT_EQ(sg.status, SolveStatus::kMaxIterations);
  EXPECT_GT(sg.relative_residual, 1e3 * s.relative_residual);
}

// A workspace reused across grids of other sizes and warm starts returns bit for bit what
// a fresh CG solve does (its search direction and preconditioned residual are workspace
// buffers).
TEST(ConjugateGradient, WorkspaceReuseIsBitIdenticalToAFreshSolve) {
  std::vector<World> worlds = random_worlds(4);
  worlds.push_back({testing::paper_room(31), testing::paper_room_sensor(31)});
  SolverWorkspace ws;
  HarmonicField reused;    // also reused: solve_harmonic rebuilds it in place
  HarmonicField previous;  // the last world's field: a warm start from another grid
  for (int round = 0; round < 2; ++round) {
    for (const World& w : worlds) {
      const HarmonicField* warm = round == 1 && !previous.empty() ? &previous : nullptr;
      HarmonicField fresh;
      const SolveSummary a = solve_harmonic(w.grid, w.sensor, cg(1e-9), fresh, warm);
      const SolveSummary b = solve_harmonic(w.grid, w.sensor, cg(1e-9), reused, warm, &ws);
      ASSERT_TRUE(a.converged()) << a.message;
      EXPECT_EQ(a.iterations, b.iterations);
      EXPECT_EQ(a.work_units, b.work_units);
      EXPECT_EQ(a.relative_residual, b.relative_residual);
      EXPECT_TRUE(fresh.values() == reused.values());
      previous = reused;
    }
  }
}

}  // namespace
}  // namespace harmex::field
