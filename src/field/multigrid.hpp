// Private: geometric multigrid on the masked domain (the default solver).
//
// Coarsening (pieces): each level pairs its unknowns along x, then the pairs along y, then
// along z: a greedy matching over links in lexicographic order, strongest first, so a coarse
// unknown is a connected piece of up to 2x2x2 unknowns of the level below. Three rules keep
// the coarse levels faithful to the domain:
//  - pairing follows links only, so no piece spans a wall (the two sides of a 1-cell wall stay
//    apart) and 1-cell corridors and doorways coarsen along their length;
//  - a run of cells pairs from its own first cell, so pieces line up with the free space
//    (a 2-cell corridor at an odd offset still coarsens 8:1 instead of turning into strands
//    whose coarse levels are anisotropic, which point smoothers cannot handle);
//  - a piece stays inside a 2^(l+1) box and joins only along strong links (at least 0.4 of
//    the strongest at either end, AMG's strength of connection), so no piece straddles a
//    pocket and the narrow channel into it, or snakes through clutter.
// Dirichlet cells are not unknowns; they enter the coarse levels as contacts.
//
// Coarse operator, a resistor network (a finite-volume rediscretisation on the pieces): the
// fine links between pieces J and K along an axis are in parallel (conductance S), in series
// with the resistance from J's centre to the linked unknowns and from those of K to K's
// centre: G_JK = 1 / (rho_J + 1/S + rho_K). The resistances follow the pairing: two halves
// paired along an axis are in series along it and in parallel across it, so on a regular
// grid this is the finite-volume link at twice the spacing (1/2 of the summed fine links
// between full 2x2x2 pieces) and near a constriction it follows the constriction. Contacts
// with Dirichlet cells are treated alike, per axis and side. The diagonal is the row's sum:
// every level is a diagonally dominant M-matrix with zero row sums at Neumann walls and
// positive ones next to Dirichlet cells, like the finest. (Galerkin P^T A P with constant P
// doubles every coarse link; with linear P it costs 27-point stencils.)
//
// Transfers: restriction sums the residual over a piece (P^T). The correction is
// interpolated linearly: along each axis an unknown takes from the piece its strongest link
// reaches on its side of the centre the share of the J-K resistance between J's centre and
// itself (1/4 on a regular grid); with a Dirichlet contact on that side instead, the same
// share toward 0 (the error vanishes there). Smoother: Gauss-Seidel by colours (red-black on
// the finest level, a greedy colouring below), each colour in parallel. Coarsest level: dense
// or sparse LU.
//
// Measured on this project's grids: a V(1,1) cycle reduces the residual 5-15x in its first
// cycles but settles near 0.5-0.8 per cycle on cluttered real maps (near-null modes of dead-
// end pockets); as GMRES preconditioner it gives about 0.25 per iteration.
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
  /// Builds the hierarchy; adds the entries it touched to setup_entries.
  Multigrid(const DomainOperator& op, const MultigridParams& params, double& setup_entries);
  ~Multigrid();
  Multigrid(const Multigrid&) = delete;
  Multigrid& operator=(const Multigrid&) = delete;

  int levels() const { return static_cast<int>(levels_.size()); }
  const Csr& level_a(int level) const { return *levels_[level].a; }
  /// The coarse unknown each unknown of a level belongs to (empty on the coarsest).
  const std::vector<int>& pieces(int level) const { return levels_[level].agg; }

  /// One cycle on the finest level whose residual r = b - A x the caller has just computed:
  /// coarse correction from r, then pre + post smoothing sweeps (the top-level V(0, pre+post)
  /// lets the caller's convergence check reuse the residual). Adds entries touched.
  void correct(const Eigen::VectorXd& b, const Eigen::VectorXd& r, Eigen::VectorXd& x,
               double& entries) const;
  /// One V(pre, post) cycle from a zero guess: x ~ A^-1 b (the Krylov preconditioner).
  void precondition(const Eigen::VectorXd& b, Eigen::VectorXd& x, double& entries) const;

 private:
  struct Contact {
    int node;
    int slot;    // 2 * axis + (side > 0)
    double w;    // conductance from the node's centroid to the Dirichlet cells
    double pos;  // their position along the axis (finest-cell units)
  };
  struct Level {
    const Csr* a = nullptr;  // the finest level points into the operator
    Csr own;
    std::vector<std::vector<int>> colours;  // rows no two of which are coupled
    std::vector<Eigen::Vector3d> centroid;  // finest-cell units
    std::vector<double> cells;              // finest cells in each unknown
    std::vector<Eigen::Vector3i> lo, hi;    // extent in finest cells
    std::vector<Eigen::Vector3d> half_r;    // per axis, resistance centre -> boundary cells
    std::vector<Eigen::Vector3d> rho;       // per axis, signed resistance from the piece's
                                            // centre to this unknown's (set by coarsen)
    std::vector<Contact> contacts;          // by node
    // Transfer to the next coarser level (empty on the coarsest):
    std::vector<int> agg;                  // unknown -> coarse unknown
    std::vector<int> member_ptr, members;  // coarse unknown -> its unknowns
    std::vector<int> p_ptr, p_col;         // P in compressed rows
    std::vector<double> p_w;
    double prolong_entries = 0.0;
    mutable Eigen::VectorXd x, b, r;  // work vectors (x, b: this level's problem)
  };

  void pair_up(Level& fine, Level& coarse, int max_extent, int& nc, double& setup_entries) const;
  void coarsen(Level& fine, Level& coarse, double& setup_entries) const;
  void smooth(const Level& l, const Eigen::VectorXd& b, Eigen::VectorXd& x, int sweeps,
              double& entries) const;
  void restrict_to(int l, const Eigen::VectorXd& r) const;
  void prolong_add(int l, Eigen::VectorXd& x, double& entries) const;
  void vcycle(int l, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool zero_guess,
              double& entries) const;
  void coarsest_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, double& entries) const;

  MultigridParams params_;
  std::vector<Level> levels_;
  std::unique_ptr<Eigen::SparseLU<Eigen::SparseMatrix<double>>> lu_;
  std::unique_ptr<Eigen::PartialPivLU<Eigen::MatrixXd>> dense_lu_;
  double lu_entries_ = 0.0;
  int coarsest_sweeps_ = 0;  // when the coarsest level is too big for LU
};

}  // namespace harmex::field::detail
