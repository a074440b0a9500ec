// Conjugate gradients preconditioned by one symmetric multigrid cycle (the face form's
// Krylov method; the mirror of Eq. (9) is not symmetric: there GMRES applies, and
// SolverParams::validate refuses CG).
//
// Why CG needs the symmetric cycle: CG minimises the error in the A-norm over the Krylov
// space of M^-1 A, which needs M^-1 symmetric positive definite. The cycle is symmetric when
// every level is (the face form and its symmetrised coarse levels), the restriction is the
// prolongation's transpose and the post-smoothing is the pre-smoothing's adjoint (the same
// sweeps with the colours reversed); over-relaxed red-black sweeps with omega in (0, 2)
// keep it positive definite. CG then pays one cycle, one product and six vector operations
// (two inner products, three updates, a norm) per iteration and keeps three vectors, where
// GMRES keeps two per iteration and orthogonalises against all of them.
//
// Stopping: CG updates its residual recursively (r -= alpha A p), which drifts from
// b - A x by about machine precision times the condition number; at 1e-10 that can matter,
// so when the recursive residual meets the target the true one is computed, and CG
// restarts from it if it does not (the stop test and the reported residual are the true
// b - A x, as for every other solver).
#include <cmath>

#include "field/solvers.hpp"

namespace harmex::field::detail {

namespace {

// Restarts from the true residual when the recursive one drifted: a few at most (each
// costs a product and restarts the Krylov space).
constexpr int kMaxRestarts = 4;

// One CG run from x with r = b - A x on entry, until the recursive residual meets target
// or max_iterations; returns the iterations used. r is left as the recursive residual.
int cg_run(const Csr& a, const Multigrid& mg, double target, int max_iterations, Vec x, Vec r,
           Vec p, Vec z, Vec q, double& entries) {
  const double n = a.n;
  mg.precondition(r, z, entries);
  p = z;
  double rz = r.dot(z);
  entries += 2.0 * n;
  int used = 0;
  while (used < max_iterations) {
    apply(a, p, q);
    const double pq = p.dot(q);
    entries += a.entries() + n;
    if (!(pq > 0.0) || !std::isfinite(rz)) break;  // lost positive definiteness: a breakdown
    const double alpha = rz / pq;
    x += alpha * p;
    r -= alpha * q;
    const double rr = r.norm();
    entries += 3.0 * n;
    ++used;
    if (rr <= target || !std::isfinite(rr) || used == max_iterations) break;
    mg.precondition(r, z, entries);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
    entries += 2.0 * n;
  }
  return used;
}

}  // namespace

int conjugate_gradient(const DomainOperator& op, const Multigrid& mg, double tol,
                       int max_iterations, Vec x, Vec r, WorkspaceData& ws, double& entries,
                       double& true_rel) {
  const int n = op.a.n;
  const double target = tol * op.b_norm;
  auto p = ws.cg_p.view(n);
  auto z = ws.cg_z.view(n);
  auto q = ws.w.view(n);
  // r holds b - A x on entry (the caller's last check of this x).
  double norm = r.norm();
  entries += n;
  int used = 0;
  for (int attempt = 0; attempt <= kMaxRestarts && norm > target && used < max_iterations;
       ++attempt) {
    const int its = cg_run(op.a, mg, target, max_iterations - used, x, r, p, z, q, entries);
    used += its;
    // The true residual, not CG's recursive one: the stop test and the reported residual.
    norm = residual(op.a, op.b(), x, r);
    entries += op.a.entries();
    if (!std::isfinite(norm) || its == 0) break;
  }
  true_rel = norm / op.b_norm;
  return used;
}

}  // namespace harmex::field::detail
