// Parameters of the harmonic-field solvers (paper section IV-C). Every solver computes the
// same discrete field: Eq. (8) (Eq. (7) in 2D) at each free cell, with the walls of
// SolverParams::neumann (the mirrored Neumann values of Eq. (9) by default), phi = 0 at
// frontier cells (Eq. (3)) and phi = 1 at the sensor cell. They differ only in how fast
// they get there.
#pragma once

#include <string>

#include "harmex/field/neumann_form.hpp"

namespace harmex::field {

/// The iterative method.
enum class SolverType {
  kGaussSeidel,  ///< the paper's lexicographic Gauss-Seidel: the baseline of every speed figure
  kSor,          ///< red-black successive over-relaxation, parallel over cores (OpenMP)
  kMultigrid,    ///< geometric multigrid on the masked domain (the default)
};

/// "gauss-seidel", "sor", "multigrid".
const char* to_string(SolverType type);
/// Parses the names to_string writes; throws InvalidArgument for anything else.
SolverType parse_solver_type(const std::string& name);

/// When an iterative method stops.
enum class StopRule {
  kAuto,              ///< gauss-seidel: the paper's Eq. (10) rule; sor, multigrid: the residual
  kRelativeResidual,  ///< ||b - A phi|| / ||b|| <= tolerance (equal-accuracy comparisons)
  kMaxRelativeChange  ///< Eq. (10): max_i |phi_i^k - phi_i^(k-1)| / |phi_i^(k-1)| below
                      ///< max_relative_change; for gauss-seidel and sor only
};

const char* to_string(StopRule rule);

/// Krylov acceleration of the multigrid cycle. The mirrored Neumann stencil is not symmetric
/// (a wall-side cell weighs its one neighbour twice, Eq. (9)), so conjugate gradients do not
/// apply there; GMRES and BiCGStab, with the V-cycle as right preconditioner, do. The face
/// form's matrix is symmetric: CG applies, with a symmetric cycle.
enum class Krylov {
  /// V-cycles alone, switching to GMRES if a cycle stops contracting (the default): measured
  /// on the test worlds (random worlds, 1-cell combs, the winding corridor, the 51^3 room,
  /// geb079 at coarsening 1 and 2) it took fewer work units than GMRES on every one, 10-35 %
  /// fewer (GMRES pays an extra product and the orthogonalisation per cycle), and on the
  /// combs and corridor the switch hands the slow modes to GMRES after a few cycles.
  kNone,
  kGmres,     ///< restarted GMRES, one V-cycle per iteration
  kBiCGStab,  ///< Eigen's BiCGStab, two V-cycles per iteration (GMRES after a breakdown)
  /// Conjugate gradients, one symmetric cycle per iteration (SymmetricCycleParams). Needs a
  /// symmetric matrix, so neumann = kFace: with the mirror of Eq. (9) SolverParams::validate
  /// refuses it (rather than quietly running GMRES). Not the face form's default: to 1e-6
  /// and 1e-10 on the room, geb079, three random worlds, the combs and the corridor,
  /// V-cycles alone took fewer work units on all but the 3D comb to 1e-10 (112 against 117;
  /// room 47 against 34, geb079 67 against 48 to 1e-6) and about the same time (room 6.9
  /// against 7.0 ms, geb079 59 against 59 ms to 1e-6, 88 against 92 ms to 1e-10, its setup
  /// being cheaper): the symmetric cycle contracts less than the tuned V(1,2) one, and CG
  /// adds a product and six vector operations per cycle.
  kCg,
};

/// "none", "gmres", "bicgstab", "cg".
const char* to_string(Krylov krylov);
/// Parses the names to_string writes; throws InvalidArgument for anything else.
Krylov parse_krylov(const std::string& name);

/// The symmetric cycle conjugate gradients precondition with (krylov = kCg): CG needs the
/// preconditioner symmetric positive definite, so the restriction is the prolongation's
/// transpose and the sweeps after the coarse correction are the sweeps before, backwards.
/// Its own defaults, measured with CG to 1e-6 and 1e-10 (the stationary cycle's do not
/// carry over): piecewise-constant interpolation, whose transpose is the sum restriction the
/// coarse rows are built for (linear interpolation with its transpose: room 63 work units
/// against 47, geb079 76 against 67 to 1e-6); two sweeps each side (one: 62 and 78; three:
/// 59 and 74, and more than two on 7 of the 8 worlds); omega 1 (1.3 took fewer on none of
/// the 8, more on 3). One sweep each side is weak for a reason: the cycle's spectrum is that
/// of its cyclic permutation, where the last half-sweep after the correction meets the first
/// one before it, the same colour, relaxed twice in a row (measured on the room with linear
/// interpolation, the preconditioned matrix's condition number is 2.1 with one sweep each
/// side, 1.4 with two).
struct SymmetricCycleParams {
  int smoothing = 2;            ///< red-black sweeps before the coarse correction, black-red after
  double smoother_omega = 1.0;  ///< relaxation factor of those sweeps, in (0, 2)
  bool linear_interpolation = false;  ///< linear P and R = P^T instead of the constant P

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

/// The multigrid cycle (see src/field/multigrid.hpp for the construction).
struct MultigridParams {
  int pre_smoothing = 1;  ///< red-black Gauss-Seidel sweeps before the coarse correction
  /// ... and after it. V(1,2) rather than V(1,1): measured with V-cycles alone to 1e-6, it
  /// took fewer work units on the combs, the corridor, 6 of 8 random worlds and geb079 (60
  /// against 63, 9 cycles against 12, about 10 % less time), more on the room (47 against
  /// 43, the same time).
  int post_smoothing = 2;
  /// Relaxation factor of the red-black smoother (1: Gauss-Seidel). Red-black Gauss-Seidel
  /// smooths the 3D 7-point stencil poorly (about 0.45 per sweep); over-relaxing helps:
  /// measured per V(1,1) cycle, 0.26 -> 0.20 on the room and 0.50 -> 0.45 on geb079 going
  /// from 1.2 to 1.3.
  double smoother_omega = 1.3;
  /// Visits of level l + 1 per coarse correction of level l, for l >= 1: 1 a V-cycle, 2 a
  /// W-cycle below level 1. Level 1 is visited once per cycle: a second visit there costs
  /// about a sixth of a sweep more per cycle, which measured no faster (room 44 units against
  /// 39, geb079 49 against 53). W below level 1, measured to 1e-6: room 6 cycles and 39
  /// units against 7 and 43, geb079 8 and 53 against 9 and 56, about the same time (coarse
  /// levels sweep slower per entry than the finest).
  int cycle_index = 2;
  int max_levels = 40;  ///< including the finest
  /// Coarsen until a level has at most this many unknowns (solved by dense LU, whose n^3 / 3
  /// factorisation is part of the setup: small keeps it a fraction of a fine sweep).
  int coarsest_max_cells = 64;
  /// Linear (rather than piecewise-constant) interpolation of the coarse correction.
  bool linear_interpolation = true;
  Krylov krylov = Krylov::kNone;
  /// With krylov = kCg the cycle is this one (pre_ and post_smoothing, smoother_omega and
  /// linear_interpolation above are the other cycle's).
  SymmetricCycleParams cg;
  int gmres_restart = 20;  ///< Krylov vectors kept before GMRES restarts
  /// With krylov = kNone: a V-cycle that reduces the residual by less than this factor hands
  /// the rest of the solve to GMRES (robustness on awkward maps); 1 disables the switch.
  double switch_to_krylov_above = 0.5;

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

struct SolverParams {
  SolverType type = SolverType::kMultigrid;
  /// The wall form every solver (and the flux streamline) uses: kMirror, the paper's
  /// Eq. (9) (the default; Table I and every speed figure), or kFace, zero flux through the
  /// wall face (the wall half a cell further out, a symmetric matrix: krylov = kCg applies).
  /// The face form is another discrete problem, and an easier one: measured to 1e-6, the
  /// default multigrid took 34 work units against 39 on the room and 48 against 53 on
  /// geb079, Gauss-Seidel 1509 sweeps against 1705 on the room.
  NeumannForm neumann = NeumannForm::kMirror;
  StopRule stop_rule = StopRule::kAuto;
  /// Relative residual target ||b - A phi|| / ||b|| (the system in unknown cells only).
  double tolerance = 1e-6;
  /// Eq. (10) threshold epsilon_t, the paper's 1e-4 (the gauss-seidel default stop).
  double max_relative_change = 1e-4;
  /// Sweeps (gauss-seidel, sor) or cycles / BiCGStab iterations (multigrid); 0: 2,000,000
  /// sweeps or 200 cycles.
  int max_iterations = 0;
  /// SOR relaxation factor in (0, 2); 0: chosen from the domain's size (see sor.cpp).
  double sor_omega = 0.0;
  /// OpenMP threads for sor and multigrid; 0: automatic (one thread below
  /// parallel_min_unknowns, OpenMP's default above). gauss-seidel is always serial.
  int threads = 0;
  /// With threads = 0, a system with fewer unknowns than this is solved on one thread. A
  /// multigrid cycle enters dozens of short parallel loops (every level, every colour); below
  /// a few hundred thousand unknowns each loop lasts tens of microseconds, less than OpenMP's
  /// fork and barrier, and on a loaded machine (a simulator's worker threads, other jobs) a
  /// barrier waits for a descheduled thread for milliseconds: measured on the 51^3 room with
  /// one core busy, 2 threads took 0.3-0.8 s per solve where 1 took 0.03-0.13 s.
  int parallel_min_unknowns = 250000;
  MultigridParams multigrid;

  /// Throws InvalidArgument naming the field.
  void validate() const;
  /// The stop rule this solver uses once kAuto is resolved.
  StopRule effective_stop_rule() const;
};

}  // namespace harmex::field
