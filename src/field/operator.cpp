#include "field/operator.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "harmex/map/frontier.hpp"

namespace harmex::field::detail {

DomainOperator build_operator(const HarmonicField& field, NeumannForm form) {
  DomainOperator op;
  std::vector<int> index;
  build_operator(field, form, op, index);
  return op;
}

namespace {

// The rows, in lexicographic order (x fastest), with their neighbours found by stride, not by
// unlinear()'s divisions and role()'s bounds test per neighbour: on geb079 (0.46 M cells)
// that halved the assembly. A template on the wall form, so the per-face rule is a constant
// in the loop: the mirror's assembly runs as fast as before the face form (3.7 ms on
// geb079's 90,542 unknowns), the face form's as fast.
template <bool kFace>
void assemble_rows(const HarmonicField& field, const std::vector<int>& index, DomainOperator& op) {
  const std::vector<CellRole>& roles = field.roles();
  const std::vector<double>& phi = field.values();
  const Eigen::Vector3i dims = field.dims();
  const std::ptrdiff_t stride[3] = {1, dims.x(), static_cast<std::ptrdiff_t>(dims.x()) * dims.y()};
  const int axes = field.is_2d() ? 2 : 3;
  const int n = op.a.n;
  int row = 0;
  double b_sq = 0.0;
  for (int z = 0; z < dims.z() && row < n; ++z) {
    for (int y = 0; y < dims.y(); ++y) {
      const std::size_t line = (static_cast<std::size_t>(z) * dims.y() + y) * dims.x();
      for (int x = 0; x < dims.x(); ++x) {
        const std::size_t i = line + x;
        if (index[i] < 0) continue;
        const map::CellIndex c(x, y, z);
        op.cell[row] = i;
        op.coord[row] = c;
        ((x + y + z) % 2 == 0 ? op.red : op.black).push_back(row);
        double d = 0.0;
        double rhs = 0.0;
        for (int a = 0; a < axes; ++a) {
          // Side 0 is +axis, side 1 -axis (map::kFaceNeighbours' order).
          const bool inside[2] = {c[a] + 1 < dims[a], c[a] > 0};
          const std::size_t j[2] = {i + stride[a], i - stride[a]};
          const bool has[2] = {inside[0] && in_domain(roles[j[0]]),
                               inside[1] && in_domain(roles[j[1]])};
          if (!has[0] && !has[1]) continue;  // both missing: the axis drops out
          // field::face_weights' rule, inline: Eq. (9)'s mirror lets the one present
          // neighbour stand for both (weight 2); the face form gives each face 1.
          const double weight = kFace || (has[0] && has[1]) ? 1.0 : 2.0;
          for (int s = 0; s < 2; ++s) {
            if (!has[s]) continue;
            if (index[j[s]] >= 0) {
              op.a.col.push_back(index[j[s]]);
              op.a.w.push_back(weight);
              op.a.axis.push_back(static_cast<std::uint8_t>(a));
            } else {
              rhs += weight * phi[j[s]];  // a Dirichlet neighbour
              op.dirichlet.push_back({row, a, s == 0 ? 1 : -1, weight});
            }
          }
          // The diagonal is the weights' sum: 2 per axis under Eq. (9), the number of
          // domain neighbours under the face form.
          d += kFace ? static_cast<double>(has[0] + has[1]) : 2.0;
        }
        // A domain cell always has a domain neighbour (it was reached by the flood).
        assert(d > 0.0);
        op.a.diag[row] = d;
        op.a.inv_diag[row] = 1.0 / d;
        op.rhs[row] = rhs;
        b_sq += rhs * rhs;
        ++row;
        op.a.ptr[row] = static_cast<int>(op.a.col.size());
      }
    }
  }
  op.b_norm = std::sqrt(b_sq);
}

}  // namespace

void build_operator(const HarmonicField& field, NeumannForm form, DomainOperator& op,
                    std::vector<int>& index) {
  // Every array is rebuilt in place (assign, clear), so a reused operator keeps its capacity.
  const std::size_t size = field.size();
  const std::vector<CellRole>& roles = field.roles();
  index.resize(size);
  int n = 0;
  for (std::size_t i = 0; i < size; ++i) {
    index[i] = roles[i] == CellRole::kInterior ? n++ : -1;
  }
  const int axes = field.is_2d() ? 2 : 3;
  op.a.n = n;
  op.a.symmetric = form == NeumannForm::kFace;
  op.a.ptr.resize(static_cast<std::size_t>(n) + 1);
  op.a.ptr[0] = 0;
  op.a.col.clear();
  op.a.w.clear();
  op.a.axis.clear();
  op.a.reaction.clear();  // Laplace's rows have none (a screened solve adds its own)
  op.a.col.reserve(static_cast<std::size_t>(n) * 2 * axes);
  op.a.w.reserve(op.a.col.capacity());
  op.a.axis.reserve(op.a.col.capacity());
  op.a.diag.resize(n);
  op.a.inv_diag.resize(n);
  op.rhs.assign(n, 0.0);
  op.cell.resize(n);
  op.coord.resize(n);
  op.red.clear();
  op.black.clear();
  op.red.reserve(n / 2 + 1);
  op.black.reserve(n / 2 + 1);
  op.dirichlet.clear();
  if (form == NeumannForm::kFace) {
    assemble_rows<true>(field, index, op);
  } else {
    assemble_rows<false>(field, index, op);
  }
}

Eigen::VectorXd gather(const DomainOperator& op, const HarmonicField& field) {
  Eigen::VectorXd x(op.a.n);
  gather(op, field, x);
  return x;
}

void gather(const DomainOperator& op, const HarmonicField& field, Vec x) {
  for (int i = 0; i < op.a.n; ++i) x[i] = field.phi(op.cell[i]);
}

void scatter(const DomainOperator& op, CVec x, HarmonicField& field) {
  for (int i = 0; i < op.a.n; ++i) field.set_phi(op.cell[i], x[i]);
}

double residual(const Csr& a, CVec b, CVec x, Vec r, bool parallel) {
  assert(r.size() >= a.n);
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

void apply(const Csr& a, CVec x, Vec y) {
  assert(y.size() >= a.n);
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

double gauss_seidel_sweep(const Csr& a, CVec b, Vec x) {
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

double relax_rows(const Csr& a, const std::vector<int>& rows, CVec b, Vec x, double omega,
                  bool track_change) {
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

double relax_rows_residual(const Csr& a, const std::vector<int>& rows, CVec b, Vec x, double omega,
                           Vec r) {
  const int* ptr = a.ptr.data();
  const int* col = a.col.data();
  const double* w = a.w.data();
  const int m = static_cast<int>(rows.size());
  double sq = 0.0;
#pragma omp parallel for reduction(+ : sq) schedule(static) if (m >= kParallelMinRows)
  for (int q = 0; q < m; ++q) {
    const int i = rows[q];
    double s = b[i];
    for (int k = ptr[i]; k < ptr[i + 1]; ++k) s += w[k] * x[col[k]];
    const double before = s - a.diag[i] * x[i];  // the residual before the update
    x[i] += omega * before * a.inv_diag[i];
    const double after = (1.0 - omega) * before;
    r[i] = after;
    sq += after * after;
  }
  return sq;
}

double residual_rows(const Csr& a, const std::vector<int>& rows, CVec b, CVec x, Vec r) {
  const int* ptr = a.ptr.data();
  const int* col = a.col.data();
  const double* w = a.w.data();
  const int m = static_cast<int>(rows.size());
  double sq = 0.0;
#pragma omp parallel for reduction(+ : sq) schedule(static) if (m >= kParallelMinRows)
  for (int q = 0; q < m; ++q) {
    const int i = rows[q];
    double s = b[i] - a.diag[i] * x[i];
    for (int k = ptr[i]; k < ptr[i + 1]; ++k) s += w[k] * x[col[k]];
    r[i] = s;
    sq += s * s;
  }
  return sq;
}

double max_relative_change(CVec x, CVec previous) {
  double change = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    change = std::max(change, relative_change(x[i], previous[i]));
  }
  return change;
}

}  // namespace harmex::field::detail
