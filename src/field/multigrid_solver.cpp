// The multigrid solve: V-cycles alone by default (handing over to GMRES when a cycle stops
// contracting), GMRES (restarted, right-preconditioned by one V-cycle), Eigen's BiCGStab, or
// under the face form conjugate gradients (conjugate_gradient.cpp, GMRES if CG stalls).
//
// Why not CG under Eq. (9): the mirrored Neumann stencil is non-symmetric (Eq. (9) weighs a
// wall cell's neighbour 2, that neighbour weighs it back 1), so CG's optimality and even its
// convergence are lost; SolverParams::validate refuses the pair. Right preconditioning keeps
// the true residual ||b - A x|| the quantity the Krylov method minimises (GMRES) or tracks
// (BiCGStab), so the stop test means the same as for the other solvers. Where the V-cycle
// leaves a few slow, localised modes (dead-end pockets behind narrow channels, a chain of
// 1-cell doorways) GMRES removes them in a few iterations at one cycle each, so V-cycles
// alone hand over to GMRES when a cycle contracts less than switch_to_krylov_above; where the
// cycle contracts well (the room, geb079) GMRES's extra product and orthogonalisation per
// cycle cost more than they save. BiCGStab needs two cycles per iteration and Eigen's broke
// down on geb079 (it falls back to GMRES).
#include <Eigen/IterativeLinearSolvers>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "field/multigrid.hpp"
#include "field/solvers.hpp"

namespace harmex::field::detail {
class MatrixFreeOperator;
class MultigridPreconditioner;
}  // namespace harmex::field::detail

namespace Eigen::internal {
template <>
struct traits<harmex::field::detail::MatrixFreeOperator>
    : public Eigen::internal::traits<Eigen::SparseMatrix<double>> {};
}  // namespace Eigen::internal

namespace harmex::field::detail {

// A matrix-free wrapper Eigen's iterative solvers accept (Eigen's documented pattern), that
// counts the entries its products touch.
class MatrixFreeOperator : public Eigen::EigenBase<MatrixFreeOperator> {
 public:
  using Scalar = double;
  using RealScalar = double;
  using StorageIndex = int;
  enum {
    ColsAtCompileTime = Eigen::Dynamic,
    MaxColsAtCompileTime = Eigen::Dynamic,
    IsRowMajor = false
  };

  MatrixFreeOperator(const Csr& a, double& entries) : a_(&a), entries_(&entries) {}
  Eigen::Index rows() const { return a_->n; }
  Eigen::Index cols() const { return a_->n; }

  template <typename Rhs>
  Eigen::Product<MatrixFreeOperator, Rhs, Eigen::AliasFreeProduct> operator*(
      const Eigen::MatrixBase<Rhs>& x) const {
    return Eigen::Product<MatrixFreeOperator, Rhs, Eigen::AliasFreeProduct>(*this, x.derived());
  }

  /// dst += alpha * A x, without temporaries.
  template <typename Dest>
  void apply_add(const Eigen::Ref<const Eigen::VectorXd>& x, Dest& dst, double alpha) const {
    const Csr& a = *a_;
    const int* ptr = a.ptr.data();
    const int* col = a.col.data();
    const double* w = a.w.data();
#pragma omp parallel for schedule(static) if (a.n >= kParallelMinRows)
    for (int i = 0; i < a.n; ++i) {
      double s = a.diag[i] * x[i];
      for (int k = ptr[i]; k < ptr[i + 1]; ++k) s -= w[k] * x[col[k]];
      dst.coeffRef(i) += alpha * s;
    }
    *entries_ += a.entries();
  }

 private:
  const Csr* a_;
  double* entries_;
};

// One V-cycle from a zero guess, as Eigen's preconditioner concept wants it.
class MultigridPreconditioner {
 public:
  MultigridPreconditioner() = default;
  void set(const Multigrid* mg, double* entries) {
    mg_ = mg;
    entries_ = entries;
  }
  template <typename M>
  MultigridPreconditioner& analyzePattern(const M&) {
    return *this;
  }
  template <typename M>
  MultigridPreconditioner& factorize(const M&) {
    return *this;
  }
  template <typename M>
  MultigridPreconditioner& compute(const M&) {
    return *this;
  }
  template <typename Rhs>
  Eigen::VectorXd solve(const Rhs& b) const {
    const Eigen::VectorXd bb = b;
    Eigen::VectorXd x(bb.size());
    mg_->precondition(bb, x, *entries_);
    ++applications_;
    return x;
  }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
  /// V-cycles applied so far (Eigen's iteration count resets on a BiCGStab restart).
  int applications() const { return applications_; }

 private:
  const Multigrid* mg_ = nullptr;
  double* entries_ = nullptr;
  mutable int applications_ = 0;
};

}  // namespace harmex::field::detail

namespace Eigen::internal {
template <typename Rhs>
struct generic_product_impl<harmex::field::detail::MatrixFreeOperator, Rhs, SparseShape, DenseShape,
                            GemvProduct>
    : generic_product_impl_base<
          harmex::field::detail::MatrixFreeOperator, Rhs,
          generic_product_impl<harmex::field::detail::MatrixFreeOperator, Rhs>> {
  using Scalar = typename Product<harmex::field::detail::MatrixFreeOperator, Rhs>::Scalar;
  template <typename Dest>
  static void scaleAndAddTo(Dest& dst, const harmex::field::detail::MatrixFreeOperator& lhs,
                            const Rhs& rhs, const Scalar& alpha) {
    lhs.apply_add(rhs, dst, alpha);
  }
};
}  // namespace Eigen::internal

namespace harmex::field::detail {

namespace {

// BiCGStab from x; returns the iterations used. Stops on Eigen's recursive residual, then
// re-checks the true residual and restarts if the two drifted apart. (Eigen's solver
// allocates its own vectors: BiCGStab is not the default.)
int bicgstab(const DomainOperator& op, const Multigrid& mg, double tol, int max_iterations, Vec x,
             Vec r, double& entries, double& true_rel, double& last_change) {
  MatrixFreeOperator a(op.a, entries);
  Eigen::BiCGSTAB<MatrixFreeOperator, MultigridPreconditioner> solver;
  solver.preconditioner().set(&mg, &entries);
  solver.compute(a);
  int used = 0;
  for (int attempt = 0; attempt < 4 && used < max_iterations; ++attempt) {
    solver.setTolerance(tol);
    solver.setMaxIterations(max_iterations - used);
    const Eigen::VectorXd before = x;
    const int apps_before = solver.preconditioner().applications();
    const Eigen::VectorXd next = solver.solveWithGuess(op.b(), before);
    // Two V-cycles per iteration; counted from the cycles, as Eigen's count restarts.
    const int its = (solver.preconditioner().applications() - apps_before + 1) / 2;
    used += its;
    // Each iteration also does about 12 vector operations over the unknowns.
    entries += 12.0 * its * op.a.n;
    if (!next.allFinite()) break;
    x = next;
    if (its > 0) last_change = max_relative_change(x, before);
    true_rel = residual(op.a, op.b(), x, r) / op.b_norm;
    entries += op.a.entries();
    if (true_rel <= tol || its == 0) break;
  }
  return used;
}

// Restarted GMRES with the V-cycle as right preconditioner (Saad, Iterative Methods for
// Sparse Linear Systems, Alg. 9.5, storing the preconditioned vectors as in FGMRES). Its
// residual estimate is the true residual ||b - A x||, so the stop test means what it means
// for every other solver. Returns the iterations (V-cycles) used.
int gmres(const DomainOperator& op, const Multigrid& mg, double tol, int max_iterations,
          int restart, Vec x, Vec r, WorkspaceData& ws, double& entries, double& true_rel) {
  const int n = op.a.n;
  const double target = tol * op.b_norm;
  // r holds b - A x on entry (the caller's last check of this x).
  double beta = r.norm();
  entries += n;
  int used = 0;
  const int m_max = std::max(1, std::min(restart, max_iterations));
  // The Krylov basis and its preconditioned images grow one vector per iteration (in the
  // workspace, which keeps them for the next solve): a solve that converges in 8
  // iterations touches 8 + 8 vectors, not the restart's 2 x 20.
  if (static_cast<int>(ws.krylov_v.size()) < m_max + 1) ws.krylov_v.resize(m_max + 1);
  if (static_cast<int>(ws.krylov_z.size()) < m_max) ws.krylov_z.resize(m_max);
  const auto v = [&](int i) { return ws.krylov_v[i].view(n); };
  const auto z = [&](int i) { return ws.krylov_z[i].view(n); };
  Eigen::MatrixXd h(m_max + 1, m_max);
  Eigen::VectorXd g(m_max + 1), cs(m_max), sn(m_max);
  auto w = ws.w.view(n);
  while (beta > target && used < max_iterations) {
    const int m = std::min(m_max, max_iterations - used);
    h.setZero();
    g.setZero();
    v(0) = r / beta;
    g[0] = beta;
    int k = 0;
    for (int j = 0; j < m; ++j) {
      mg.precondition(v(j), z(j), entries);
      apply(op.a, z(j), w);
      entries += op.a.entries();
      for (int i = 0; i <= j; ++i) {  // modified Gram-Schmidt
        auto vi = v(i);
        h(i, j) = w.dot(vi);
        w -= h(i, j) * vi;
      }
      h(j + 1, j) = w.norm();
      entries += (2.0 * (j + 1) + 3.0) * n;
      const bool breakdown = !(h(j + 1, j) > 0.0);  // the Krylov space is invariant
      if (!breakdown) v(j + 1) = w / h(j + 1, j);
      for (int i = 0; i < j; ++i) {  // earlier Givens rotations
        const double t = cs[i] * h(i, j) + sn[i] * h(i + 1, j);
        h(i + 1, j) = -sn[i] * h(i, j) + cs[i] * h(i + 1, j);
        h(i, j) = t;
      }
      const double d = std::hypot(h(j, j), h(j + 1, j));
      cs[j] = d > 0.0 ? h(j, j) / d : 1.0;
      sn[j] = d > 0.0 ? h(j + 1, j) / d : 0.0;
      h(j, j) = d;
      h(j + 1, j) = 0.0;
      g[j + 1] = -sn[j] * g[j];
      g[j] = cs[j] * g[j];
      ++used;
      k = j + 1;
      if (std::abs(g[j + 1]) <= target || breakdown) break;
    }
    const Eigen::VectorXd y = h.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
    for (int i = 0; i < k; ++i) x += y[i] * z(i);
    entries += static_cast<double>(k) * n;
    // The true residual, not GMRES's estimate: the stop test and the reported residual.
    beta = residual(op.a, op.b(), x, r);
    entries += op.a.entries();
    if (!std::isfinite(beta)) break;
  }
  true_rel = beta / op.b_norm;
  return used;
}

}  // namespace

SolverRun run_multigrid(const DomainOperator& op, const SolverParams& params, double initial_rel,
                        Vec x, Vec r, WorkspaceData& ws) {
  SolverRun run;
  const int max_it = default_max_iterations(params);
  const double tol = params.tolerance;
  double rel = initial_rel;
  run.entries += op.a.entries();  // the caller's residual check of the starting x
  run.check_entries += op.a.entries();
  run.final_rel = rel;
  if (rel <= tol || !std::isfinite(rel)) {
    // A warm start that already meets the target (the same map re-solved) needs no
    // hierarchy: building one would cost more than the check.
    run.status = rel <= tol ? SolveStatus::kConverged : SolveStatus::kBreakdown;
    if (!std::isfinite(rel)) run.message = "multigrid: the starting field has NaN";
    return run;
  }
  const auto t0 = std::chrono::steady_clock::now();
  Multigrid& mg = ws.mg;
  mg.build(op, params.multigrid, run.setup_entries);
  run.setup_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.entries += run.setup_entries;
  run.levels = mg.levels();

  bool use_krylov = params.multigrid.krylov != Krylov::kNone;
  // Eq. (10) is not tracked per cycle: solve_dirichlet measures it with one Gauss-Seidel
  // sweep on the returned field, the same way for every solver but the paper's.
  auto previous = ws.previous.view(op.a.n);
  while (!use_krylov && rel > tol && run.iterations < max_it) {
    previous = x;  // restored if the cycle breaks down
    const double before = rel;
    rel = mg.correct(op.b(), r, x, run.entries) / op.b_norm;
    ++run.iterations;
    run.entries += op.a.n;  // the copy (correct() counted the residual)
    if (!std::isfinite(rel)) {
      x = previous;
      run.final_rel = std::numeric_limits<double>::quiet_NaN();
      run.status = SolveStatus::kBreakdown;
      run.message = "multigrid: the residual became NaN or infinite";
      return run;
    }
    if (rel > params.multigrid.switch_to_krylov_above * before && rel > tol) {
      use_krylov = true;
      run.message = "multigrid: a V-cycle contracted only " + std::to_string(rel / before) +
                    "; GMRES took over";
    }
  }
  if (use_krylov && rel > tol && run.iterations < max_it) {
    double true_rel = rel;
    if (params.multigrid.krylov == Krylov::kCg) {
      assert(op.a.symmetric && mg.symmetric_cycle());
      run.iterations +=
          conjugate_gradient(op, mg, tol, max_it - run.iterations, x, r, ws, run.entries, true_rel);
      if (std::isfinite(true_rel) && true_rel > tol && run.iterations < max_it) {
        // CG stopped short of the target with iterations left (a breakdown, or restarts
        // used up): GMRES goes on from its x and residual with the same cycle.
        run.message = "multigrid: CG stalled at " + std::to_string(true_rel) + "; GMRES took over";
      }
    } else if (params.multigrid.krylov == Krylov::kBiCGStab) {
      run.iterations += bicgstab(op, mg, tol, max_it - run.iterations, x, r, run.entries, true_rel,
                                 run.last_change);
      if (true_rel > tol) {
        residual(op.a, op.b(), x, r);  // GMRES starts from the residual of BiCGStab's x
        run.entries += op.a.entries();
      }
    }
    if (true_rel > tol && run.iterations < max_it) {
      // GMRES (also after a BiCGStab breakdown, from its last finite iterate).
      run.iterations += gmres(op, mg, tol, max_it - run.iterations, params.multigrid.gmres_restart,
                              x, r, ws, run.entries, true_rel);
    }
    rel = true_rel;
  }
  run.final_rel = rel;  // b - A x of the returned x (NaN: solve_dirichlet recomputes)
  if (!std::isfinite(rel)) {
    run.status = SolveStatus::kBreakdown;
    run.message = "multigrid: the Krylov iteration broke down (the residual became NaN)";
  } else if (rel <= tol) {
    run.status = SolveStatus::kConverged;
  } else {
    run.status = SolveStatus::kMaxIterations;
  }
  return run;
}

}  // namespace harmex::field::detail
