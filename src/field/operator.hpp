// Private: the discrete system every solver works on, and the kernels they share.
//
// Row i of the system (one per interior cell) is Eq. (8) times its weight sum:
//   d_i phi_i - sum_j w_ij phi_j = b_i,
// with field::face_weights' weights (the assembly inlines the same rule): per axis two
// domain neighbours weigh 1 each; one weighs 2 under the mirror of Eq. (9), 1 under the face
// form; none drops the axis. d_i is the sum of the weights; Dirichlet neighbours move to
// b_i. Under Eq. (9) the matrix is a non-symmetric M-matrix (a wall-side cell weighs its
// neighbour 2, the neighbour weighs it 1); under the face form a symmetric one (every link
// weighs 1 both ways). Either is irreducibly diagonally dominant, so nonsingular.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "harmex/field/harmonic_field.hpp"
#include "harmex/field/neumann_form.hpp"

namespace harmex::field::detail {

/// Rows d_i x_i - sum_j w_ij x_j in compressed sparse rows (w_ij > 0 stored).
struct Csr {
  int n = 0;
  std::vector<int> ptr;  // n + 1
  std::vector<int> col;
  std::vector<double> w;
  std::vector<double> diag;
  std::vector<double> inv_diag;
  std::vector<std::uint8_t> axis;  ///< per entry, the axis (0..2) the link runs along
  /// Per row, the part of diag that is no link or Dirichlet contact: the screening term
  /// kappa^2 h^2 of the screened operator (screened_solve.cpp). Empty for Laplace's
  /// equation, the exploration solve, which never reads or writes it; multigrid sums it
  /// over each coarse piece when it is set.
  std::vector<double> reaction;
  /// A == A^T exactly (bit for bit): the face form, and every multigrid level built from it.
  bool symmetric = false;
  /// Stencil entries touched by one sweep (diagonal included): the work-unit yardstick.
  double entries() const { return static_cast<double>(n) + static_cast<double>(col.size()); }
  /// Bytes the arrays hold reserved (a workspace's memory report).
  std::size_t reserved_bytes() const {
    return ptr.capacity() * sizeof(int) + col.capacity() * sizeof(int) +
           w.capacity() * sizeof(double) + diag.capacity() * sizeof(double) +
           inv_diag.capacity() * sizeof(double) + axis.capacity() * sizeof(std::uint8_t) +
           reaction.capacity() * sizeof(double);
  }
};

/// A link from an unknown to a Dirichlet cell: its weight, along axis (0..2) toward side
/// (+1/-1). Multigrid uses the geometry to scale it on coarse levels.
struct DirichletLink {
  int row;
  int axis;
  int side;
  double w;
};

/// A vector argument the kernels read (a whole Eigen::VectorXd, a Map of a std::vector or
/// the head of a longer buffer, all without a copy) and one they write.
using CVec = Eigen::Ref<const Eigen::VectorXd>;
using Vec = Eigen::Ref<Eigen::VectorXd>;

/// A work vector whose storage only grows: view(n) is its first n entries. A solve on a
/// slightly bigger map then reuses the pages an earlier solve touched instead of faulting in
/// fresh ones (a first touch costs about 10-20 us per 4 KiB page on this project's VMs,
/// more than the sweep that fills it). view() keeps the contents when it does not grow.
class Buffer {
 public:
  Eigen::VectorBlock<Eigen::VectorXd> view(Eigen::Index n) {
    if (v_.size() < n) v_.resize(n + n / 8 + 64);  // slack for the next, bigger map
    return v_.head(n);
  }
  std::size_t bytes() const { return static_cast<std::size_t>(v_.size()) * sizeof(double); }

 private:
  Eigen::VectorXd v_;
};

struct DomainOperator {
  Csr a;
  std::vector<DirichletLink> dirichlet;  ///< by row
  std::vector<double> rhs;               ///< b (a std::vector: rebuilt in place, see Buffer)
  Eigen::Map<const Eigen::VectorXd> b() const { return {rhs.data(), a.n}; }
  std::vector<std::size_t> cell;       ///< field linear index of each unknown (lexicographic)
  std::vector<Eigen::Vector3i> coord;  ///< cell index of each unknown
  std::vector<int> red, black;         ///< unknowns by parity of x + y + z
  double b_norm = 0.0;
};

/// Assembles the system of a field's roles and Dirichlet values with the walls of `form`.
DomainOperator build_operator(const HarmonicField& field, NeumannForm form = NeumannForm::kMirror);
/// The same into op, reusing its arrays' capacity (and index's, a scratch array of one int
/// per field cell).
void build_operator(const HarmonicField& field, NeumannForm form, DomainOperator& op,
                    std::vector<int>& index);

/// Copies interior phi into x (in unknown order) and back.
Eigen::VectorXd gather(const DomainOperator& op, const HarmonicField& field);
void gather(const DomainOperator& op, const HarmonicField& field, Vec x);
void scatter(const DomainOperator& op, CVec x, HarmonicField& field);

/// r = b - A x (r has a.n entries); returns ||r||_2. Parallel (OpenMP) for large n unless
/// told otherwise (the serial Gauss-Seidel baseline keeps its checks serial too).
double residual(const Csr& a, CVec b, CVec x, Vec r, bool parallel = true);
/// y = A x (y has a.n entries).
void apply(const Csr& a, CVec x, Vec y);

/// One lexicographic Gauss-Seidel sweep; returns the Eq. (10) max relative change (infinite
/// if a zero value changed).
double gauss_seidel_sweep(const Csr& a, CVec b, Vec x);

/// Relaxes the rows listed (one colour of a red-black ordering: no two are coupled, so the
/// loop runs in parallel) with factor omega; returns the Eq. (10) max relative change of
/// these rows when track_change is set (0 otherwise).
double relax_rows(const Csr& a, const std::vector<int>& rows, CVec b, Vec x, double omega,
                  bool track_change);

/// relax_rows without change tracking that also leaves, in r, the residual b - A x of the
/// rows it relaxed (x as it returns); returns the sum of its squares. Free: the stencil sum
/// s that the update reads gives it, r_i = s - d_i x_i' = (1 - omega) (s - d_i x_i). It
/// stays valid only while the rows' neighbours (the other colour) keep their values.
double relax_rows_residual(const Csr& a, const std::vector<int>& rows, CVec b, Vec x, double omega,
                           Vec r);
/// r_i = (b - A x)_i for the rows listed; returns the sum of their squares.
double residual_rows(const Csr& a, const std::vector<int>& rows, CVec b, CVec x, Vec r);

/// Eq. (10) between two iterates: max_i |x_i - y_i| / |y_i|.
double max_relative_change(CVec x, CVec previous);

/// Threshold below which loops stay serial (OpenMP start-up would cost more than the loop).
inline constexpr int kParallelMinRows = 16384;

}  // namespace harmex::field::detail
