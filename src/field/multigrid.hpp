// Private: geometric multigrid on the masked domain (the default solver).
//
// Coarsening (box pieces): level l's unknowns carry integer coordinates (the cell index on
// the finest level, the block index below it); level l + 1 groups them by 2x2x2 block
// (2x2 in 2D), coordinate / 2, and splits each block into the pieces that are connected by
// level-l links inside it. So a piece never spans a wall (the two sides of a 1-cell wall stay
// apart, a pocket behind a 1-cell gap stays its own piece), Dirichlet cells are not unknowns
// (they enter as contacts), a 1-cell corridor coarsens 2:1 along its length and open space
// 8:1; every level is a box-aligned grid again, so red-black ordering by block parity is a
// valid 2-colouring on every level (pieces of one block are never linked; linked pieces sit
// in face-adjacent blocks).
//
// Coarse operator: a resistor network on the pieces (a finite-volume rediscretisation),
// built in one pass over the fine links. The fine links from piece J to piece K are in
// parallel (summed weight S, Eq. (8)'s 1, Eq. (9)'s mirrored 2 or the face form's 1 at the
// finest level), in series with the pieces themselves from their centroids to the linked
// unknowns, each a bar of length e over cross-section A (cells / extent along the axis):
//   G_JK = 1 / (e_J / A_J + 1 / S + e_K / A_K).
// Between full 2x2x2 pieces that is the 7-point stencil at twice the spacing (S = 4,
// e = 1/2, A = 4: G = 2, the sum of eight Eq. (8) rows at spacing 2h), along a 1-cell
// corridor G = 1/2, again exact; through a 1-cell doorway G stays near the doorway's own
// conductance instead of shrinking with the pieces' size (as area / centroid distance would),
// though it misses the doorway's spreading resistance (V-cycles alone then converge slowly
// on a chain of such doorways; GMRES removes the few slow modes). Dirichlet contacts per
// (axis, side) likewise, without the far side. The diagonal is the row's sum: each level is
// a diagonally dominant M-matrix whose rows sum to zero away from Dirichlet cells (a
// constant in a Neumann pocket is in its null space, as on the finest level) and, like the
// finest level, non-symmetric where Eq. (9) doubles a weight. Under the face form the network
// is symmetric on every level (the same links seen from either side); the two sums are
// averaged so it is bit for bit. The network is the finite-volume picture of the face form
// itself (a wall face carries no flux on every level), so the V-cycle contracts better with
// it than with Eq. (9) (to 1e-6: room 34 work units against 39, geb079 48 against 53, the 3D
// comb 87 against 106).
//
// Transfers: restriction sums the residual over a piece (consistent with the summed rows
// above; the transpose of the prolongation contracted worse, 0.36 against 0.26 per cycle on
// the room). Prolongation is linear along each axis (exact for affine functions on full
// blocks: with the sum restriction the orders add to 3 > 2, as cell-centred multigrid
// needs): an unknown offset by o from its piece's centroid along an axis takes, from each
// piece its links reach on that side, the share of the J-K resistance between J's centroid
// and itself, (o / A_J) G_JK (1/4 between full blocks, little across a doorway), split by
// link weight; toward a Dirichlet contact the same share toward 0 (the error vanishes
// there); toward a wall nothing (zero normal derivative). Smoother: red-black
// Gauss-Seidel (over-relaxed, see MultigridParams). Coarsest level: dense or sparse LU.
//
// The symmetric cycle (conjugate gradients' preconditioner, krylov = kCg, face form only):
// the restriction is P^T (the sum itself for the constant P it uses by default), the
// post-smoothing the pre-smoothing's adjoint (the same sweeps, black before red), every
// level symmetric and the coarsest solve exact (or forward then backward sweeps), so the
// cycle is a symmetric operator; red-black sweeps with omega in (0, 2) keep it positive
// definite. See SymmetricCycleParams for its settings.
//
// Measured (bench/solvers.cpp): a V(1,1) cycle contracts about 0.22 on the 51^3 room and
// 0.45 on geb079 (0.32 and 0.54 with smoother_omega 1.1), V(1,2) 0.12 and 0.20 on average
// over a solve to 1e-6, the default (1,2) cycle, W below level 1, 0.09 and 0.17; levels
// shrink 5-7x each. On geb079 the rate after the first cycles stays near 0.3 (0.35 with
// V-cycles), even with W at every level 0.2: slow modes in dead-end pockets.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <array>
#include <memory>
#include <vector>

#include "field/operator.hpp"
#include "harmex/field/solver_params.hpp"

namespace harmex::field::detail {

class Multigrid {
 public:
  /// An empty hierarchy; build() fills it.
  Multigrid() = default;
  /// Builds the hierarchy; adds the entries it touched to setup_entries (see the .cpp for
  /// what is counted).
  Multigrid(const DomainOperator& op, const MultigridParams& params, double& setup_entries);
  ~Multigrid();
  Multigrid(const Multigrid&) = delete;
  Multigrid& operator=(const Multigrid&) = delete;

  /// (Re)builds the hierarchy for op, reusing the arrays of an earlier build (a solver
  /// workspace keeps one Multigrid across solves). The result does not depend on what was
  /// built before.
  void build(const DomainOperator& op, const MultigridParams& params, double& setup_entries);
  /// Bytes held by the levels' arrays (capacity, not size).
  std::size_t reserved_bytes() const;

  int levels() const { return levels_in_use_; }
  const Csr& level_a(int level) const { return *levels_[level].a; }
  /// The coarse unknown each unknown of a level belongs to (empty on the coarsest).
  const std::vector<int>& pieces(int level) const { return levels_[level].agg; }
  /// Level coordinates of a level's unknowns (finest: cell index; below: block index).
  const std::vector<Eigen::Vector3i>& coords(int level) const { return *levels_[level].coord; }
  /// Prolongation from level + 1 to level in compressed rows (empty on the coarsest).
  void prolongation(int level, std::vector<int>& ptr, std::vector<int>& col,
                    std::vector<double>& w) const;

  /// One cycle on the finest level whose residual r = b - A x the caller has just computed:
  /// coarse correction from r, then pre + post smoothing sweeps (the top-level V(0, pre+post)
  /// lets the caller's convergence check reuse the residual). Leaves the new x's residual in
  /// r and returns its norm (the last half-sweep gives half of it for free, see
  /// smooth_residual). Adds entries touched.
  double correct(CVec b, Vec r, Vec x, double& entries) const;
  /// One cycle from a zero guess: x ~ A^-1 b (the Krylov preconditioner). V(pre, post); with
  /// params.krylov = kCg the symmetric cycle (see the header comment).
  void precondition(CVec b, Vec x, double& entries) const;
  /// True when precondition() is the symmetric cycle (CG's): the hierarchy was built with
  /// krylov = kCg on a symmetric operator.
  bool symmetric_cycle() const { return symmetric_cycle_; }

 private:
  struct Level {
    const Csr* a = nullptr;  // the finest level points into the operator
    Csr own;
    // The finest level points into the operator for its colours and coordinates, and has
    // no centroid (its coordinates) or cell count (1) arrays: fresh memory is not free.
    const std::vector<int>*red = nullptr, *black = nullptr;  // the two colours (parity)
    double red_entries = 0.0;  // stencil entries of the red rows (their residual pass)
    const std::vector<Eigen::Vector3i>* coord = nullptr;  // level coordinates
    std::vector<int> own_red, own_black;
    std::vector<Eigen::Vector3i> own_coord;
    Eigen::Vector3i dims{1, 1, 1};          // bounds of coord
    std::vector<Eigen::Vector3d> centroid;  // finest-cell units
    std::vector<double> cells;              // finest cells in each unknown
    Eigen::Vector3d centroid_of(int i) const {
      return centroid.empty() ? (*coord)[i].cast<double>() : centroid[i];
    }
    double cells_of(int i) const { return cells.empty() ? 1.0 : cells[i]; }
    std::vector<Eigen::Vector3i> lo, hi;  // bounding box in finest cells
    Eigen::Vector3i lo_of(int i) const { return lo.empty() ? (*coord)[i] : lo[i]; }
    Eigen::Vector3i hi_of(int i) const { return hi.empty() ? (*coord)[i] : hi[i]; }
    /// Cross-section across an axis: cells over the extent along it (finest units).
    double section(int i, int axis) const {
      return cells_of(i) / static_cast<double>(hi_of(i)[axis] - lo_of(i)[axis] + 1);
    }
    // Dirichlet contacts by unknown: slot 2 * axis + (side > 0) and the conductance in this
    // level's row.
    std::vector<int> contact_ptr;
    std::vector<int> contact_slot;
    std::vector<double> contact_g;
    // Transfer to the next coarser level (empty on the coarsest):
    std::vector<int> agg;                  // unknown -> coarse unknown
    std::vector<int> member_ptr, members;  // coarse unknown -> its unknowns
    std::vector<int> p_ptr, p_col;         // P in compressed rows, in member order
    std::vector<double> p_w;
    // P^T in compressed rows by coarse unknown (the symmetric cycle's restriction only).
    std::vector<int> pt_ptr, pt_col;
    std::vector<double> pt_w;
    mutable Buffer x, b, r;  // work vectors (x, b: this level's problem), a->n used
  };

  /// The order of the colours within a sweep: the symmetric cycle's post-smoothing runs
  /// its pre-smoothing backwards (the adjoint sweep), so the cycle is a symmetric operator.
  enum class Order { kRedBlack, kBlackRed };

  void coarsen(Level& fine, Level& coarse, double& setup_entries);
  void transpose_prolongation(Level& fine, int coarse_n, double& setup_entries);
  void smooth(const Level& l, CVec b, Vec x, int sweeps, double& entries,
              Order order = Order::kRedBlack) const;
  /// smooth(), then r = b - A x; returns ||r||^2. The last black half-sweep yields the black
  /// rows' residual as it updates them, so only the red rows need a residual pass: half a
  /// sweep instead of one.
  double smooth_residual(const Level& l, CVec b, Vec x, int sweeps, Vec r, double& entries) const;
  void restrict_to(int l, CVec r, double& entries) const;
  void prolong_add(int l, Vec x, double& entries) const;
  void vcycle(int l, CVec b, Vec x, bool zero_guess, double& entries) const;
  void coarsest_solve(CVec b, Vec x, double& entries) const;

  MultigridParams params_;
  bool symmetric_cycle_ = false;
  // The cycle's settings once the kind is known (params_ or params_.cg).
  double omega_ = 1.0;
  bool linear_ = true;
  bool transpose_restriction_ = false;  // R = P^T gathered from pt_*; else the sum
  // levels_[0, levels_in_use_) are this build's; any further ones keep an earlier, deeper
  // build's arrays for the next build.
  std::vector<Level> levels_;
  int levels_in_use_ = 0;
  // Scratch of coarsen(), kept for the next level and build.
  std::vector<int> marker_, stack_, fill_, row_col_;
  std::vector<double> end_j_, end_k_, row_w_;
  struct Candidate {
    int piece;
    int axis;
    double w;
  };
  std::vector<Candidate> cand_;
  std::unique_ptr<Eigen::SparseLU<Eigen::SparseMatrix<double>>> lu_;
  std::unique_ptr<Eigen::PartialPivLU<Eigen::MatrixXd>> dense_lu_;
  double lu_entries_ = 0.0;
  int coarsest_sweeps_ = 0;  // when the coarsest level is too big for LU
};

}  // namespace harmex::field::detail
