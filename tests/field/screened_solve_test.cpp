// The screened solve (screened_solve.hpp): the analytic cosh solution of a bar across forty
// orders of magnitude in either wall form, its discrete equation and maximum principle on
// seeded random worlds, agreement with a direct solve, and a workspace it leaves as it found
// it for the exploration solve.
#include "harmex/field/screened_solve.hpp"

#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <cmath>
#include <vector>

#include "field/operator.hpp"
#include "field/worlds.hpp"
#include "harmex/core/error.hpp"
#include "harmex/field/face_weights.hpp"
#include "harmex/field/solve.hpp"

namespace harmex::field {
namespace {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

// A bar of n cells in a 2D grid one cell wide: cell 0 Dirichlet g, the rest interior, a wall
// beyond the last.
HarmonicField bar(int n, double cell_m, double g) {
  HarmonicField f(Eigen::Vector3i(n, 1, 1), Eigen::Vector3d::Zero(), cell_m);
  f.set(CellIndex(0, 0, 0), CellRole::kFrontier, g);
  for (int x = 1; x < n; ++x) f.set(CellIndex(x, 0, 0), CellRole::kInterior, 0.0);
  return f;
}

// The screened problem of a random world: the exploration problem with the sensor made an
// interior cell and each frontier cell a gain of 1, 2 or 3 by its x.
HarmonicField random_screened_problem(std::uint64_t seed, bool two_d, CellIndex& sensor) {
  const DenseGrid g =
      testing::random_world(seed, two_d ? Eigen::Vector3i(40, 30, 1) : Eigen::Vector3i(20, 18, 14));
  // A sensor whose free space is large and has a frontier (random cells may be in pockets).
  HarmonicField f;
  std::size_t best = 0;
  for (std::uint64_t k = 0; k < 20; ++k) {
    const CellIndex c = *testing::random_free_cell(g, seed + 1000 * k);
    ProblemStats stats;
    HarmonicField candidate = make_exploration_problem(g, c, &stats);
    if (stats.frontier_cells > 0 && stats.domain_cells > best) {
      best = stats.domain_cells;
      sensor = c;
      f = std::move(candidate);
    }
  }
  f.set(sensor, CellRole::kInterior, 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.role(i) == CellRole::kFrontier) f.set_phi(i, 1.0 + f.unlinear(i).x() % 3);
  }
  return f;
}

TEST(ScreenedSolve, ABarIsTheCoshSolutionToItsSmallestValues) {
  // Row i: phi_{i-1} + phi_{i+1} = (2 + s) phi_i with s = kappa^2 h^2, so phi = cosh(mu (i -
  // c)) with 2 cosh(mu) = 2 + s, symmetric about the wall: the last cell's centre under
  // Eq. (9)'s mirror, its far face under the face form.
  const int n = 120;
  const double h = 0.2, g = 3.0;
  ScreenedSolveParams p;
  p.kappa_per_m = 4.0;  // kappa h = 0.8: phi falls to 1e-40 of g along the bar
  p.local_tolerance = 1e-10;
  p.relevance_ratio = 1e-300;  // check every cell
  const double mu = std::acosh(1.0 + 0.5 * std::pow(p.kappa_per_m * h, 2));
  for (const NeumannForm form : {NeumannForm::kMirror, NeumannForm::kFace}) {
    SCOPED_TRACE(to_string(form));
    p.neumann = form;
    HarmonicField f = bar(n, h, g);
    const SolveSummary s = solve_screened(f, p, CellIndex(n - 1, 0, 0));
    ASSERT_TRUE(s.converged()) << s.message;
    const double c = form == NeumannForm::kMirror ? n - 1.0 : n - 0.5;
    ASSERT_LT(f.phi(CellIndex(n - 1, 0, 0)), 1e-38 * g);
    for (int x = 1; x < n; ++x) {
      const double exact = g * std::cosh(mu * (x - c)) / std::cosh(mu * c);
      EXPECT_NEAR(f.phi(CellIndex(x, 0, 0)) / exact, 1.0, 1e-6) << "x = " << x;
    }
  }
}

TEST(ScreenedSolve, RandomWorldsSatisfyTheirEquationAndTheMaximumPrinciple) {
  for (const bool two_d : {true, false}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      SCOPED_TRACE((two_d ? "2D seed " : "3D seed ") + std::to_string(seed));
      CellIndex sensor;
      HarmonicField f = random_screened_problem(seed, two_d, sensor);
      ScreenedSolveParams p;
      p.kappa_per_m = 2.0;
      const SolveSummary s = solve_screened(f, p, sensor);
      ASSERT_TRUE(s.converged()) << s.message;
      EXPECT_LE(s.relative_residual, p.local_tolerance);
      const double floor = p.relevance_ratio * f.phi(sensor);
      ASSERT_GT(f.phi(sensor), 0.0);
      int checked = 0;
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (f.role(i) != CellRole::kInterior || f.phi(i) < floor) continue;
        const CellIndex c = f.unlinear(i);
        ++checked;
        // The row of the assembled operator, recomputed from face_weights: its residual
        // relative to its diagonal term is the solver's tolerance (a little over it for
        // the rounding of a recomputed sum).
        EXPECT_LE(screened_local_residual(f, p.kappa_per_m, p.neumann, c),
                  1.01 * p.local_tolerance);
        // No interior maximum: some face neighbour holds more.
        double best = -1.0;
        const FaceWeights w = face_weights(f, c, p.neumann);
        for (int k = 0; k < 6; ++k) {
          if (w[k] > 0.0) best = std::max(best, f.phi(c + map::kFaceNeighbours[k]));
        }
        EXPECT_GT(best, f.phi(i));
      }
      EXPECT_GT(checked, 100);
    }
  }
}

TEST(ScreenedSolve, AgreesWithADirectSolve) {
  CellIndex sensor;
  HarmonicField f = random_screened_problem(7, false, sensor);
  ScreenedSolveParams p;
  p.kappa_per_m = 1.5;
  p.local_tolerance = 1e-10;
  p.relevance_ratio = 1e-12;
  HarmonicField direct = f;
  ASSERT_TRUE(solve_screened(f, p, sensor).converged());
  // The same system by sparse LU: Eq. (8)'s rows plus kappa^2 h^2 on the diagonal.
  const detail::DomainOperator op = detail::build_operator(direct, p.neumann);
  const double s = std::pow(p.kappa_per_m * direct.cell_m(), 2);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < op.a.n; ++i) {
    t.emplace_back(i, i, op.a.diag[i] + s);
    for (int k = op.a.ptr[i]; k < op.a.ptr[i + 1]; ++k) t.emplace_back(i, op.a.col[k], -op.a.w[k]);
  }
  Eigen::SparseMatrix<double> a(op.a.n, op.a.n);
  a.setFromTriplets(t.begin(), t.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(a);
  ASSERT_EQ(lu.info(), Eigen::Success);
  const Eigen::VectorXd x = lu.solve(op.b());
  const double floor = 1e-12 * f.phi(sensor);
  int compared = 0;
  for (int i = 0; i < op.a.n; ++i) {
    if (x[i] < floor) continue;
    ++compared;
    EXPECT_NEAR(f.phi(op.cell[i]) / x[i], 1.0, 1e-7) << "unknown " << i;
  }
  EXPECT_GT(compared, 300);
}

TEST(ScreenedSolve, LeavesTheExplorationSolveOfAReusedWorkspaceBitForBit) {
  // The screening lives in the operator's reaction array, which the exploration solve
  // neither reads nor keeps: after a screened solve, a Laplace solve in the same workspace
  // is the fresh one exactly.
  CellIndex sensor;
  HarmonicField screened = random_screened_problem(3, false, sensor);
  const DenseGrid g = testing::random_world(3, Eigen::Vector3i(20, 18, 14));
  SolverWorkspace ws;
  ASSERT_TRUE(solve_screened(screened, ScreenedSolveParams{}, sensor, &ws).converged());
  HarmonicField reused, fresh;
  const SolveSummary a = solve_harmonic(g, sensor, SolverParams{}, reused, nullptr, &ws);
  const SolveSummary b = solve_harmonic(g, sensor, SolverParams{}, fresh);
  ASSERT_TRUE(a.converged() && b.converged());
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(reused.values(), fresh.values());
}

TEST(ScreenedSolve, BadInputsThrow) {
  HarmonicField f = bar(10, 0.2, 1.0);
  ScreenedSolveParams p;
  p.kappa_per_m = 0.0;
  EXPECT_THROW(solve_screened(f, p, CellIndex(5, 0, 0)), InvalidArgument);
  p = ScreenedSolveParams{};
  p.multigrid.krylov = Krylov::kGmres;
  EXPECT_THROW(solve_screened(f, p, CellIndex(5, 0, 0)), InvalidArgument);
  p = ScreenedSolveParams{};
  p.relevance_ratio = 0.0;
  EXPECT_THROW(solve_screened(f, p, CellIndex(5, 0, 0)), InvalidArgument);
  EXPECT_THROW(solve_screened(f, ScreenedSolveParams{}, CellIndex(50, 0, 0)), InvalidArgument);
  EXPECT_THROW(screened_local_residual(f, 1.0, NeumannForm::kMirror, CellIndex(0, 0, 0)),
               InvalidArgument);
}

}  // namespace
}  // namespace harmex::field
