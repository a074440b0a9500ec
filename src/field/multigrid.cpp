#include "field/multigrid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>

namespace harmex::field::detail {

namespace {

constexpr int kMaxDirectUnknowns = 20000;
constexpr int kMaxDenseUnknowns = 160;

// Counting sort of 0..n-1 by group: ptr (ngroups + 1) and the members in index order.
void group_members(const std::vector<int>& group, int ngroups, std::vector<int>& ptr,
                   std::vector<int>& members) {
  ptr.assign(static_cast<std::size_t>(ngroups) + 1, 0);
  for (int g : group) ++ptr[g + 1];
  for (int g = 0; g < ngroups; ++g) ptr[g + 1] += ptr[g];
  members.resize(group.size());
  std::vector<int> fill(ptr.begin(), ptr.end() - 1);
  for (std::size_t i = 0; i < group.size(); ++i) members[fill[group[i]]++] = static_cast<int>(i);
}

// Greedy colouring in index order: no two linked rows share a colour.
std::vector<std::vector<int>> greedy_colours(const Csr& a) {
  std::vector<int> colour(a.n, -1);
  int ncolours = 0;
  std::vector<int> stamp;  // stamp[c] == i: colour c is taken by a neighbour of row i
  for (int i = 0; i < a.n; ++i) {
    if (static_cast<int>(stamp.size()) < ncolours + 1) stamp.resize(ncolours + 1, -1);
    for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
      const int c = colour[a.col[k]];
      if (c >= 0) stamp[c] = i;
    }
    int c = 0;
    while (c < ncolours && stamp[c] == i) ++c;
    colour[i] = c;
    ncolours = std::max(ncolours, c + 1);
  }
  std::vector<std::vector<int>> out(ncolours);
  for (int i = 0; i < a.n; ++i) out[colour[i]].push_back(i);
  return out;
}

}  // namespace

Multigrid::Multigrid(const DomainOperator& op, const MultigridParams& params, double& setup_entries)
    : params_(params) {
  levels_.reserve(static_cast<std::size_t>(params.max_levels));
  levels_.emplace_back();
  Level& top = levels_.back();
  top.a = &op.a;
  top.colours = {op.red, op.black};
  const int n = op.a.n;
  top.centroid.resize(n);
  for (int i = 0; i < n; ++i) top.centroid[i] = op.coord[i].cast<double>();
  top.cells.assign(n, 1.0);
  top.half_r.assign(n, Eigen::Vector3d::Zero());  // a cell is a point: links join centres
  top.lo = op.coord;
  top.hi = op.coord;
  top.contacts.reserve(op.dirichlet.size());
  for (const DirichletLink& l : op.dirichlet) {
    // The fine link runs from the cell centre to the Dirichlet cell's centre, one cell away.
    top.contacts.push_back({l.row, 2 * l.axis + (l.side > 0 ? 1 : 0), l.w,
                            op.coord[l.row][l.axis] + static_cast<double>(l.side)});
  }
  setup_entries += 6.0 * n;  // copying the colour lists and the geometry

  while (static_cast<int>(levels_.size()) < params.max_levels &&
         levels_.back().a->n > params.coarsest_max_cells) {
    Level coarse;
    coarsen(levels_.back(), coarse, setup_entries);
    if (coarse.own.n == 0 || coarse.own.n > 0.9 * levels_.back().a->n) {
      // No useful coarsening (a domain of scattered cells): stop here.
      Level& f = levels_.back();
      f.agg.clear();
      f.members.clear();
      f.member_ptr.clear();
      break;
    }
    levels_.push_back(std::move(coarse));
    levels_.back().a = &levels_.back().own;
  }
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    levels_[l].x.resize(levels_[l].a->n);
    levels_[l].b.resize(levels_[l].a->n);
  }
  for (auto& l : levels_) l.r.resize(l.a->n);

  // The coarsest level: a sparse LU when small enough, else many sweeps.
  const Csr& c = *levels_.back().a;
  if (c.n > 0 && c.n <= kMaxDenseUnknowns) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(c.n, c.n);
    for (int i = 0; i < c.n; ++i) {
      m(i, i) = c.diag[i];
      for (int k = c.ptr[i]; k < c.ptr[i + 1]; ++k) m(i, c.col[k]) -= c.w[k];
    }
    dense_lu_ = std::make_unique<Eigen::PartialPivLU<Eigen::MatrixXd>>(m);
    lu_entries_ = static_cast<double>(c.n) * c.n;
    setup_entries += lu_entries_ * c.n / 3.0;
  } else if (c.n <= kMaxDirectUnknowns && c.n > 0) {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(c.entries()));
    for (int i = 0; i < c.n; ++i) {
      t.emplace_back(i, i, c.diag[i]);
      for (int k = c.ptr[i]; k < c.ptr[i + 1]; ++k) t.emplace_back(i, c.col[k], -c.w[k]);
    }
    Eigen::SparseMatrix<double> m(c.n, c.n);
    m.setFromTriplets(t.begin(), t.end());
    lu_ = std::make_unique<Eigen::SparseLU<Eigen::SparseMatrix<double>>>();
    lu_->compute(m);
    if (lu_->info() != Eigen::Success) {
      lu_.reset();
    } else {
      // A solve touches the L and U factors once each.
      lu_entries_ = 2.0 * static_cast<double>(lu_->nnzL() + lu_->nnzU());
      setup_entries += 4.0 * lu_entries_;  // a rough price of the factorisation
    }
  }
  if (!lu_ && !dense_lu_) coarsest_sweeps_ = 50;
}

Multigrid::~Multigrid() = default;

void Multigrid::pair_up(Level& fine, Level& coarse, int max_extent, int& nc,
                        double& setup_entries) const {
  const Csr& a = *fine.a;
  const int n = a.n;
  std::vector<int> group(n);
  std::iota(group.begin(), group.end(), 0);
  int ngroups = n;
  // Per group: size, centroid and half-resistances; per unknown: its offset from the group's
  // centre. Merging two groups along an axis puts them in series along it (the new centre
  // halves the face-to-face resistance) and in parallel across it.
  std::vector<double> cells = fine.cells;
  std::vector<Eigen::Vector3d> centroid = fine.centroid;
  std::vector<Eigen::Vector3d> half_r = fine.half_r;
  std::vector<Eigen::Vector3i> lo_c = fine.lo, hi_c = fine.hi;
  fine.rho.assign(n, Eigen::Vector3d::Zero());
  std::vector<int> ptr, members, partner, renumber;
  std::vector<double> link;
  std::vector<int> marker, cand;
  std::vector<double> strength;
  // Strong links only (AMG's strength of connection): a link much weaker than the strongest
  // at either end joins regions of very different conductance (a pocket and the channel
  // into it); a piece straddling that junction could not hold the pocket's near-constant
  // error, whose correction then stalls.
  constexpr double theta = 0.4;
  std::vector<double> strongest(n, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) strongest[i] = std::max(strongest[i], a.w[k]);
  }
  for (int axis = 0; axis < 3; ++axis) {
    group_members(group, ngroups, ptr, members);
    partner.assign(ngroups, -1);
    link.assign(ngroups, 0.0);
    marker.assign(ngroups, -1);
    bool any = false;
    for (int g = 0; g < ngroups; ++g) {
      if (partner[g] >= 0) continue;
      // Unpaired groups this one links to along the axis, with the summed link strength.
      cand.clear();
      strength.clear();
      for (int m = ptr[g]; m < ptr[g + 1]; ++m) {
        const int i = members[m];
        for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
          if (a.axis[k] != axis) continue;
          const int h = group[a.col[k]];
          if (h == g || partner[h] >= 0) continue;
          if (a.w[k] < theta * std::max(strongest[i], strongest[a.col[k]])) continue;
          if (marker[h] < 0) {
            marker[h] = static_cast<int>(cand.size());
            cand.push_back(h);
            strength.push_back(0.0);
          }
          strength[marker[h]] += a.w[k];
        }
      }
      int best = -1;
      double best_s = 0.0;
      for (std::size_t q = 0; q < cand.size(); ++q) {
        marker[cand[q]] = -1;
        // Pieces stay compact (within a 2^(l+1) box): a long, snaking piece would hold error
        // that varies inside it, which neither a constant coarse value nor a few sweeps
        // remove.
        const int h = cand[q];
        const Eigen::Vector3i span = hi_c[g].cwiseMax(hi_c[h]) - lo_c[g].cwiseMin(lo_c[h]);
        if (span.maxCoeff() >= max_extent) continue;
        if (strength[q] > best_s || (strength[q] == best_s && cand[q] < best)) {
          best_s = strength[q];
          best = cand[q];
        }
      }
      if (best >= 0) {
        partner[g] = best;
        partner[best] = g;
        link[g] = link[best] = best_s;
        any = true;
      }
    }
    setup_entries += a.entries();
    if (!any) continue;
    // Offsets and half-resistances of the merged groups.
    std::vector<Eigen::Vector3d> scale(ngroups, Eigen::Vector3d::Ones());
    std::vector<double> shift(ngroups, 0.0);
    renumber.assign(ngroups, -1);
    int next = 0;
    std::vector<double> ncells;
    std::vector<Eigen::Vector3d> ncentroid, nhalf;
    std::vector<Eigen::Vector3i> nlo, nhi;
    ncells.reserve(ngroups);
    ncentroid.reserve(ngroups);
    nhalf.reserve(ngroups);
    nlo.reserve(ngroups);
    nhi.reserve(ngroups);
    for (int g = 0; g < ngroups; ++g) {
      if (renumber[g] >= 0) continue;
      renumber[g] = next++;
      const int h = partner[g];
      if (h < 0) {
        ncells.push_back(cells[g]);
        ncentroid.push_back(centroid[g]);
        nhalf.push_back(half_r[g]);
        nlo.push_back(lo_c[g]);
        nhi.push_back(hi_c[g]);
        continue;
      }
      renumber[h] = renumber[g];
      const bool g_low = centroid[g][axis] <= centroid[h][axis];
      const int lo = g_low ? g : h;
      const int hi = g_low ? h : g;
      const double series = half_r[lo][axis] + 1.0 / link[g] + half_r[hi][axis];
      Eigen::Vector3d r;
      for (int q = 0; q < 3; ++q) {
        if (q == axis) {
          r[q] = 0.5 * series;
        } else {
          const double r1 = half_r[g][q];
          const double r2 = half_r[h][q];
          r[q] = (r1 > 0.0 && r2 > 0.0) ? r1 * r2 / (r1 + r2) : 0.0;
        }
      }
      // The new centre sits half the series resistance from the low group's boundary.
      shift[lo] = -(0.5 * series - half_r[lo][axis]);
      shift[hi] = 0.5 * series - half_r[hi][axis];
      for (int q = 0; q < 3; ++q) {
        if (q == axis) continue;
        scale[g][q] = half_r[g][q] > 0.0 ? r[q] / half_r[g][q] : 0.0;
        scale[h][q] = half_r[h][q] > 0.0 ? r[q] / half_r[h][q] : 0.0;
      }
      const double c = cells[g] + cells[h];
      ncells.push_back(c);
      ncentroid.push_back((cells[g] * centroid[g] + cells[h] * centroid[h]) / c);
      nhalf.push_back(r);
      nlo.push_back(lo_c[g].cwiseMin(lo_c[h]));
      nhi.push_back(hi_c[g].cwiseMax(hi_c[h]));
    }
    for (int i = 0; i < n; ++i) {
      const int g = group[i];
      if (partner[g] >= 0) {
        Eigen::Vector3d& rh = fine.rho[i];
        for (int q = 0; q < 3; ++q) rh[q] = q == axis ? rh[q] + shift[g] : rh[q] * scale[g][q];
      }
      group[i] = renumber[g];
    }
    ngroups = next;
    cells = std::move(ncells);
    centroid = std::move(ncentroid);
    half_r = std::move(nhalf);
    lo_c = std::move(nlo);
    hi_c = std::move(nhi);
  }
  fine.agg = std::move(group);
  nc = ngroups;
  coarse.cells = std::move(cells);
  coarse.centroid = std::move(centroid);
  coarse.half_r = std::move(half_r);
  coarse.lo = std::move(lo_c);
  coarse.hi = std::move(hi_c);
  setup_entries += 10.0 * n;
}

void Multigrid::coarsen(Level& fine, Level& coarse, double& setup_entries) const {
  const Csr& a = *fine.a;
  const int n = a.n;

  // 1. Pieces, with their geometry.
  int nc = 0;
  pair_up(fine, coarse, 2 << (static_cast<int>(&fine - levels_.data())), nc, setup_entries);
  group_members(fine.agg, nc, fine.member_ptr, fine.members);

  // 3. Coarse links: per neighbour piece and axis, the fine links in parallel in series with
  //    the two pieces' half-resistances; parallel paths along different axes add.
  Csr& c = coarse.own;
  c.n = nc;
  c.ptr.assign(static_cast<std::size_t>(nc) + 1, 0);
  c.diag.assign(nc, 0.0);
  c.inv_diag.assign(nc, 0.0);
  c.col.reserve(static_cast<std::size_t>(nc) * 7);
  c.w.reserve(c.col.capacity());
  c.axis.reserve(c.col.capacity());
  std::vector<int> marker(nc, -1);
  struct Acc {
    double s[3];
    double ci[3];
    double cj[3];
  };

  std::vector<Acc> acc;
  for (int J = 0; J < nc; ++J) {
    const int row_start = static_cast<int>(c.col.size());
    acc.clear();
    for (int m = fine.member_ptr[J]; m < fine.member_ptr[J + 1]; ++m) {
      const int i = fine.members[m];
      for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
        const int j = a.col[k];
        const int K = fine.agg[j];
        if (K == J) continue;  // inside the piece: no flux between coarse unknowns
        if (marker[K] < row_start) {
          marker[K] = static_cast<int>(c.col.size());
          c.col.push_back(K);
          c.w.push_back(0.0);
          c.axis.push_back(0);
          acc.push_back({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}});
        }
        Acc& e = acc[marker[K] - row_start];
        const int ax = a.axis[k];
        const double w = a.w[k];
        e.s[ax] += w;
        e.ci[ax] += w * std::abs(fine.rho[i][ax]);
        e.cj[ax] += w * std::abs(fine.rho[j][ax]);
      }
    }
    double d = 0.0;
    for (std::size_t q = 0; q < acc.size(); ++q) {
      const Acc& e = acc[q];
      double g = 0.0;
      double g_max = -1.0;
      for (int ax = 0; ax < 3; ++ax) {
        if (e.s[ax] <= 0.0) continue;
        // From J's centre to the linked unknowns, the links, then on to K's centre.
        const double rj = e.ci[ax] / e.s[ax];
        const double rk = e.cj[ax] / e.s[ax];
        const double ga = 1.0 / (rj + 1.0 / e.s[ax] + rk);
        g += ga;
        if (ga > g_max) {
          g_max = ga;
          c.axis[row_start + q] = static_cast<std::uint8_t>(ax);
        }
      }
      c.w[row_start + q] = g;
      d += g;
    }
    c.diag[J] = d;
    c.ptr[J + 1] = static_cast<int>(c.col.size());
  }

  // 4. Dirichlet contacts, per (axis, side): the fine contacts in parallel, in series with
  //    the piece from its centroid to the contacting unknowns.
  {
    std::vector<Contact> merged;
    merged.reserve(fine.contacts.size());
    std::vector<int> first(static_cast<std::size_t>(n) + 1, 0);  // contacts are by node
    for (const auto& ct : fine.contacts) ++first[ct.node + 1];
    for (int i = 0; i < n; ++i) first[i + 1] += first[i];
    double sw[6], sc[6], sp[6];
    for (int J = 0; J < nc; ++J) {
      std::fill(sw, sw + 6, 0.0);
      std::fill(sc, sc + 6, 0.0);
      std::fill(sp, sp + 6, 0.0);
      for (int m = fine.member_ptr[J]; m < fine.member_ptr[J + 1]; ++m) {
        const int i = fine.members[m];
        for (int k = first[i]; k < first[i + 1]; ++k) {
          const Contact& ct = fine.contacts[k];
          sw[ct.slot] += ct.w;
          sc[ct.slot] += ct.w * std::abs(fine.rho[i][ct.slot / 2]);
          sp[ct.slot] += ct.w * ct.pos;
        }
      }
      for (int sl = 0; sl < 6; ++sl) {
        if (sw[sl] <= 0.0) continue;
        const double g = 1.0 / (sc[sl] / sw[sl] + 1.0 / sw[sl]);
        merged.push_back({J, sl, g, sp[sl] / sw[sl]});
        c.diag[J] += g;
      }
    }
    coarse.contacts = std::move(merged);
  }
  for (int J = 0; J < nc; ++J) c.inv_diag[J] = c.diag[J] > 0.0 ? 1.0 / c.diag[J] : 0.0;
  coarse.colours = greedy_colours(c);

  // 5. Interpolation partners: per axis, on the side of the piece's centroid where the
  //    unknown lies, the piece its strongest link on that side reaches, weighted by the
  //    share of the J-K resistance between J's centroid and the unknown. With no piece
  //    there but a Dirichlet contact, the same share of the way to the Dirichlet cells,
  //    where the error is 0 (so the correction falls off linearly toward a frontier).
  std::vector<int> cfirst(static_cast<std::size_t>(nc) + 1, 0);  // coarse contacts by node
  for (const auto& ct : coarse.contacts) ++cfirst[ct.node + 1];
  for (int J = 0; J < nc; ++J) cfirst[J + 1] += cfirst[J];
  std::vector<int> ffirst(static_cast<std::size_t>(n) + 1, 0);
  for (const auto& ct : fine.contacts) ++ffirst[ct.node + 1];
  for (int i = 0; i < n; ++i) ffirst[i + 1] += ffirst[i];
  fine.p_ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  fine.p_col.clear();
  fine.p_w.clear();
  fine.p_col.reserve(static_cast<std::size_t>(n) * 3);
  fine.p_w.reserve(static_cast<std::size_t>(n) * 3);
  const bool linear = params_.linear_interpolation;
  for (int i = 0; i < n; ++i) {
    const int J = fine.agg[i];
    // Row i of P: own piece first (1 minus the partners' weights), then the partners.
    const std::size_t own = fine.p_col.size();
    fine.p_col.push_back(J);
    fine.p_w.push_back(1.0);
    for (int ax = 0; linear && ax < 3; ++ax) {
      const double offset = fine.rho[i][ax];  // a resistance: the linear weight is offset * G
      if (std::abs(offset) < 1e-12) continue;
      double best = 0.0;
      int K = -1;
      for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
        if (a.axis[k] != ax || a.w[k] <= best) continue;
        const int j = a.col[k];
        if (fine.agg[j] == J || (fine.centroid[j][ax] - fine.centroid[i][ax]) * offset <= 0.0) {
          continue;
        }
        best = a.w[k];
        K = fine.agg[j];
      }
      double g = 0.0;
      if (K >= 0) {
        for (int k = c.ptr[J]; k < c.ptr[J + 1]; ++k) {
          if (c.col[k] == K) g = c.w[k];
        }
      } else {
        const int slot = 2 * ax + (offset > 0.0 ? 1 : 0);
        bool touches = false;
        for (int k = ffirst[i]; k < ffirst[i + 1]; ++k) touches |= fine.contacts[k].slot == slot;
        if (!touches) continue;
        for (int k = cfirst[J]; k < cfirst[J + 1]; ++k) {
          if (coarse.contacts[k].slot == slot) g = coarse.contacts[k].w;
        }
      }
      const double t = std::min(std::abs(offset) * g, K >= 0 ? 0.5 : 1.0);
      if (!(t > 0.0)) continue;
      fine.p_w[own] -= t;
      if (K >= 0) {
        fine.p_col.push_back(K);
        fine.p_w.push_back(t);
      }
    }
    fine.p_ptr[i + 1] = static_cast<int>(fine.p_col.size());
  }
  fine.prolong_entries = static_cast<double>(fine.p_col.size());
  // Links, partners: a pass over the entries each; geometry, colours and contacts.
  setup_entries +=
      2.0 * a.entries() + 8.0 * n + c.entries() + 2.0 * static_cast<double>(fine.contacts.size());
}

void Multigrid::smooth(const Level& l, const Eigen::VectorXd& b, Eigen::VectorXd& x, int sweeps,
                       double& entries) const {
  for (int s = 0; s < sweeps; ++s) {
    for (const auto& rows : l.colours) relax_rows(*l.a, rows, b, x, params_.smoother_omega, false);
  }
  entries += sweeps * l.a->entries();
}

void Multigrid::restrict_to(int l, const Eigen::VectorXd& r) const {
  const Level& f = levels_[l];
  Eigen::VectorXd& cb = levels_[l + 1].b;
  const int nc = levels_[l + 1].a->n;
#pragma omp parallel for schedule(static) if (nc >= kParallelMinRows)
  for (int J = 0; J < nc; ++J) {
    double s = 0.0;
    for (int m = f.member_ptr[J]; m < f.member_ptr[J + 1]; ++m) s += r[f.members[m]];
    cb[J] = s;
  }
}

void Multigrid::prolong_add(int l, Eigen::VectorXd& x, double& entries) const {
  const Level& f = levels_[l];
  const Eigen::VectorXd& cx = levels_[l + 1].x;
  const int n = f.a->n;
  const int* ptr = f.p_ptr.data();
  const int* col = f.p_col.data();
  const double* w = f.p_w.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMinRows)
  for (int i = 0; i < n; ++i) {
    double v = 0.0;
    for (int k = ptr[i]; k < ptr[i + 1]; ++k) v += w[k] * cx[col[k]];
    x[i] += v;
  }
  entries += f.prolong_entries;
}

void Multigrid::coarsest_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x,
                               double& entries) const {
  if (dense_lu_) {
    x = dense_lu_->solve(b);
    entries += lu_entries_;
    return;
  }
  if (lu_) {
    x = lu_->solve(b);
    entries += lu_entries_;
    return;
  }
  smooth(levels_.back(), b, x, coarsest_sweeps_, entries);
}

void Multigrid::vcycle(int l, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool zero_guess,
                       double& entries) const {
  const Level& lev = levels_[l];
  if (zero_guess) x.setZero();
  if (l + 1 == levels()) {
    coarsest_solve(b, x, entries);
    return;
  }
  smooth(lev, b, x, params_.pre_smoothing, entries);
  residual(*lev.a, b, x, lev.r);
  entries += lev.a->entries();
  restrict_to(l, lev.r);
  entries += lev.a->n;
  vcycle(l + 1, levels_[l + 1].b, levels_[l + 1].x, true, entries);
  prolong_add(l, x, entries);
  smooth(lev, b, x, params_.post_smoothing, entries);
}

void Multigrid::correct(const Eigen::VectorXd& b, const Eigen::VectorXd& r, Eigen::VectorXd& x,
                        double& entries) const {
  const Level& top = levels_[0];
  if (levels() == 1) {
    // A single level: the direct solve of a small problem (or plain smoothing).
    if (lu_ || dense_lu_) {
      coarsest_solve(b, x, entries);
    } else {
      smooth(top, b, x, params_.pre_smoothing + params_.post_smoothing, entries);
    }
    return;
  }
  restrict_to(0, r);
  entries += top.a->n;
  vcycle(1, levels_[1].b, levels_[1].x, true, entries);
  prolong_add(0, x, entries);
  smooth(top, b, x, params_.pre_smoothing + params_.post_smoothing, entries);
}

void Multigrid::precondition(const Eigen::VectorXd& b, Eigen::VectorXd& x, double& entries) const {
  x.resize(b.size());
  vcycle(0, b, x, true, entries);
}

}  // namespace harmex::field::detail
