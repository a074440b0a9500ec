// Invariants over seeded random worlds: the discrete maximum principle, every solver agreeing
// with a direct (sparse LU) solve of the same system, and the exploration problem's
// bookkeeping.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "field/operator.hpp"
#include "field/worlds.hpp"
#include "harmex/field/solve.hpp"
#include "test_data.hpp"

namespace harmex::field {
namespace {

using map::CellIndex;

struct World {
  map::DenseGrid grid;
  CellIndex sensor;
};

std::vector<World> worlds() {
  std::vector<World> out;
  const int count = testing::sanitized() ? 4 : 8;
  for (int seed = 0; out.size() < static_cast<std::size_t>(count); ++seed) {
    const Eigen::Vector3i dims =
        seed % 3 == 0 ? Eigen::Vector3i(36, 30, 1) : Eigen::Vector3i(18, 16, 14);
    map::DenseGrid g = testing::random_world(1000 + seed, dims);
    const auto s = testing::random_free_cell(g, seed);
    if (!s) continue;
    ProblemStats st;
    make_exploration_problem(g, *s, &st);
    if (st.frontier_cells == 0 || st.domain_cells < 50) continue;
    out.push_back({std::move(g), *s});
  }
  return out;
}

// The exact solution of the assembled system, by sparse LU (independent of the solvers).
Eigen::VectorXd direct_solution(const HarmonicField& problem) {
  const detail::DomainOperator op = detail::build_operator(problem);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < op.a.n; ++i) {
    t.emplace_back(i, i, op.a.diag[i]);
    for (int k = op.a.ptr[i]; k < op.a.ptr[i + 1]; ++k) t.emplace_back(i, op.a.col[k], -op.a.w[k]);
  }
  Eigen::SparseMatrix<double> a(op.a.n, op.a.n);
  a.setFromTriplets(t.begin(), t.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(a);
  return lu.solve(op.b());
}

TEST(Invariants, DiscreteMaximumPrincipleHolds) {
  for (const World& w : worlds()) {
    HarmonicField f;
    SolverParams p;
    p.tolerance = 1e-11;
    const SolveSummary s = solve_harmonic(w.grid, w.sensor, p, f);
    ASSERT_TRUE(s.converged()) << s.message;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f.role(i) != CellRole::kInterior) continue;
      const CellIndex c = f.unlinear(i);
      // Strictly between the Dirichlet values, and no interior extremum: each cell is the
      // (mirrored) average of its neighbours, so it lies within their range.
      EXPECT_GT(f.phi(i), 0.0);
      EXPECT_LT(f.phi(i), 1.0);
      double lo = 2.0, hi = -1.0;
      for (int k = 0; k < (f.is_2d() ? 4 : 6); ++k) {
        const CellIndex m = c + map::kFaceNeighbours[k];
        if (!in_domain(f.role(m))) continue;
        lo = std::min(lo, f.phi(m));
        hi = std::max(hi, f.phi(m));
      }
      const double tol = 1e-9;
      EXPECT_GE(f.phi(i), lo - tol);
      EXPECT_LE(f.phi(i), hi + tol);
      EXPECT_NEAR(f.stencil_average(c), f.phi(i), 1e-8);
    }
  }
}

TEST(Invariants, EverySolverAgreesWithADirectSolve) {
  for (const World& w : worlds()) {
    HarmonicField problem = make_exploration_problem(w.grid, w.sensor);
    const Eigen::VectorXd exact = direct_solution(problem);
    const detail::DomainOperator op = detail::build_operator(problem);
    for (SolverType type : {SolverType::kGaussSeidel, SolverType::kSor, SolverType::kMultigrid}) {
      for (Krylov krylov : {Krylov::kNone, Krylov::kGmres, Krylov::kBiCGStab}) {
        if (type != SolverType::kMultigrid && krylov != Krylov::kNone) continue;
        SolverParams p;
        p.type = type;
        p.stop_rule = StopRule::kRelativeResidual;
        p.tolerance = 1e-10;
        p.multigrid.krylov = krylov;
        HarmonicField f;
        const SolveSummary s = solve_harmonic(w.grid, w.sensor, p, f);
        ASSERT_TRUE(s.converged()) << to_string(type) << ": " << s.message;
        EXPECT_LE(s.relative_residual, 1e-10);
        const Eigen::VectorXd x = detail::gather(op, f);
        EXPECT_LT((x - exact).cwiseAbs().maxCoeff(), 1e-8) << to_string(type);
        EXPECT_GT(s.work_units, 0.0);
        EXPECT_GT(s.voxel_updates, 0u);
      }
    }
  }
}

TEST(Invariants, DomainIsTheComponentOfTheSensor) {
  // Two rooms separated by a wall: the other room's free cells are cut off, counted.
  map::DenseGrid g({20, 10, 1}, Eigen::Vector3d::Zero(), 0.2, map::CellState::kFree);
  testing::fill_box(g, {10, 0, 0}, {10, 9, 0}, map::CellState::kOccupied);
  g.set(CellIndex(0, 5, 0), map::CellState::kUnknown);
  HarmonicField f;
  const SolveSummary s = solve_harmonic(g, CellIndex(5, 5, 0), SolverParams{}, f);
  ASSERT_TRUE(s.converged());
  EXPECT_EQ(s.cut_off_free_cells, 9u * 10u);
  EXPECT_EQ(s.domain_cells, 10u * 10u - 1u);
  EXPECT_EQ(s.frontier_cells, 3u);  // (1, 5), (0, 4) and (0, 6) border the unknown cell
  EXPECT_EQ(f.role(CellIndex(15, 5, 0)), CellRole::kUnknown);
}

}  // namespace
}  // namespace harmex::field
