// The screened field of the gain-field planner (docs: "A screened gain field"): the
// modified Helmholtz equation (Laplacian - kappa^2) phi = 0 over the domain a HarmonicField
// describes, Dirichlet cells holding their phi (a frontier cluster's gain), walls zero
// Neumann in either wall form (neumann_form.hpp). Discretised as Eq. (8) with the screening
// term, row i of an interior cell reads
//   (d_i + kappa^2 h^2) phi_i - sum_j w_ij phi_j = b_i,
// with field::face_weights' w_ij, d_i their sum and Dirichlet neighbours in b_i. The matrix
// is a strictly diagonally dominant M-matrix, so the solution is unique and positive where
// the Dirichlet values are, and it obeys a strict discrete maximum principle: a positive
// interior phi_i = sum_j w_ij phi_j / (d_i + kappa^2 h^2) is below its largest neighbour's
// value, so an interior cell is never a maximum and every ascent ends on a Dirichlet cell.
//
// phi falls like exp(-kappa d) away from the Dirichlet cells (Varadhan), so it spans
// hundreds of orders of magnitude and a residual measured against ||b|| says nothing about
// the small values an ascent from a far sensor reads. The stop rule is therefore local and
// relative: every interior cell whose value is at least relevance_ratio times the reference
// cell's (the sensor: an ascent from it only visits larger values) must satisfy its row to
// local_tolerance of its diagonal term. The multigrid cycle's arithmetic is local (sweeps,
// piece sums, interpolation), so it keeps small values to their own relative precision; only
// its coarsest direct solve mixes magnitudes, which sets a floor near 1e-30 of the largest
// value (the caller asks phi_reference > floor before it trusts the field).
#pragma once

#include <string>

#include "harmex/field/harmonic_field.hpp"
#include "harmex/field/neumann_form.hpp"
#include "harmex/field/solve_summary.hpp"
#include "harmex/field/solver_params.hpp"
#include "harmex/field/solver_workspace.hpp"

namespace harmex::field {

struct ScreenedSolveParams {
  /// kappa: phi decays like exp(-kappa_per_m x metres); > 0 (at 0 the operator is Laplace's
  /// and the maximum principle is no longer strict).
  double kappa_per_m = 1.0;
  NeumannForm neumann = NeumannForm::kMirror;
  /// The cycle (its krylov must be kNone: a Krylov method's global inner products would
  /// lose the small values' precision). The defaults are the exploration solve's.
  MultigridParams multigrid;
  /// Stop when |r_i| <= local_tolerance (d_i + kappa^2 h^2) phi_i at every checked cell.
  double local_tolerance = 1e-6;
  /// Cells checked: phi_i >= relevance_ratio * phi_reference; in (0, 1].
  double relevance_ratio = 1e-6;
  int max_cycles = 100;  ///< stop with kMaxIterations after this many cycles
  /// OpenMP threads; 0: one below 250,000 unknowns (see SolverParams::threads), else
  /// OpenMP's default.
  int threads = 0;

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

/// Solves the screened problem the field describes (interior cells are the unknowns, their
/// phi overwritten; started from 0). `reference` is the cell whose value sets which cells
/// the stop rule checks (an interior cell; a Dirichlet reference checks every cell).
/// The summary's relative_residual is the worst local one over the checked cells,
/// |r_i| / ((d_i + kappa^2 h^2) phi_i); iterations are cycles. kConverged when it meets
/// local_tolerance, kMaxIterations after max_cycles, kBreakdown on a NaN. Throws
/// InvalidArgument for bad params or a reference outside the field.
SolveSummary solve_screened(HarmonicField& field, const ScreenedSolveParams& params,
                            const map::CellIndex& reference, SolverWorkspace* workspace = nullptr);

/// The local residual of the screened row at interior cell c, relative to its diagonal term
/// (the quantity the stop rule bounds), computed from the field's values by face_weights:
/// |(d + kappa^2 h^2) phi_c - sum_j w_j phi_j| / ((d + kappa^2 h^2) |phi_c|). Infinite for
/// phi_c = 0 with a non-zero row; throws InvalidArgument if c is not an interior cell.
double screened_local_residual(const HarmonicField& field, double kappa_per_m, NeumannForm form,
                               const map::CellIndex& c);

}  // namespace harmex::field
