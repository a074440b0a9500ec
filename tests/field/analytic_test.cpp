// Analytic cases: the discrete boundary value problem against answers known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "field/operator.hpp"
#include "field/worlds.hpp"
#include "harmex/field/solve.hpp"

namespace harmex::field {
namespace {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

SolverParams tight(SolverType type) {
  SolverParams p;
  p.type = type;
  p.stop_rule = StopRule::kRelativeResidual;
  p.tolerance = 1e-12;
  return p;
}

class EverySolver : public ::testing::TestWithParam<SolverType> {};

// A bar between phi = 1 (the sensor, one end) and phi = 0 (the frontier, the other end) with
// Neumann sides: phi is linear along it (Eq. (7) in 1D, the side axes drop out).
TEST_P(EverySolver, BarBetweenSensorAndFrontierIsLinear) {
  for (const bool three_d : {false, true}) {
    // 3D: a second layer of walls makes nz = 2, and the z axis drops out (both missing).
    DenseGrid g({22, 1, three_d ? 2 : 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
    if (three_d) testing::fill_box(g, {0, 0, 1}, {21, 0, 1}, CellState::kOccupied);
    g.set(CellIndex(21, 0, 0), CellState::kUnknown);  // makes cell 20 the frontier
    HarmonicField f;
    const SolveSummary s = solve_harmonic(g, CellIndex(0, 0, 0), tight(GetParam()), f);
    ASSERT_TRUE(s.converged()) << s.message;
    EXPECT_EQ(s.frontier_cells, 1u);
    EXPECT_EQ(s.interior_cells, 19u);
    for (int x = 0; x <= 20; ++x) {
      EXPECT_NEAR(f.phi(CellIndex(x, 0, 0)), 1.0 - x / 20.0, 1e-9) << "x " << x;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, EverySolver,
                         ::testing::Values(SolverType::kGaussSeidel, SolverType::kSor,
                                           SolverType::kMultigrid),
                         [](const auto& info) {
                           std::string n = to_string(info.param);
                           n.erase(std::remove(n.begin(), n.end(), '-'), n.end());
                           return n;
                         });

// A spherical shell between r0 (phi = 1) and R (phi = 0): the exact solution is
// u = (1/r - 1/R) / (1/r0 - 1/R). The Dirichlet cells (centres inside r0 or outside R) hold u
// at their centres, so the staircase boundary adds no O(h) error and what remains is the
// stencil's O(h^2) truncation error: it must shrink about 4x when h halves.
double shell_error(int n) {
  const double r0 = 0.3, r1 = 1.0;
  const double h = 2.2 / n;
  HarmonicField f({n, n, n}, Eigen::Vector3d::Constant(-1.1), h);
  auto radius = [&](const CellIndex& c) { return f.center(c).norm(); };
  for (std::size_t i = 0; i < f.size(); ++i) {
    const CellIndex c = f.unlinear(i);
    const double r = radius(c);
    const double u = (1.0 / r - 1.0 / r1) / (1.0 / r0 - 1.0 / r1);
    if (r <= r0) {
      f.set(c, CellRole::kSource, u);
    } else if (r >= r1) {
      f.set(c, CellRole::kFrontier, u);
    } else {
      f.set(c, CellRole::kInterior, 0.0);
    }
  }
  SolverParams p = tight(SolverType::kMultigrid);
  p.tolerance = 1e-10;
  const SolveSummary s = solve_dirichlet(f, p);
  EXPECT_TRUE(s.converged()) << s.message;
  double err = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.role(i) != CellRole::kInterior) continue;
    const double r = radius(f.unlinear(i));
    const double exact = (1.0 / r - 1.0 / r1) / (1.0 / r0 - 1.0 / r1);
    err = std::max(err, std::abs(f.phi(i) - exact));
  }
  return err;
}

TEST(Analytic, SphericalShellApproachesOneOverRAsTheCellsShrink) {
  const double e1 = shell_error(22);
  const double e2 = shell_error(44);
  EXPECT_LT(e1, 0.02);
  EXPECT_LT(e2, 0.35 * e1) << "coarse " << e1 << " fine " << e2;
}

// Fig. 3 of the paper: (b) a wall on one side, (c) a corner. The mirrored value stands for
// the missing neighbour (Eq. (9)).
TEST(Analytic, NeumannWallsGiveThePapersMirroredStencil) {
  // 2D, 4 x 3 free cells with walls around (outside the grid reads as a wall).
  DenseGrid g({4, 3, 1}, Eigen::Vector3d::Zero(), 1.0, CellState::kFree);
  HarmonicField f(g);
  for (std::size_t i = 0; i < f.size(); ++i) f.set(f.unlinear(i), CellRole::kInterior, 0.0);
  // Distinct values so each term is identifiable.
  for (std::size_t i = 0; i < f.size(); ++i) f.set_phi(i, 1.0 + 0.37 * i + 0.01 * i * i);
  auto phi = [&](int x, int y) { return f.phi(CellIndex(x, y, 0)); };
  // (b): the cell (3, 1) has the wall at x + 1: (2 phi_{x-1} + phi_{y+1} + phi_{y-1}) / 4.
  EXPECT_NEAR(f.stencil_average(CellIndex(3, 1, 0)),
              (2.0 * phi(2, 1) + phi(3, 2) + phi(3, 0)) / 4.0, 1e-12);
  // (c): the corner (3, 2): (2 phi_{x-1} + 2 phi_{y-1}) / 4, Eq. (9).
  EXPECT_NEAR(f.stencil_average(CellIndex(3, 2, 0)), (2.0 * phi(2, 2) + 2.0 * phi(3, 1)) / 4.0,
              1e-12);
  // An interior cell: plain Eq. (7).
  EXPECT_NEAR(f.stencil_average(CellIndex(1, 1, 0)),
              (phi(0, 1) + phi(2, 1) + phi(1, 0) + phi(1, 2)) / 4.0, 1e-12);

  // The assembled rows carry the same weights: d_i phi_i - sum w_ij phi_j.
  f.set(CellIndex(0, 0, 0), CellRole::kSource, 1.0);
  const detail::DomainOperator op = detail::build_operator(f);
  auto row_of = [&](const CellIndex& c) {
    for (int r = 0; r < op.a.n; ++r) {
      if (op.coord[r] == c) return r;
    }
    return -1;
  };
  const int rc = row_of(CellIndex(3, 2, 0));
  ASSERT_GE(rc, 0);
  EXPECT_DOUBLE_EQ(op.a.diag[rc], 4.0);
  ASSERT_EQ(op.a.ptr[rc + 1] - op.a.ptr[rc], 2);
  for (int k = op.a.ptr[rc]; k < op.a.ptr[rc + 1]; ++k) EXPECT_DOUBLE_EQ(op.a.w[k], 2.0);
  // A row next to the source: the source's weight moved to the right-hand side.
  const int r1 = row_of(CellIndex(1, 0, 0));
  EXPECT_DOUBLE_EQ(op.b()[r1], 1.0);
  // In 3D the stencil has 6 neighbours (Eq. (8)).
  HarmonicField f3({3, 3, 3}, Eigen::Vector3d::Zero(), 1.0);
  for (std::size_t i = 0; i < f3.size(); ++i) f3.set(f3.unlinear(i), CellRole::kInterior, 0.1 * i);
  double sum = 0.0;
  for (int k = 0; k < 6; ++k) sum += f3.phi(CellIndex(1, 1, 1) + map::kFaceNeighbours[k]);
  EXPECT_NEAR(f3.stencil_average(CellIndex(1, 1, 1)), sum / 6.0, 1e-12);
}

// Harmonic polynomials of degree <= 3 satisfy the 5- and 7-point stencils exactly, so with
// their values on a Dirichlet ring the solver reproduces them inside. A mirror wall through a
// symmetry plane of the polynomial (zero normal derivative there) keeps that exact too.
void expect_reproduced(const Eigen::Vector3i& dims,
                       const std::function<double(double, double, double)>& u, int wall_x) {
  HarmonicField f(dims, Eigen::Vector3d::Zero(), 1.0);
  const bool flat = dims.z() == 1;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const CellIndex c = f.unlinear(i);
    const double v = u(c.x(), c.y(), c.z());
    if (wall_x >= 0 && c.x() > wall_x) {
      f.set(c, CellRole::kWall);
      continue;
    }
    const bool edge = c.x() == 0 || c.y() == 0 || c.y() == dims.y() - 1 ||
                      (wall_x < 0 && c.x() == dims.x() - 1) ||
                      (!flat && (c.z() == 0 || c.z() == dims.z() - 1));
    f.set(c, edge ? CellRole::kFrontier : CellRole::kInterior, edge ? v : 0.0);
  }
  const SolveSummary s = solve_dirichlet(f, tight(SolverType::kMultigrid));
  ASSERT_TRUE(s.converged()) << s.message;
  double err = 0.0;
  double scale = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.role(i) != CellRole::kInterior) continue;
    const CellIndex c = f.unlinear(i);
    err = std::max(err, std::abs(f.phi(i) - u(c.x(), c.y(), c.z())));
    scale = std::max(scale, std::abs(u(c.x(), c.y(), c.z())));
  }
  EXPECT_LT(err, 1e-8 * std::max(scale, 1.0));
}

TEST(Analytic, HarmonicPolynomialsAreReproducedExactly) {
  // 2D: x^2 - y^2 and x y (shifted so the values are not symmetric by accident).
  expect_reproduced(
      {17, 13, 1},
      [](double x, double y, double) { return (x - 3.3) * (x - 3.3) - (y - 5.1) * (y - 5.1); }, -1);
  expect_reproduced(
      {17, 13, 1}, [](double x, double y, double) { return (x - 2) * (y + 1); }, -1);
  // 3D: x^2 + y^2 - 2 z^2 and x y z.
  expect_reproduced(
      {11, 12, 13},
      [](double x, double y, double z) {
        return (x - 4) * (x - 4) + (y - 2) * (y - 2) - 2 * (z - 6) * (z - 6);
      },
      -1);
  expect_reproduced(
      {11, 9, 10}, [](double x, double y, double z) { return (x - 1) * y * (z - 4); }, -1);
  // A mirror wall at x = 10 (the cell centre x = 9 is the last one) and x^2 - y^2 about
  // x = 9: zero normal derivative at the mirror plane, so the Neumann stencil holds it too.
  expect_reproduced(
      {14, 12, 1},
      [](double x, double y, double) { return (x - 9) * (x - 9) - (y - 4.5) * (y - 4.5); }, 9);
}

}  // namespace
}  // namespace harmex::field
