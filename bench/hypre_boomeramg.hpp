// hypre's BoomerAMG on our discrete system (issue 16, item 4): an algebraic multigrid from
// outside the project, as an anchor beside ours in bench/solvers.cpp. It solves exactly the
// rows field::detail::build_operator assembles, Eq. (8) times its weight sum with the Eq.
// (9) mirror weights, d_i x_i - sum_j w_ij x_j = b_i: a non-symmetric M-matrix, so
// BoomerAMG runs as a solver and as the preconditioner of GMRES (not of CG).
//
// Debian's hypre is built with MPI (no OpenMP): HypreSession starts MPI and hypre once per
// program, and every matrix lives on one rank (MPI_COMM_SELF), so hypre runs one thread.
// Bench only: the library never links hypre.
#pragma once

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <Eigen/Core>
#include <chrono>
#include <numeric>
#include <vector>

#include "field/operator.hpp"

namespace harmex::bench {

/// MPI_Init + HYPRE_Init for the program's lifetime (a singleton MPI run: no mpirun needed).
class HypreSession {
 public:
  HypreSession(int* argc, char*** argv) {
    MPI_Init(argc, argv);
    HYPRE_Init();
  }
  ~HypreSession() {
    HYPRE_Finalize();
    MPI_Finalize();
  }
  HypreSession(const HypreSession&) = delete;
  HypreSession& operator=(const HypreSession&) = delete;
};

enum class HypreMethod {
  kBoomerAmg,       ///< BoomerAMG V-cycles as the solver
  kBoomerAmgGmres,  ///< restarted GMRES, one BoomerAMG V-cycle as its preconditioner
};

// BoomerAMG's settings: hypre's defaults (HMIS coarsening, extended+i interpolation, l1
// hybrid Gauss-Seidel smoothing, V(1,1)) with the changes hypre's manual suggests for 3D
// and for less operator complexity. Measured on geb079 at coarsening 0 (756,705 unknowns,
// one thread, a loaded machine), the defaults took 6-10 s a solve (operator complexity
// 3.9, setup 80 % of the time), these 2.4-3.9 s; PMIS, theta 0.25 and l1 symmetric
// Gauss-Seidel were slower, two aggressive levels the same within the noise.
struct HypreParams {
  HypreMethod method = HypreMethod::kBoomerAmg;
  double tolerance = 1e-6;  ///< hypre's own stop: ||b - A x|| / ||b|| (2-norm)
  int max_iterations = 200;
  double strong_threshold = 0.5;  ///< for 3D (the default 0.25 suits 2D)
  int aggressive_levels = 1;      ///< aggressive coarsening on the finest level
  int interp_max_elements = 4;    ///< interpolation truncated to 4 entries per row
  int gmres_restart = 20;         ///< as ours (MultigridParams::gmres_restart)
};

struct HypreRun {
  Eigen::VectorXd x;  ///< the solution, in unknown order
  int iterations = 0;
  double setup_s = 0.0;    ///< IJ assembly and BoomerAMG (plus GMRES) setup
  double solve_s = 0.0;    ///< the iterations
  double hypre_rel = 0.0;  ///< the final relative residual as hypre reports it
  bool converged = false;
};

namespace hypre_detail {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The CSR rows as a ParCSR matrix on one rank: the diagonal first, then -w_ij.
inline HYPRE_IJMatrix assemble(const field::detail::Csr& a) {
  HYPRE_IJMatrix m;
  HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, a.n - 1, 0, a.n - 1, &m);
  HYPRE_IJMatrixSetObjectType(m, HYPRE_PARCSR);
  std::vector<HYPRE_Int> sizes(a.n);
  for (int i = 0; i < a.n; ++i) sizes[i] = a.ptr[i + 1] - a.ptr[i] + 1;
  HYPRE_IJMatrixSetRowSizes(m, sizes.data());
  HYPRE_IJMatrixInitialize(m);
  std::vector<HYPRE_BigInt> rows(a.n), cols;
  std::vector<double> vals;
  cols.reserve(a.col.size() + a.n);
  vals.reserve(a.col.size() + a.n);
  for (int i = 0; i < a.n; ++i) {
    rows[i] = i;
    cols.push_back(i);
    vals.push_back(a.diag[i]);
    for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
      cols.push_back(a.col[k]);
      vals.push_back(-a.w[k]);
    }
  }
  HYPRE_Int n = a.n;
  HYPRE_IJMatrixSetValues(m, n, sizes.data(), rows.data(), cols.data(), vals.data());
  HYPRE_IJMatrixAssemble(m);
  return m;
}

inline HYPRE_IJVector vector(int n, const double* values) {
  HYPRE_IJVector v;
  HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &v);
  HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR);
  HYPRE_IJVectorInitialize(v);
  std::vector<HYPRE_BigInt> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  HYPRE_IJVectorSetValues(v, n, idx.data(), values);
  HYPRE_IJVectorAssemble(v);
  return v;
}

// BoomerAMG as HypreParams sets it; as a preconditioner, one V-cycle.
inline HYPRE_Solver make_amg(const HypreParams& p, bool preconditioner) {
  HYPRE_Solver amg;
  HYPRE_BoomerAMGCreate(&amg);
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  HYPRE_BoomerAMGSetStrongThreshold(amg, p.strong_threshold);
  HYPRE_BoomerAMGSetAggNumLevels(amg, p.aggressive_levels);
  HYPRE_BoomerAMGSetPMaxElmts(amg, p.interp_max_elements);
  HYPRE_BoomerAMGSetTol(amg, preconditioner ? 0.0 : p.tolerance);
  HYPRE_BoomerAMGSetMaxIter(amg, preconditioner ? 1 : p.max_iterations);
  return amg;
}

}  // namespace hypre_detail

/// Solves op's system from x = 0 to p.tolerance; times include the IJ assembly.
inline HypreRun solve_with_hypre(const field::detail::DomainOperator& op, const HypreParams& p) {
  using namespace hypre_detail;
  const auto t0 = std::chrono::steady_clock::now();
  const int n = op.a.n;
  HYPRE_IJMatrix a = assemble(op.a);
  const std::vector<double> zero(n, 0.0);
  HYPRE_IJVector b = vector(n, op.rhs.data());
  HYPRE_IJVector x = vector(n, zero.data());
  HYPRE_ParCSRMatrix pa;
  HYPRE_ParVector pb, px;
  HYPRE_IJMatrixGetObject(a, reinterpret_cast<void**>(&pa));
  HYPRE_IJVectorGetObject(b, reinterpret_cast<void**>(&pb));
  HYPRE_IJVectorGetObject(x, reinterpret_cast<void**>(&px));

  HypreRun run;
  HYPRE_Int iterations = 0;
  const bool gmres = p.method == HypreMethod::kBoomerAmgGmres;
  HYPRE_Solver amg = make_amg(p, gmres);
  HYPRE_Solver krylov = nullptr;
  if (gmres) {
    HYPRE_ParCSRGMRESCreate(MPI_COMM_SELF, &krylov);
    HYPRE_GMRESSetKDim(krylov, p.gmres_restart);
    HYPRE_GMRESSetTol(krylov, p.tolerance);
    HYPRE_GMRESSetMaxIter(krylov, p.max_iterations);
    HYPRE_GMRESSetPrintLevel(krylov, 0);
    HYPRE_ParCSRGMRESSetPrecond(krylov, HYPRE_BoomerAMGSolve, HYPRE_BoomerAMGSetup, amg);
    HYPRE_ParCSRGMRESSetup(krylov, pa, pb, px);
  } else {
    HYPRE_BoomerAMGSetup(amg, pa, pb, px);
  }
  run.setup_s = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  if (gmres) {
    HYPRE_ParCSRGMRESSolve(krylov, pa, pb, px);
    HYPRE_GMRESGetNumIterations(krylov, &iterations);
    HYPRE_GMRESGetFinalRelativeResidualNorm(krylov, &run.hypre_rel);
  } else {
    HYPRE_BoomerAMGSolve(amg, pa, pb, px);
    HYPRE_BoomerAMGGetNumIterations(amg, &iterations);
    HYPRE_BoomerAMGGetFinalRelativeResidualNorm(amg, &run.hypre_rel);
  }
  run.iterations = iterations;
  run.converged = run.hypre_rel <= p.tolerance;
  run.x.resize(n);
  std::vector<HYPRE_BigInt> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  HYPRE_IJVectorGetValues(x, n, idx.data(), run.x.data());
  run.solve_s = seconds_since(t1);

  if (krylov) HYPRE_ParCSRGMRESDestroy(krylov);
  HYPRE_BoomerAMGDestroy(amg);
  HYPRE_IJVectorDestroy(x);
  HYPRE_IJVectorDestroy(b);
  HYPRE_IJMatrixDestroy(a);
  return run;
}

}  // namespace harmex::bench
