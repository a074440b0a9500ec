#include "field/multigrid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

// Setup work is counted as the solve's is, by entries touched: a pass over a level's stencil
// (every off-diagonal entry and the row) counts Csr::entries(), a pass over per-unknown data
// counts one per unknown and array, the dense LU n^3 / 3 multiply-adds; solve_dirichlet
// divides the sum by the finest level's entries(), so one unit is one fine sweep. Per level
// that is two passes over the stencil (finding the pieces; coarse rows and prolongation in
// one) and about six over the unknowns.

namespace harmex::field::detail {

namespace {

constexpr int kMaxDirectUnknowns = 20000;
constexpr int kMaxDenseUnknowns = 160;

// Counting sort of 0..n-1 by group: ptr (ngroups + 1) and the members in index order.
void group_members(const std::vector<int>& group, int ngroups, std::vector<int>& ptr,
                   std::vector<int>& members, std::vector<int>& fill) {
  ptr.assign(static_cast<std::size_t>(ngroups) + 1, 0);
  for (int g : group) ++ptr[g + 1];
  for (int g = 0; g < ngroups; ++g) ptr[g + 1] += ptr[g];
  members.resize(group.size());
  fill.assign(ptr.begin(), ptr.end() - 1);
  for (std::size_t i = 0; i < group.size(); ++i) members[fill[group[i]]++] = static_cast<int>(i);
}

// Under the face form the fine links weigh the same both ways, so the network construction
// gives G_JK = G_KJ on every level in exact arithmetic (the same fine links, the same end
// positions, seen from either side), but it sums them in another order from each side. The
// mean of the two makes the level symmetric bit for bit, as CG's preconditioner needs; the
// diagonal is then the row's sum again (links and Dirichlet contacts). Returns the entries
// touched.
double symmetrise(Csr& c, const std::vector<int>& contact_ptr,
                  const std::vector<double>& contact_g) {
  double touched = 0.0;
  for (int J = 0; J < c.n; ++J) {
    for (int q = c.ptr[J]; q < c.ptr[J + 1]; ++q) {
      const int K = c.col[q];
      if (K <= J) continue;
      const auto begin = c.col.begin() + c.ptr[K];
      const auto end = c.col.begin() + c.ptr[K + 1];
      const auto at = std::find(begin, end, J);
      assert(at != end);  // a link J -> K has its K -> J
      const std::size_t back = static_cast<std::size_t>(at - c.col.begin());
      const double mean = 0.5 * (c.w[q] + c.w[back]);
      c.w[q] = mean;
      c.w[back] = mean;
      touched += static_cast<double>(c.ptr[K + 1] - c.ptr[K]);
    }
  }
  for (int J = 0; J < c.n; ++J) {
    double d = 0.0;
    for (int q = c.ptr[J]; q < c.ptr[J + 1]; ++q) d += c.w[q];
    for (int q = contact_ptr[J]; q < contact_ptr[J + 1]; ++q) d += contact_g[q];
    if (!c.reaction.empty()) d += c.reaction[J];
    c.diag[J] = d;
    c.inv_diag[J] = d > 0.0 ? 1.0 / d : 0.0;
  }
  c.symmetric = true;
  return touched + c.entries();
}

}  // namespace

Multigrid::Multigrid(const DomainOperator& op, const MultigridParams& params,
                     double& setup_entries) {
  build(op, params, setup_entries);
}

void Multigrid::build(const DomainOperator& op, const MultigridParams& params,
                      double& setup_entries) {
  params_ = params;
  // CG's cycle (see multigrid.hpp); it is symmetric only on a symmetric operator, which
  // SolverParams::validate guarantees (krylov cg needs the face form).
  symmetric_cycle_ = params.krylov == Krylov::kCg;
  assert(!symmetric_cycle_ || op.a.symmetric);
  omega_ = symmetric_cycle_ ? params.cg.smoother_omega : params.smoother_omega;
  linear_ = symmetric_cycle_ ? params.cg.linear_interpolation : params.linear_interpolation;
  // The constant P's transpose is the sum restriction itself (bit for bit: a sum of r
  // times 1), so only a linear P needs its transpose stored.
  transpose_restriction_ = symmetric_cycle_ && linear_;
  lu_.reset();
  dense_lu_.reset();
  lu_entries_ = 0.0;
  coarsest_sweeps_ = 0;
  // Reserved up front: the coarse levels point into themselves (a = &own), so levels_ must
  // not reallocate while they are built (re-pointed below in any case).
  levels_.reserve(static_cast<std::size_t>(std::max(params.max_levels, 1)));
  if (levels_.empty()) levels_.emplace_back();
  levels_in_use_ = 1;
  Level& top = levels_[0];
  top.a = &op.a;
  top.red = &op.red;
  top.black = &op.black;
  top.coord = &op.coord;
  top.dims = Eigen::Vector3i::Ones();
  const int n = op.a.n;
  for (int i = 0; i < n; ++i) top.dims = top.dims.cwiseMax(op.coord[i] + Eigen::Vector3i::Ones());
  // Contacts: per unknown, the Dirichlet links' axis, side and weight.
  top.contact_ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const DirichletLink& l : op.dirichlet) ++top.contact_ptr[l.row + 1];
  for (int i = 0; i < n; ++i) top.contact_ptr[i + 1] += top.contact_ptr[i];
  const std::size_t nd = op.dirichlet.size();
  top.contact_slot.resize(nd);
  top.contact_g.resize(nd);
  fill_.assign(top.contact_ptr.begin(), top.contact_ptr.end() - 1);
  for (const DirichletLink& l : op.dirichlet) {
    const int k = fill_[l.row]++;
    top.contact_slot[k] = 2 * l.axis + (l.side > 0 ? 1 : 0);
    top.contact_g[k] = l.w;
  }
  // The coordinates' bounds, the contacts.
  setup_entries += 2.0 * n + 5.0 * static_cast<double>(nd);

  while (levels_in_use_ < params.max_levels &&
         levels_[levels_in_use_ - 1].a->n > params.coarsest_max_cells) {
    if (static_cast<int>(levels_.size()) == levels_in_use_) levels_.emplace_back();
    Level& fine = levels_[levels_in_use_ - 1];
    Level& coarse = levels_[levels_in_use_];
    coarsen(fine, coarse, setup_entries);
    if (coarse.own.n == 0 || coarse.own.n > 0.9 * fine.a->n) break;  // no useful coarsening
    coarse.a = &coarse.own;
    coarse.red = &coarse.own_red;
    coarse.black = &coarse.own_black;
    coarse.coord = &coarse.own_coord;
    ++levels_in_use_;
  }
  {
    // The coarsest level transfers nothing (also when a deeper earlier build left arrays).
    Level& f = levels_[levels_in_use_ - 1];
    f.agg.clear();
    f.members.clear();
    f.member_ptr.clear();
    f.p_ptr.clear();
    f.p_col.clear();
    f.p_w.clear();
  }
  if (transpose_restriction_) {
    for (int l = 0; l + 1 < levels_in_use_; ++l) {
      transpose_prolongation(levels_[l], levels_[l + 1].own.n, setup_entries);
    }
  }
  for (int l = 1; l < levels_in_use_; ++l) {
    Level& lev = levels_[l];
    lev.a = &lev.own;
    lev.red = &lev.own_red;
    lev.black = &lev.own_black;
    lev.coord = &lev.own_coord;
    lev.x.view(lev.a->n);
    lev.b.view(lev.a->n);
  }
  for (int l = 0; l < levels_in_use_; ++l) {
    Level& lev = levels_[l];
    lev.r.view(lev.a->n);
    double e = 0.0;
    for (int i : *lev.red) e += 1.0 + (lev.a->ptr[i + 1] - lev.a->ptr[i]);
    lev.red_entries = e;
    setup_entries += static_cast<double>(lev.red->size());
  }

  // The coarsest level: a dense or sparse LU when small enough, else many sweeps.
  const Csr& c = *levels_[levels_in_use_ - 1].a;
  if (c.n > 0 && c.n <= kMaxDenseUnknowns) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(c.n, c.n);
    for (int i = 0; i < c.n; ++i) {
      m(i, i) = c.diag[i];
      for (int k = c.ptr[i]; k < c.ptr[i + 1]; ++k) m(i, c.col[k]) -= c.w[k];
    }
    dense_lu_ = std::make_unique<Eigen::PartialPivLU<Eigen::MatrixXd>>(m);
    lu_entries_ = static_cast<double>(c.n) * c.n;
    setup_entries += lu_entries_ * (1.0 + c.n / 3.0);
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

std::size_t Multigrid::reserved_bytes() const {
  std::size_t bytes = 0;
  const auto add = [&bytes](const auto& v) { bytes += v.capacity() * sizeof(v[0]); };
  for (const Level& l : levels_) {
    bytes += l.own.reserved_bytes();
    add(l.own_red);
    add(l.own_black);
    add(l.own_coord);
    add(l.centroid);
    add(l.cells);
    add(l.lo);
    add(l.hi);
    add(l.contact_ptr);
    add(l.contact_slot);
    add(l.contact_g);
    add(l.agg);
    add(l.member_ptr);
    add(l.members);
    add(l.p_ptr);
    add(l.p_col);
    add(l.p_w);
    add(l.pt_ptr);
    add(l.pt_col);
    add(l.pt_w);
    bytes += l.x.bytes() + l.b.bytes() + l.r.bytes();
  }
  return bytes;
}

void Multigrid::prolongation(int level, std::vector<int>& ptr, std::vector<int>& col,
                             std::vector<double>& w) const {
  // Stored in member order; handed out in unknown order.
  const Level& l = levels_[level];
  const int n = l.a->n;
  ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  if (l.p_ptr.empty()) return;
  for (int m = 0; m < n; ++m) ptr[l.members[m] + 1] = l.p_ptr[m + 1] - l.p_ptr[m];
  for (int i = 0; i < n; ++i) ptr[i + 1] += ptr[i];
  col.resize(l.p_col.size());
  w.resize(l.p_w.size());
  for (int m = 0; m < n; ++m) {
    const int i = l.members[m];
    std::copy(l.p_col.begin() + l.p_ptr[m], l.p_col.begin() + l.p_ptr[m + 1], col.begin() + ptr[i]);
    std::copy(l.p_w.begin() + l.p_ptr[m], l.p_w.begin() + l.p_ptr[m + 1], w.begin() + ptr[i]);
  }
}

void Multigrid::coarsen(Level& fine, Level& coarse, double& setup_entries) {
  const Csr& a = *fine.a;
  const int n = a.n;

  // 1. Pieces: the connected parts of each 2x2x2 block (coordinate / 2), found depth first
  //    over the links that stay inside the block.
  const Eigen::Vector3i bd = (fine.dims + Eigen::Vector3i::Ones()) / 2;
  const std::vector<Eigen::Vector3i>& coord = *fine.coord;
  const auto key = [&](int i) {
    const Eigen::Vector3i& c = coord[i];
    return (c.x() >> 1) + bd.x() * ((c.y() >> 1) + bd.y() * (c.z() >> 1));
  };
  std::vector<int>& agg = fine.agg;
  agg.assign(n, -1);
  int nc = 0;
  std::vector<int>& stack = stack_;
  stack.clear();
  for (int s = 0; s < n; ++s) {
    if (agg[s] >= 0) continue;
    agg[s] = nc;
    stack.push_back(s);
    const int block = key(s);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
        const int j = a.col[k];
        if (agg[j] < 0 && key(j) == block) {
          agg[j] = nc;
          stack.push_back(j);
        }
      }
    }
    ++nc;
  }
  setup_entries += a.entries() + 2.0 * n;
  if (nc > 0.9 * n) {
    coarse.own.n = nc;  // the caller stops coarsening
    return;
  }
  group_members(agg, nc, fine.member_ptr, fine.members, fill_);

  // 2. Geometry of the pieces: coordinates, cells, centroids (finest-cell units).
  coarse.dims = bd;
  coarse.own_coord.resize(nc);
  coarse.cells.assign(nc, 0.0);
  coarse.centroid.assign(nc, Eigen::Vector3d::Zero());
  coarse.lo.assign(nc, Eigen::Vector3i::Constant(std::numeric_limits<int>::max()));
  coarse.hi.assign(nc, Eigen::Vector3i::Constant(std::numeric_limits<int>::min()));
  for (int i = 0; i < n; ++i) {
    const int J = agg[i];
    const double w = fine.cells_of(i);
    coarse.cells[J] += w;
    coarse.centroid[J] += w * fine.centroid_of(i);
    coarse.lo[J] = coarse.lo[J].cwiseMin(fine.lo_of(i));
    coarse.hi[J] = coarse.hi[J].cwiseMax(fine.hi_of(i));
  }
  coarse.own_red.clear();
  coarse.own_black.clear();
  coarse.own_red.reserve(nc / 2 + 1);
  coarse.own_black.reserve(nc / 2 + 1);
  for (int J = 0; J < nc; ++J) {
    coarse.centroid[J] /= coarse.cells[J];
    const Eigen::Vector3i c = coord[fine.members[fine.member_ptr[J]]];
    const Eigen::Vector3i q(c.x() >> 1, c.y() >> 1, c.z() >> 1);
    coarse.own_coord[J] = q;
    ((q.x() + q.y() + q.z()) % 2 == 0 ? coarse.own_red : coarse.own_black).push_back(J);
  }
  setup_entries += 6.0 * n + 3.0 * nc;

  // 3. Coarse rows, their Dirichlet contacts and the prolongation rows of their members, in
  //    one pass over the members' links.
  Csr& c = coarse.own;
  c.n = nc;
  c.symmetric = false;  // until symmetrise() (the arrays may hold an earlier build's level)
  c.ptr.assign(static_cast<std::size_t>(nc) + 1, 0);
  c.diag.assign(nc, 0.0);
  c.inv_diag.assign(nc, 0.0);
  c.col.clear();
  c.w.clear();
  c.axis.clear();
  // The screening term of a screened operator (Csr::reaction): the coarse row is the sum of
  // its members' rows, so its reaction is theirs summed. Empty otherwise (and cleared, as
  // the arrays may hold an earlier build's level).
  const bool reaction = !a.reaction.empty();
  c.reaction.assign(reaction ? static_cast<std::size_t>(nc) : 0, 0.0);
  c.col.reserve(static_cast<std::size_t>(nc) * 7);
  c.w.reserve(c.col.capacity());
  c.axis.reserve(c.col.capacity());
  coarse.contact_ptr.assign(static_cast<std::size_t>(nc) + 1, 0);
  coarse.contact_slot.clear();
  coarse.contact_g.clear();
  fine.p_ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  fine.p_col.clear();
  fine.p_w.clear();
  fine.p_col.reserve(static_cast<std::size_t>(n) * 4);
  fine.p_w.reserve(static_cast<std::size_t>(n) * 4);
  std::vector<int>& marker = marker_;
  marker.assign(nc, -1);
  const bool linear = linear_;
  // Per coarse entry: the summed link weight and the weighted positions of the linked
  // unknowns on either side; per contact slot: the summed conductance and position.
  std::vector<double>& end_j = end_j_;
  std::vector<double>& end_k = end_k_;
  end_j.clear();
  end_k.clear();
  end_j.reserve(c.col.capacity());
  end_k.reserve(c.col.capacity());
  double slot_g[6], slot_moment[6], slot_coarse_g[6];
  std::vector<Candidate>& cand = cand_;
  std::vector<double>& row_w = row_w_;  // the prolongation row under construction
  std::vector<int>& row_col = row_col_;
  for (int J = 0; J < nc; ++J) {
    const int row_start = static_cast<int>(c.col.size());
    const Eigen::Vector3d& cj = coarse.centroid[J];
    std::fill(slot_g, slot_g + 6, 0.0);
    std::fill(slot_moment, slot_moment + 6, 0.0);
    for (int m = fine.member_ptr[J]; m < fine.member_ptr[J + 1]; ++m) {
      const int i = fine.members[m];
      const Eigen::Vector3d ci = fine.centroid_of(i);
      for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
        const int j = a.col[k];
        const int K = agg[j];
        if (K == J) continue;  // inside the piece: no flux between coarse unknowns
        const int ax = a.axis[k];
        if (marker[K] < row_start) {
          marker[K] = static_cast<int>(c.col.size());
          c.col.push_back(K);
          c.w.push_back(0.0);
          c.axis.push_back(static_cast<std::uint8_t>(ax));
          end_j.push_back(0.0);
          end_k.push_back(0.0);
        }
        // Linked pieces lie in face-adjacent blocks, so all their links share one axis.
        assert(c.axis[marker[K]] == ax);
        const int q = marker[K];
        c.w[q] += a.w[k];
        end_j[q] += a.w[k] * ci[ax];
        end_k[q] += a.w[k] * fine.centroid_of(j)[ax];
      }
      for (int q = fine.contact_ptr[i]; q < fine.contact_ptr[i + 1]; ++q) {
        const int sl = fine.contact_slot[q];
        slot_g[sl] += fine.contact_g[q];
        slot_moment[sl] += fine.contact_g[q] * ci[sl / 2];
      }
    }
    // The links in parallel, in series with the pieces from their centroids to the linked
    // unknowns (length over cross-section).
    double d = 0.0;
    for (int q = row_start; q < static_cast<int>(c.col.size()); ++q) {
      const int ax = c.axis[q];
      const int K = c.col[q];
      const double s = c.w[q];
      const double rj = std::abs(end_j[q] / s - cj[ax]) / coarse.section(J, ax);
      const double rk = std::abs(end_k[q] / s - coarse.centroid[K][ax]) / coarse.section(K, ax);
      c.w[q] = 1.0 / (rj + 1.0 / s + rk);
      d += c.w[q];
    }
    for (int sl = 0; sl < 6; ++sl) {
      slot_coarse_g[sl] = 0.0;
      if (slot_g[sl] <= 0.0) continue;
      const double rj =
          std::abs(slot_moment[sl] / slot_g[sl] - cj[sl / 2]) / coarse.section(J, sl / 2);
      slot_coarse_g[sl] = 1.0 / (rj + 1.0 / slot_g[sl]);
      coarse.contact_slot.push_back(sl);
      coarse.contact_g.push_back(slot_coarse_g[sl]);
      d += slot_coarse_g[sl];
    }
    coarse.contact_ptr[J + 1] = static_cast<int>(coarse.contact_slot.size());
    if (reaction) {
      for (int m = fine.member_ptr[J]; m < fine.member_ptr[J + 1]; ++m) {
        c.reaction[J] += a.reaction[fine.members[m]];
      }
      d += c.reaction[J];
    }
    end_j.resize(c.col.size());
    end_k.resize(c.col.size());
    c.diag[J] = d;
    c.inv_diag[J] = d > 0.0 ? 1.0 / d : 0.0;
    c.ptr[J + 1] = static_cast<int>(c.col.size());

    // Prolongation rows of J's members: own piece first, then the pieces on the side of J's
    // centroid the member lies on, per axis, sharing the offset's fraction by link weight.
    const double section_j[3] = {coarse.section(J, 0), coarse.section(J, 1), coarse.section(J, 2)};
    for (int m = fine.member_ptr[J]; m < fine.member_ptr[J + 1]; ++m) {
      const int i = fine.members[m];
      row_col.assign(1, J);
      row_w.assign(1, 1.0);
      if (linear) {
        const Eigen::Vector3d ci = fine.centroid_of(i);
        const Eigen::Vector3d off = ci - cj;
        double total[3] = {0.0, 0.0, 0.0};
        cand.clear();
        for (int k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
          const int ax = a.axis[k];
          const int j = a.col[k];
          if (std::abs(off[ax]) < 1e-9 || agg[j] == J) continue;
          if ((fine.centroid_of(j)[ax] - ci[ax]) * off[ax] <= 0.0) continue;
          total[ax] += a.w[k];
          cand.push_back({agg[j], ax, a.w[k]});
        }
        for (int q = fine.contact_ptr[i]; q < fine.contact_ptr[i + 1]; ++q) {
          const int sl = fine.contact_slot[q];
          const int ax = sl / 2;
          if (std::abs(off[ax]) < 1e-9 || ((sl & 1) != 0) != (off[ax] > 0.0)) continue;
          total[ax] += fine.contact_g[q];
          cand.push_back({-1 - sl, ax, fine.contact_g[q]});
        }
        double shares = 0.0;
        for (const Candidate& e : cand) {
          const int ax = e.axis;
          // The share of the J-K (or J-contact) resistance between J's centroid and i.
          const double r_off = std::abs(off[ax]) / section_j[ax];
          double t;
          if (e.piece >= 0) {
            // marker still holds each linked piece's entry in row J (built above).
            assert(marker[e.piece] >= c.ptr[J] && c.col[marker[e.piece]] == e.piece);
            t = std::min(r_off * c.w[marker[e.piece]], 0.5);
          } else {
            t = std::min(r_off * slot_coarse_g[-1 - e.piece], 1.0);
          }
          t *= e.w / total[ax];
          shares += t;
          if (e.piece < 0) {
            row_w.push_back(t);  // toward 0: only the own weight drops
            row_col.push_back(-1);
            continue;
          }
          const auto at = std::find(row_col.begin(), row_col.end(), e.piece);
          if (at == row_col.end()) {
            row_col.push_back(e.piece);
            row_w.push_back(t);
          } else {
            row_w[at - row_col.begin()] += t;
          }
        }
        // Keep the own weight at least 1/4 (its value between full blocks): on irregular
        // pieces the per-axis shares could otherwise add up past 1.
        const double scale = shares > 0.75 ? 0.75 / shares : 1.0;
        row_w[0] = 1.0 - scale * shares;
        for (std::size_t q = 1; q < row_w.size(); ++q) row_w[q] *= scale;
      }
      for (std::size_t q = 0; q < row_col.size(); ++q) {
        if (row_col[q] < 0) continue;
        fine.p_col.push_back(row_col[q]);
        fine.p_w.push_back(row_w[q]);
      }
      fine.p_ptr[m + 1] = static_cast<int>(fine.p_col.size());
    }
  }
  // One pass over the stencil; contacts; the rows of P written.
  setup_entries += a.entries() + 2.0 * static_cast<double>(fine.contact_slot.size()) +
                   2.0 * static_cast<double>(fine.p_col.size()) + n;
  if (a.symmetric) setup_entries += symmetrise(c, coarse.contact_ptr, coarse.contact_g);
}

void Multigrid::transpose_prolongation(Level& fine, int coarse_n, double& setup_entries) {
  // P's rows are in member order; P^T's row J lists (unknown, weight) of every fine row
  // whose interpolation reads J, so restricting is a gather (parallel, no write conflicts).
  fine.pt_ptr.assign(static_cast<std::size_t>(coarse_n) + 1, 0);
  for (const int J : fine.p_col) ++fine.pt_ptr[J + 1];
  for (int J = 0; J < coarse_n; ++J) fine.pt_ptr[J + 1] += fine.pt_ptr[J];
  fine.pt_col.resize(fine.p_col.size());
  fine.pt_w.resize(fine.p_col.size());
  fill_.assign(fine.pt_ptr.begin(), fine.pt_ptr.end() - 1);
  const int n = static_cast<int>(fine.members.size());
  for (int m = 0; m < n; ++m) {
    for (int k = fine.p_ptr[m]; k < fine.p_ptr[m + 1]; ++k) {
      const int at = fill_[fine.p_col[k]]++;
      fine.pt_col[at] = fine.members[m];
      fine.pt_w[at] = fine.p_w[k];
    }
  }
  setup_entries += 3.0 * static_cast<double>(fine.p_col.size()) + coarse_n;
}

void Multigrid::smooth(const Level& l, CVec b, Vec x, int sweeps, double& entries,
                       Order order) const {
  const std::vector<int>& first = order == Order::kRedBlack ? *l.red : *l.black;
  const std::vector<int>& second = order == Order::kRedBlack ? *l.black : *l.red;
  for (int s = 0; s < sweeps; ++s) {
    relax_rows(*l.a, first, b, x, omega_, false);
    relax_rows(*l.a, second, b, x, omega_, false);
  }
  entries += sweeps * l.a->entries();
}

double Multigrid::smooth_residual(const Level& l, CVec b, Vec x, int sweeps, Vec r,
                                  double& entries) const {
  if (sweeps == 0) {
    entries += l.a->entries();
    const double norm = residual(*l.a, b, x, r);
    return norm * norm;
  }
  smooth(l, b, x, sweeps - 1, entries);
  relax_rows(*l.a, *l.red, b, x, omega_, false);
  double sq = relax_rows_residual(*l.a, *l.black, b, x, omega_, r);
  sq += residual_rows(*l.a, *l.red, b, x, r);
  // The sweep, the black rows' residual stored, the red rows' residual pass.
  entries += l.a->entries() + static_cast<double>(l.black->size()) + l.red_entries;
  return sq;
}

void Multigrid::restrict_to(int l, CVec r, double& entries) const {
  const Level& f = levels_[l];
  const int nc = levels_[l + 1].a->n;
  double* cb = levels_[l + 1].b.view(nc).data();
  if (transpose_restriction_) {
    // R = P^T: with the adjoint smoothing and symmetric levels, the cycle is symmetric.
#pragma omp parallel for schedule(static) if (nc >= kParallelMinRows)
    for (int J = 0; J < nc; ++J) {
      double s = 0.0;
      for (int k = f.pt_ptr[J]; k < f.pt_ptr[J + 1]; ++k) s += f.pt_w[k] * r[f.pt_col[k]];
      cb[J] = s;
    }
    entries += static_cast<double>(f.pt_col.size());
    return;
  }
#pragma omp parallel for schedule(static) if (nc >= kParallelMinRows)
  for (int J = 0; J < nc; ++J) {
    double s = 0.0;
    for (int m = f.member_ptr[J]; m < f.member_ptr[J + 1]; ++m) s += r[f.members[m]];
    cb[J] = s;
  }
  entries += f.a->n;
}

void Multigrid::prolong_add(int l, Vec x, double& entries) const {
  const Level& f = levels_[l];
  const int n = f.a->n;
  const double* cx = levels_[l + 1].x.view(levels_[l + 1].a->n).data();
  const int* ptr = f.p_ptr.data();
  const int* col = f.p_col.data();
  const double* w = f.p_w.data();
  const int* members = f.members.data();
  // Rows in member order (as built): each row adds to a distinct unknown.
#pragma omp parallel for schedule(static) if (n >= kParallelMinRows)
  for (int m = 0; m < n; ++m) {
    double v = 0.0;
    for (int k = ptr[m]; k < ptr[m + 1]; ++k) v += w[k] * cx[col[k]];
    x[members[m]] += v;
  }
  entries += static_cast<double>(f.p_col.size());
}

void Multigrid::coarsest_solve(CVec b, Vec x, double& entries) const {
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
  const Level& last = levels_[levels_in_use_ - 1];
  if (symmetric_cycle_) {  // forward, then backward: a symmetric approximate inverse
    smooth(last, b, x, coarsest_sweeps_ / 2, entries);
    smooth(last, b, x, coarsest_sweeps_ / 2, entries, Order::kBlackRed);
    return;
  }
  smooth(last, b, x, coarsest_sweeps_, entries);
}

void Multigrid::vcycle(int l, CVec b, Vec x, bool zero_guess, double& entries) const {
  const Level& lev = levels_[l];
  if (zero_guess) x.setZero();
  if (l + 1 == levels()) {
    coarsest_solve(b, x, entries);
    return;
  }
  const int n = lev.a->n;
  // The symmetric cycle: the same sweeps before and after, the colours reversed after.
  const int pre = symmetric_cycle_ ? params_.cg.smoothing : params_.pre_smoothing;
  smooth_residual(lev, b, x, pre, lev.r.view(n), entries);
  restrict_to(l, lev.r.view(n), entries);
  const Level& next = levels_[l + 1];
  // W-cycles below level 1 only (see MultigridParams::cycle_index); the coarsest is exact.
  const int visits = l >= 1 && l + 2 < levels() ? params_.cycle_index : 1;
  for (int v = 0; v < visits; ++v) {
    vcycle(l + 1, next.b.view(next.a->n), next.x.view(next.a->n), v == 0, entries);
  }
  prolong_add(l, x, entries);
  if (symmetric_cycle_) {
    smooth(lev, b, x, pre, entries, Order::kBlackRed);
  } else {
    smooth(lev, b, x, params_.post_smoothing, entries);
  }
}

double Multigrid::correct(CVec b, Vec r, Vec x, double& entries) const {
  const Level& top = levels_[0];
  const int sweeps = params_.pre_smoothing + params_.post_smoothing;
  if (levels() == 1) {
    // A single level: the direct solve of a small problem (or plain smoothing).
    if (lu_ || dense_lu_) {
      coarsest_solve(b, x, entries);
      entries += top.a->entries();
      return residual(*top.a, b, x, r);
    }
    return std::sqrt(smooth_residual(top, b, x, sweeps, r, entries));
  }
  restrict_to(0, r, entries);
  const Level& next = levels_[1];
  vcycle(1, next.b.view(next.a->n), next.x.view(next.a->n), true, entries);
  prolong_add(0, x, entries);
  return std::sqrt(smooth_residual(top, b, x, sweeps, r, entries));
}

void Multigrid::precondition(CVec b, Vec x, double& entries) const {
  vcycle(0, b, x, true, entries);
}

}  // namespace harmex::field::detail
