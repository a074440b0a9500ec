#include "field/operator.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "harmex/map/frontier.hpp"

namespace harmex::field::detail {

DomainOperator build_operator(const HarmonicField& field) {
  DomainOperator op;
  const std::size_t size = field.size();
  std::vector<int> index(size, -1);
  int n = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (field.role(i) == CellRole::kInterior) index[i] = n++;
  }
  op.a.n = n;
  op.a.ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  op.a.col.reserve(static_cast<std::size_t>(n) * (field.is_2d() ? 4 : 6));
  op.a.w.reserve(op.a.col.capacity());
  op.a.axis.reserve(op.a.col.capacity());
  op.a.diag.resize(n);
  op.a.inv_diag.resize(n);
  op.b = Eigen::VectorXd::Zero(n);
  op.cell.resize(n);
  op.coord.resize(n);
  op.red.reserve(n / 2 + 1);
  op.black.reserve(n / 2 + 1);
  const int axes = field.is_2d() ? 2 : 3;
  int row = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (index[i] < 0) continue;
    const map::CellIndex c = field.unlinear(i);
    op.cell[row] = i;
    op.coord[row] = c;
    ((c.x() + c.y() + c.z()) % 2 == 0 ? op.red : op.black).push_back(row);
    double d = 0.0;
    double rhs = 0.0;
    for (int a = 0; a < axes; ++a) {
      const map::CellIndex nb[2] = {c + map::kFaceNeighbours[2 * a],
                                    c + map::kFaceNeighbours[2 * a + 1]};
      const bool has[2] = {in_domain(field.role(nb[0])), in_domain(field.role(nb[1]))};
      if (!has[0] && !has[1]) continue;  // both missing: the axis drops out
      // Eq. (9): with one neighbour missing, the present one stands for both.
      const double weight = (has[0] && has[1]) ? 1.0 : 2.0;
      for (int s = 0; s < 2; ++s) {
        if (!has[s]) continue;
        const std::size_t j = field.linear(nb[s]);
        if (index[j] >= 0) {
          op.a.col.push_back(index[j]);
          op.a.w.push_back(weight);
          op.a.axis.push_back(static_cast<std::uint8_t>(a));
        } else {
          rhs += weight * field.phi(j);  // a Dirichlet neighbour
          op.dirichlet.push_back({row, a, s == 0 ? 1 : -1, weight});
        }
      }
      d += 2.0;
    }
    // A domain cell always has a domain neighbour (it was reached by the flood).
    assert(d > 0.0);
    op.a.diag[row] = d;
    op.a.inv_diag[row] = 1.0 / d;
    op.b[row] = rhs;
    ++row;
    op.a.ptr[row] = static_cast<int>(op.a.col.size());
  }
  op.b_norm = op.b.norm();
  return op;
}

Eigen::VectorXd gather(const DomainOperator& op, const HarmonicField& field) {
  Eigen::VectorXd x(op.a.n);
  for (int i = 0; i < op.a.n; ++i) x[i] = field.phi(op.cell[i]);
  return x;
}

void scatter(const DomainOperator& op, const Eigen::VectorXd& x, HarmonicField& field) {
  for (int i = 0; i < op.a.n; ++i) field.set_phi(op.cell[i], x[i]);
}

double residual(const Csr& a, const Eigen::VectorXd& b, const Eigen::VectorXd& x,
                Eigen::VectorXd& r, bool parallel) {
  r.resize(a.n);
  double sq = 0.0;
  const int* ptr = a.ptr.data();
  const int* col = a.col.data();
  const double* w = a.w.data();
#pragma omp parallel for reduction(+ : sq) schedule(static) if (parallel && a.n >= kParallelMinRows)
  for (int i = 0; i < a.n; ++i) {
    double s = b[i] - a.diag[i] * x[i];
    for (int k = ptr[i]; k < ptr[i + 1]; ++k) s += w[k] * x[col[k]];
    r[i] = s;
    sq += s * s;
  }
  return std::sqrt(sq);
}

void apply(const Csr& a, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  y.resize(a.n);
  const int* ptr = a.ptr.data();
  const int* col = a.col.data();
  const double* w = a.w.data();
#pragma omp parallel for schedule(static) if (a.n >= kParallelMinRows)
  for (int i = 0; i < a.n; ++i) {
    double s = a.diag[i] * x[i];
    for (int k = ptr[i]; k < ptr[i + 1]; ++k) s -= w[k] * x[col[k]];
    y[i] = s;
  }
}

namespace {
inline double relative_change(double now, double before) {
  const double d = std::abs(now - before);
  if (d == 0.0) return 0.0;
  return before == 0.0 ? std::numeric_limits<double>::infinity() : d / std::abs(before);
}
}  // namespace

double gauss_seidel_sweep(const Csr& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  // The paper's update (Section IV-C): each cell becomes its stencil average, Eq. (8)/(9),
  // using the values already updated this sweep (lexicographic order, x fastest).
  double change = 0.0;
  const int* ptr = a.ptr.data();
  const int* col = a.col.data();
  const double* w = a.w.data();
  for (int i = 0; i < a.n; ++i) {
    double s = b[i];
    for (int k = ptr[i]; k < ptr[i + 1]; ++k) s += w[k] * x[col[k]];
    const double v = s * a.inv_diag[i];
    change = std::max(change, relative_change(v, x[i]));
    x[i] = v;
  }
  return change;
}

double relax_rows(const Csr& a, const std::vector<int>& rows, const Eigen::VectorXd& b,
                  Eigen::VectorXd& x, double omega, bool track_change) {
  const int* ptr = a.ptr.data();
  const int* col = a.col.data();
  const double* w = a.w.data();
  const int m = static_cast<int>(rows.size());
  double change = 0.0;
  if (track_change) {
#pragma omp parallel for reduction(max : change) schedule(static) if (m >= kParallelMinRows)
    for (int r = 0; r < m; ++r) {
      const int i = rows[r];
      double s = b[i];
      for (int k = ptr[i]; k < ptr[i + 1]; ++k) s += w[k] * x[col[k]];
      const double v = x[i] + omega * (s * a.inv_diag[i] - x[i]);
      change = std::max(change, relative_change(v, x[i]));
      x[i] = v;
    }
  } else if (omega == 1.0) {
#pragma omp parallel for schedule(static) if (m >= kParallelMinRows)
    for (int r = 0; r < m; ++r) {
      const int i = rows[r];
      double s = b[i];
      for (int k = ptr[i]; k < ptr[i + 1]; ++k) s += w[k] * x[col[k]];
      x[i] = s * a.inv_diag[i];
    }
  } else {
#pragma omp parallel for schedule(static) if (m >= kParallelMinRows)
    for (int r = 0; r < m; ++r) {
      const int i = rows[r];
      double s = b[i];
      for (int k = ptr[i]; k < ptr[i + 1]; ++k) s += w[k] * x[col[k]];
      x[i] += omega * (s * a.inv_diag[i] - x[i]);
    }
  }
  return change;
}

double max_relative_change(const Eigen::VectorXd& x, const Eigen::VectorXd& previous) {
  double change = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    change = std::max(change, relative_change(x[i], previous[i]));
  }
  return change;
}

}  // namespace harmex::field::detail
