// The two Neumann wall forms (Eq. (9)'s mirror and the finite-volume face): the assembled
// rows are field::face_weights' for both, the face form's matrix is symmetric, both
// reproduce a linear field exactly, a converged face-form field has zero net flux at every
// interior cell and obeys the maximum principle, and every solver honours the form.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "field/operator.hpp"
#include "field/worlds.hpp"
#include "harmex/core/error.hpp"
#include "harmex/field/face_weights.hpp"
#include "harmex/field/solve.hpp"
#include "harmex/map/frontier.hpp"

namespace harmex::field {
namespace {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

constexpr NeumannForm kBothForms[] = {NeumannForm::kMirror, NeumannForm::kFace};

// Seeded random exploration problems (3D and 2D) with a frontier and a few hundred cells.
std::vector<HarmonicField> random_problems(int count) {
  std::vector<HarmonicField> out;
  for (int seed = 0; static_cast<int>(out.size()) < count; ++seed) {
    const Eigen::Vector3i dims =
        seed % 3 == 0 ? Eigen::Vector3i(36, 30, 1) : Eigen::Vector3i(18, 16, 14);
    const DenseGrid g = testing::random_world(2000 + seed, dims);
    const auto s = testing::random_free_cell(g, seed);
    if (!s) continue;
    ProblemStats st;
    HarmonicField f = make_exploration_problem(g, *s, &st);
    if (st.frontier_cells == 0 || st.domain_cells < 200 || st.sensor_on_frontier) continue;
    out.push_back(std::move(f));
  }
  return out;
}

SolverParams face(SolverType type = SolverType::kMultigrid, double tol = 1e-11) {
  SolverParams p;
  p.type = type;
  p.neumann = NeumannForm::kFace;
  p.stop_rule = StopRule::kRelativeResidual;
  p.tolerance = tol;
  return p;
}

// The weight of row i's entry for unknown j (0 if none).
double entry(const detail::Csr& a, int i, int j) {
  for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
    if (a.col[k] == j) return a.w[k];
  }
  return 0.0;
}

TEST(NeumannForm, NamesRoundTripAndUnknownNamesThrow) {
  for (const NeumannForm f : kBothForms) EXPECT_EQ(parse_neumann_form(to_string(f)), f);
  EXPECT_THROW(parse_neumann_form("reflect"), InvalidArgument);
  EXPECT_EQ(SolverParams{}.neumann, NeumannForm::kMirror);  // the paper's Eq. (9)
}

TEST(NeumannForm, AssembledRowsAreTheFaceWeightsOfBothForms) {
  for (const HarmonicField& f : random_problems(6)) {
    for (const NeumannForm form : kBothForms) {
      const detail::DomainOperator op = detail::build_operator(f, form);
      std::vector<int> row_of(f.size(), -1);
      for (int i = 0; i < op.a.n; ++i) row_of[op.cell[i]] = i;
      std::vector<double> dirichlet(op.a.n, 0.0);  // summed Dirichlet weight by row
      for (const detail::DirichletLink& l : op.dirichlet) dirichlet[l.row] += l.w;
      for (int i = 0; i < op.a.n; ++i) {
        const CellIndex c = op.coord[i];
        const FaceWeights w = face_weights(f, c, form);
        double sum = 0.0, to_dirichlet = 0.0, rhs = 0.0;
        int links = 0;
        for (int k = 0; k < 6; ++k) {
          sum += w[k];
          if (w[k] == 0.0) continue;
          const CellIndex m = c + map::kFaceNeighbours[k];
          const int j = row_of[f.linear(m)];
          if (j >= 0) {
            ++links;
            EXPECT_EQ(entry(op.a, i, j), w[k]) << to_string(form) << " face " << k;
          } else {
            to_dirichlet += w[k];
            rhs += w[k] * f.phi(m);
          }
        }
        EXPECT_EQ(op.a.ptr[i + 1] - op.a.ptr[i], links);
        EXPECT_EQ(op.a.diag[i], sum) << to_string(form);
        EXPECT_EQ(dirichlet[i], to_dirichlet);
        EXPECT_DOUBLE_EQ(op.b()[i], rhs);
      }
    }
  }
}

TEST(NeumannForm, FaceFormMatrixIsSymmetricAndTheMirrorIsNot) {
  int mirror_asymmetric = 0;
  for (const HarmonicField& f : random_problems(6)) {
    const detail::DomainOperator face_op = detail::build_operator(f, NeumannForm::kFace);
    EXPECT_TRUE(face_op.a.symmetric);
    for (int i = 0; i < face_op.a.n; ++i) {
      for (int k = face_op.a.ptr[i]; k < face_op.a.ptr[i + 1]; ++k) {
        EXPECT_EQ(entry(face_op.a, face_op.a.col[k], i), face_op.a.w[k]);  // bit for bit
      }
    }
    const detail::DomainOperator mirror = detail::build_operator(f, NeumannForm::kMirror);
    EXPECT_FALSE(mirror.a.symmetric);
    for (int i = 0; i < mirror.a.n; ++i) {
      for (int k = mirror.a.ptr[i]; k < mirror.a.ptr[i + 1]; ++k) {
        if (entry(mirror.a, mirror.a.col[k], i) != mirror.a.w[k]) ++mirror_asymmetric;
      }
    }
  }
  EXPECT_GT(mirror_asymmetric, 0);  // Eq. (9) weighs a wall-side cell's neighbour 2, back 1
}

// phi = a + b x between Dirichlet end planes, with Neumann side walls and a slab running the
// box's whole length (its faces are parallel to the gradient): the exact solution of both
// forms, for every solver.
TEST(NeumannForm, BothFormsReproduceALinearFieldWithEverySolver) {
  const Eigen::Vector3i dims(14, 9, 7);
  const double a = 0.3, b = 0.05;
  HarmonicField f(dims, Eigen::Vector3d::Zero(), 0.1);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const CellIndex c = f.unlinear(i);
    const double v = a + b * c.x();
    if (c.y() == 4 && c.z() <= 3 && c.x() >= 1 && c.x() <= dims.x() - 2) {
      f.set(c, CellRole::kWall);
    } else if (c.x() == 0) {
      f.set(c, CellRole::kSource, v);
    } else if (c.x() == dims.x() - 1) {
      f.set(c, CellRole::kFrontier, v);
    } else {
      f.set(c, CellRole::kInterior, 0.0);
    }
  }
  for (const NeumannForm form : kBothForms) {
    for (const SolverType type :
         {SolverType::kGaussSeidel, SolverType::kSor, SolverType::kMultigrid}) {
      for (const Krylov krylov : {Krylov::kNone, Krylov::kCg}) {
        if (krylov == Krylov::kCg && (type != SolverType::kMultigrid || form != NeumannForm::kFace))
          continue;
        SolverParams p = face(type, 1e-13);
        p.neumann = form;
        p.multigrid.krylov = krylov;
        HarmonicField g = f;
        const SolveSummary s = solve_dirichlet(g, p);
        ASSERT_TRUE(s.converged()) << to_string(form) << " " << to_string(type) << s.message;
        double err = 0.0;
        for (std::size_t i = 0; i < g.size(); ++i) {
          if (g.role(i) != CellRole::kInterior) continue;
          err = std::max(err, std::abs(g.phi(i) - (a + b * g.unlinear(i).x())));
        }
        EXPECT_LT(err, 1e-10) << to_string(form) << " " << to_string(type) << " "
                              << to_string(krylov);
      }
    }
  }
}

// The face form is the finite-volume balance: at every interior cell of a converged field
// the fluxes w_ij (phi_i - phi_j) through its faces sum to zero, and phi is the weighted
// mean of its neighbours. The same field does not balance Eq. (9)'s weights (the two forms
// are different problems, so the check can tell them apart).
TEST(NeumannForm, ConvergedFaceFieldHasZeroNetFluxAtEveryInteriorCell) {
  for (const HarmonicField& problem : random_problems(5)) {
    for (const Krylov krylov : {Krylov::kNone, Krylov::kCg}) {
      HarmonicField f = problem;
      SolverParams p = face();
      p.multigrid.krylov = krylov;
      ASSERT_TRUE(solve_dirichlet(f, p).converged());
      double worst = 0.0, worst_mirror = 0.0;
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (f.role(i) != CellRole::kInterior) continue;
        const CellIndex c = f.unlinear(i);
        for (const NeumannForm form : kBothForms) {
          const FaceWeights w = face_weights(f, c, form);
          double net = 0.0;
          for (int k = 0; k < 6; ++k) {
            if (w[k] > 0.0) net += w[k] * (f.phi(i) - f.phi(c + map::kFaceNeighbours[k]));
          }
          double& of_form = form == NeumannForm::kFace ? worst : worst_mirror;
          of_form = std::max(of_form, std::abs(net));
        }
        EXPECT_NEAR(f.stencil_average(c, NeumannForm::kFace), f.phi(i), 1e-9);
      }
      EXPECT_LT(worst, 1e-9);
      EXPECT_GT(worst_mirror, 1e-4);
    }
  }
}

TEST(NeumannForm, FaceFormObeysTheMaximumPrinciple) {
  for (const HarmonicField& problem : random_problems(6)) {
    for (const Krylov krylov : {Krylov::kNone, Krylov::kCg}) {
      HarmonicField f = problem;
      SolverParams p = face();
      p.multigrid.krylov = krylov;
      ASSERT_TRUE(solve_dirichlet(f, p).converged());
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (f.role(i) != CellRole::kInterior) continue;
        // Strictly between the Dirichlet values 0 and 1, and within its neighbours' range.
        EXPECT_GT(f.phi(i), 0.0);
        EXPECT_LT(f.phi(i), 1.0);
        double lo = 2.0, hi = -1.0;
        const CellIndex c = f.unlinear(i);
        for (int k = 0; k < (f.is_2d() ? 4 : 6); ++k) {
          const CellIndex m = c + map::kFaceNeighbours[k];
          if (!in_domain(f.role(m))) continue;
          lo = std::min(lo, f.phi(m));
          hi = std::max(hi, f.phi(m));
        }
        EXPECT_GE(f.phi(i), lo - 1e-9);
        EXPECT_LE(f.phi(i), hi + 1e-9);
      }
    }
  }
}

// Every solver computes the face form's field: the sparse LU solution of its system.
TEST(NeumannForm, EverySolverAgreesWithADirectSolveOfTheFaceSystem) {
  for (const HarmonicField& problem : random_problems(4)) {
    const detail::DomainOperator op = detail::build_operator(problem, NeumannForm::kFace);
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < op.a.n; ++i) {
      t.emplace_back(i, i, op.a.diag[i]);
      for (int k = op.a.ptr[i]; k < op.a.ptr[i + 1]; ++k) {
        t.emplace_back(i, op.a.col[k], -op.a.w[k]);
      }
    }
    Eigen::SparseMatrix<double> a(op.a.n, op.a.n);
    a.setFromTriplets(t.begin(), t.end());
    const Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(a);
    const Eigen::VectorXd exact = lu.solve(op.b());
    // Not the mirror's solution (the forms differ), or the comparison proves nothing.
    const Eigen::VectorXd mirror = [&] {
      HarmonicField m = problem;
      SolverParams p = face();
      p.neumann = NeumannForm::kMirror;
      solve_dirichlet(m, p);
      return detail::gather(op, m);
    }();
    EXPECT_GT((mirror - exact).cwiseAbs().maxCoeff(), 1e-4);
    for (const SolverType type :
         {SolverType::kGaussSeidel, SolverType::kSor, SolverType::kMultigrid}) {
      for (const Krylov krylov : {Krylov::kNone, Krylov::kGmres, Krylov::kBiCGStab, Krylov::kCg}) {
        if (type != SolverType::kMultigrid && krylov != Krylov::kNone) continue;
        HarmonicField f = problem;
        // 1e-11: Gauss-Seidel leaves a smooth error that a 1e-10 residual hides (1.1e-8).
        SolverParams p = face(type, 1e-11);
        p.multigrid.krylov = krylov;
        const SolveSummary s = solve_dirichlet(f, p);
        ASSERT_TRUE(s.converged()) << to_string(type) << " " << to_string(krylov) << s.message;
        EXPECT_LT((detail::gather(op, f) - exact).cwiseAbs().maxCoeff(), 1e-8)
            << to_string(type) << " " << to_string(krylov);
      }
    }
  }
}

// Gauss-Seidel's Eq. (10) stop works on the face form too (its sweep is the face form's
// stencil average), and stops where a sweep changes no cell by 1e-4 relative.
TEST(NeumannForm, GaussSeidelStopsOnEq10UnderTheFaceForm) {
  const HarmonicField problem = random_problems(1).front();
  SolverParams p;
  p.type = SolverType::kGaussSeidel;  // kAuto: Eq. (10), epsilon_t = 1e-4
  p.neumann = NeumannForm::kFace;
  HarmonicField f = problem;
  const SolveSummary s = solve_dirichlet(f, p);
  ASSERT_TRUE(s.converged());
  EXPECT_EQ(s.stop_rule, StopRule::kMaxRelativeChange);
  EXPECT_LT(s.max_relative_change, 1e-4);
  // Close to the face form's stencil average everywhere, far from the mirror's somewhere.
  double face_gap = 0.0, mirror_gap = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.role(i) != CellRole::kInterior) continue;
    const CellIndex c = f.unlinear(i);
    face_gap = std::max(face_gap, std::abs(f.stencil_average(c, NeumannForm::kFace) - f.phi(i)));
    mirror_gap = std::max(mirror_gap, std::abs(f.stencil_average(c) - f.phi(i)));
  }
  EXPECT_LT(face_gap, 1e-3 * mirror_gap);
}

// Fig. 3 of the paper under both forms: (b) a wall on one side, (c) a corner. The mirror
// stands the present neighbour in for the missing one (Eq. (9)); the face form averages the
// present ones.
TEST(NeumannForm, StencilAverageAndGradientAtAWallFollowTheForm) {
  DenseGrid g({4, 3, 1}, Eigen::Vector3d::Zero(), 0.5, CellState::kFree);
  HarmonicField f(g);
  for (std::size_t i = 0; i < f.size(); ++i) {
    f.set(f.unlinear(i), CellRole::kInterior, 1.0 + 0.37 * i + 0.01 * i * i);
  }
  auto phi = [&](int x, int y) { return f.phi(CellIndex(x, y, 0)); };
  const CellIndex side(3, 1, 0), corner(3, 2, 0);
  EXPECT_NEAR(f.stencil_average(side, NeumannForm::kMirror),
              (2.0 * phi(2, 1) + phi(3, 2) + phi(3, 0)) / 4.0, 1e-12);
  EXPECT_NEAR(f.stencil_average(side, NeumannForm::kFace),
              (phi(2, 1) + phi(3, 2) + phi(3, 0)) / 3.0, 1e-12);
  EXPECT_NEAR(f.stencil_average(corner, NeumannForm::kFace), (phi(2, 2) + phi(3, 1)) / 2.0, 1e-12);
  // The gradient's wall-normal component: 0 under the mirror (Eq. (4)), under the face form
  // the central difference with the cell's own value standing in for the wall.
  EXPECT_EQ(f.cell_gradient(side, NeumannForm::kMirror).x(), 0.0);
  EXPECT_NEAR(f.cell_gradient(side, NeumannForm::kFace).x(), (phi(3, 1) - phi(2, 1)) / (2 * 0.5),
              1e-12);
  // Away from walls both forms are Eq. (7)'s central difference.
  const CellIndex inner(1, 1, 0);
  EXPECT_EQ(f.cell_gradient(inner, NeumannForm::kFace), f.cell_gradient(inner));
  EXPECT_EQ(f.stencil_average(inner, NeumannForm::kFace), f.stencil_average(inner));
}

TEST(NeumannForm, ConjugateGradientsNeedTheFaceForm) {
  SolverParams p;
  p.multigrid.krylov = Krylov::kCg;  // with the default, non-symmetric mirror: refused
  EXPECT_THROW(p.validate(), InvalidArgument);
  const DenseGrid g = testing::random_world(3, {12, 10, 8});
  const auto s = testing::random_free_cell(g, 1);
  ASSERT_TRUE(s);
  HarmonicField f;
  EXPECT_THROW(solve_harmonic(g, *s, p, f), InvalidArgument);
  p.neumann = NeumannForm::kFace;
  EXPECT_NO_THROW(p.validate());
  p.multigrid.cg.smoothing = 0;  // an unsmoothed cycle is singular
  EXPECT_THROW(p.validate(), InvalidArgument);
  p.multigrid.cg.smoothing = 2;
  p.multigrid.cg.smoother_omega = 2.0;
  EXPECT_THROW(p.validate(), InvalidArgument);
  EXPECT_EQ(parse_krylov("cg"), Krylov::kCg);
  EXPECT_THROW(parse_krylov("minres"), InvalidArgument);
}

}  // namespace
}  // namespace harmex::field
