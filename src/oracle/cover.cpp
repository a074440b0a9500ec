#include "harmex/oracle/cover.hpp"

#include <Cbc_C_Interface.h>
#include <Clp_C_Interface.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iterator>
#include <numeric>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>

#include "harmex/core/error.hpp"

namespace harmex::oracle {

void CoverParams::validate() const {
  if (!(std::isfinite(coverage_fraction) && coverage_fraction > 0.0 && coverage_fraction <= 1.0)) {
    throw InvalidArgument("cover.coverage_fraction: must be in (0, 1]");
  }
  if (!(std::isfinite(time_limit_s) && time_limit_s > 0.0)) {
    throw InvalidArgument("cover.time_limit_s: must be a finite number > 0");
  }
  if (!(std::isfinite(lp_time_limit_s) && lp_time_limit_s > 0.0)) {
    throw InvalidArgument("cover.lp_time_limit_s: must be a finite number > 0");
  }
}

const char* to_string(CoverStatus s) {
  switch (s) {
    case CoverStatus::kOptimal:
      return "optimal";
    case CoverStatus::kTimeLimit:
      return "time_limit";
    case CoverStatus::kRestricted:
      return "restricted";
    case CoverStatus::kNothingToCover:
      return "nothing_to_cover";
    case CoverStatus::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;
using Ids = std::vector<std::uint32_t>;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Greedy weighted partial cover: columns (row ids each), row weights; after the `fixed`
/// columns (in their order, while short of `required`), picks the column with the most
/// uncovered weight (ties to the lower index) until `required` weight is covered, then drops
/// picks that became redundant (latest first). Returns column indices, ascending.
std::vector<std::size_t> greedy(const std::vector<Ids>& columns,
                                const std::vector<std::uint64_t>& weight, std::uint64_t required,
                                const std::vector<std::size_t>& fixed = {}) {
  std::vector<std::uint8_t> covered(weight.size(), 0);
  std::vector<std::size_t> picks;
  std::uint64_t done = 0;
  for (std::size_t j : fixed) {
    if (done >= required) break;
    picks.push_back(j);
    for (std::uint32_t r : columns[j]) {
      if (!covered[r]) {
        covered[r] = 1;
        done += weight[r];
      }
    }
  }
  auto gain = [&](std::size_t j) {
    std::uint64_t g = 0;
    for (std::uint32_t r : columns[j]) g += covered[r] ? 0 : weight[r];
    return g;
  };
  // Lazy evaluation: a column's gain only falls, so a popped gain that is still current is
  // the best.
  using Entry = std::pair<std::uint64_t, std::size_t>;  // gain, column
  auto worse = [](const Entry& a, const Entry& b) {
    return a.first != b.first ? a.first < b.first : a.second > b.second;
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> queue(worse);
  for (std::size_t j = 0; j < columns.size(); ++j) {
    const std::uint64_t g = gain(j);
    if (g > 0) queue.push({g, j});
  }
  while (done < required && !queue.empty()) {
    const Entry top = queue.top();
    queue.pop();
    const std::uint64_t g = gain(top.second);
    if (g == 0) continue;
    if (g != top.first) {
      queue.push({g, top.second});
      continue;
    }
    picks.push_back(top.second);
    for (std::uint32_t r : columns[top.second]) {
      if (!covered[r]) {
        covered[r] = 1;
        done += weight[r];
      }
    }
  }
  // Redundant picks: a row's cover count; drop a pick whose rows stay covered (or whose loss
  // keeps the covered weight at least `required`).
  std::vector<std::uint32_t> count(weight.size(), 0);
  for (std::size_t j : picks) {
    for (std::uint32_t r : columns[j]) ++count[r];
  }
  std::vector<std::size_t> kept;
  for (auto it = picks.rbegin(); it != picks.rend(); ++it) {
    std::uint64_t lost = 0;
    for (std::uint32_t r : columns[*it]) lost += count[r] == 1 ? weight[r] : 0;
    if (done - lost >= required) {
      done -= lost;
      for (std::uint32_t r : columns[*it]) --count[r];
    } else {
      kept.push_back(*it);
    }
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

void check_sets(const std::vector<Ids>& sets, std::size_t n) {
  for (std::size_t j = 0; j < sets.size(); ++j) {
    for (std::size_t k = 0; k < sets[j].size(); ++k) {
      if (sets[j][k] >= n || (k > 0 && sets[j][k] <= sets[j][k - 1])) {
        throw InvalidArgument("cover: set " + std::to_string(j) +
                              " is not strictly ascending ids below " + std::to_string(n));
      }
    }
  }
}

/// The columns (of `sets`) that no other column dominates: a column is dropped if another's
/// cells include all of its cells (the same cells: the lower index stays). Empty ones too.
std::vector<std::size_t> undominated(const std::vector<Ids>& sets, std::size_t n, bool prune) {
  std::vector<std::vector<std::uint32_t>> cols_of(n);
  for (std::size_t j = 0; j < sets.size(); ++j) {
    for (std::uint32_t e : sets[j]) cols_of[e].push_back(static_cast<std::uint32_t>(j));
  }
  std::vector<std::size_t> out;
  for (std::size_t v = 0; v < sets.size(); ++v) {
    const Ids& sv = sets[v];
    if (sv.empty()) continue;
    bool dominated = false;
    if (prune) {
      // A dominating column sees every cell of v, so it is among the viewers of v's
      // least-seen cell.
      std::uint32_t rare = sv.front();
      for (std::uint32_t e : sv) {
        if (cols_of[e].size() < cols_of[rare].size()) rare = e;
      }
      for (std::uint32_t u : cols_of[rare]) {
        if (u == v) continue;
        const Ids& su = sets[u];
        if (su.size() < sv.size() || (su.size() == sv.size() && u > v)) continue;
        if (std::includes(su.begin(), su.end(), sv.begin(), sv.end())) {
          dominated = true;
          break;
        }
      }
    }
    if (!dominated) out.push_back(v);
  }
  return out;
}

struct IdsHash {
  std::size_t operator()(const Ids& v) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint32_t x : v) {
      h ^= x;
      h *= 1099511628211ull;
    }
    return static_cast<std::size_t>(h);
  }
};

/// Rows (groups) whose views include every view of another row (identical rows are merged
/// already, so the inclusion is strict and the minimal rows stay): for each row h, the rows
/// seen by all of h's views are the intersection of those views' row lists.
std::vector<std::uint8_t> dominated_rows(const std::vector<Ids>& rows_of_col,
                                         const std::vector<const Ids*>& cols_of_row) {
  std::vector<std::uint8_t> dominated(cols_of_row.size(), 0);
  Ids common, next;
  for (std::size_t h = 0; h < cols_of_row.size(); ++h) {
    const Ids& cols = *cols_of_row[h];
    std::size_t shortest = cols.front();
    for (std::uint32_t c : cols) {
      if (rows_of_col[c].size() < rows_of_col[shortest].size()) shortest = c;
    }
    common = rows_of_col[shortest];
    for (std::uint32_t c : cols) {
      if (common.size() <= 1) break;  // only h itself is left
      if (c == shortest) continue;
      next.clear();
      std::set_intersection(common.begin(), common.end(), rows_of_col[c].begin(),
                            rows_of_col[c].end(), std::back_inserter(next));
      common.swap(next);
    }
    for (std::uint32_t g : common) {
      if (g != h) dominated[g] = 1;
    }
  }
  return dominated;
}

/// Cbc and Clp models with RAII.
struct CbcModel {
  Cbc_Model* m = Cbc_newModel();
  CbcModel() = default;
  CbcModel(const CbcModel&) = delete;
  CbcModel& operator=(const CbcModel&) = delete;
  ~CbcModel() { Cbc_deleteModel(m); }
};
struct ClpModel {
  Clp_Simplex* m = Clp_newModel();
  ClpModel() = default;
  ClpModel(const ClpModel&) = delete;
  ClpModel& operator=(const ClpModel&) = delete;
  ~ClpModel() { Clp_deleteModel(m); }
};

/// The programme in compressed sparse columns, as Clp and Cbc take it.
struct Programme {
  int rows = 0;
  int cols = 0;
  std::vector<CoinBigIndex> start{0};
  std::vector<int> index;
  std::vector<double> value;
  std::vector<double> col_lo, col_hi, obj, row_lo, row_hi;
};

}  // namespace

std::vector<std::size_t> greedy_cover(const std::vector<Ids>& sets, std::size_t num_elements,
                                      std::size_t required) {
  check_sets(sets, num_elements);
  return greedy(sets, std::vector<std::uint64_t>(num_elements, 1), required);
}

CoverResult solve_cover(const std::vector<Ids>& sets, std::size_t num_elements,
                        std::size_t precovered, const CoverParams& params) {
  params.validate();
  check_sets(sets, num_elements);
  const Clock::time_point t0 = Clock::now();
  CoverResult r;
  const double total = static_cast<double>(num_elements + precovered);
  const auto want =
      static_cast<std::size_t>(std::ceil(params.coverage_fraction * total - 1e-9 * total));
  r.required = want > precovered ? want - precovered : 0;
  if (r.required == 0) {
    r.status = CoverStatus::kNothingToCover;
    r.lp_bound = r.lower_bound = r.gap = 0.0;
    r.message = "the cells already covered meet the coverage fraction";
    r.time_s = seconds_since(t0);
    return r;
  }

  // Reductions: undominated columns, then cells grouped by the columns that see them.
  const std::vector<std::size_t> cols = undominated(sets, num_elements, params.prune_dominated);
  r.columns = cols.size();
  std::vector<Ids> viewers(num_elements);  // per cell: positions in `cols`
  for (std::size_t j = 0; j < cols.size(); ++j) {
    for (std::uint32_t e : sets[cols[j]]) viewers[e].push_back(static_cast<std::uint32_t>(j));
  }
  std::unordered_map<Ids, std::uint32_t, IdsHash> group_of;
  std::vector<const Ids*> group_viewers;
  std::vector<std::uint64_t> weight;
  std::size_t coverable = 0;
  for (std::size_t e = 0; e < num_elements; ++e) {
    if (viewers[e].empty()) continue;
    ++coverable;
    const auto [it, inserted] =
        group_of.emplace(viewers[e], static_cast<std::uint32_t>(weight.size()));
    if (inserted) {
      group_viewers.push_back(&it->first);
      weight.push_back(0);
    }
    ++weight[it->second];
  }
  if (r.required > coverable) {
    r.status = CoverStatus::kInfeasible;
    r.message = std::to_string(r.required) + " cells to cover, but the views see only " +
                std::to_string(coverable);
    r.time_s = seconds_since(t0);
    return r;
  }
  const bool full = r.required == coverable;  // every coverable cell: a plain cover

  // The reduced columns over the groups, and the greedy cover of them.
  std::vector<Ids> col_groups(cols.size());
  for (std::size_t g = 0; g < group_viewers.size(); ++g) {
    for (std::uint32_t j : *group_viewers[g])
      col_groups[j].push_back(static_cast<std::uint32_t>(g));
  }
  const std::vector<std::size_t> start = greedy(col_groups, weight, r.required);
  r.greedy_views = start.size();

  // A plain cover needs only the rows no other row dominates: a group whose views include
  // all the views of another group is covered whenever that one is.
  std::vector<Ids> rows_of = col_groups;  // per column: its rows in the programme
  std::size_t kept_rows = weight.size();
  if (full && params.prune_dominated) {
    const std::vector<std::uint8_t> dominated = dominated_rows(col_groups, group_viewers);
    std::vector<std::uint32_t> renumber(weight.size(), 0);
    kept_rows = 0;
    for (std::size_t g = 0; g < weight.size(); ++g) {
      renumber[g] = static_cast<std::uint32_t>(kept_rows);
      kept_rows += dominated[g] ? 0 : 1;
    }
    for (Ids& rows : rows_of) {
      Ids kept;
      for (std::uint32_t g : rows) {
        if (!dominated[g]) kept.push_back(renumber[g]);
      }
      rows.swap(kept);
    }
  }
  r.rows = kept_rows;

  // The programme. Rows: the kept groups (>= 1), or in a partial cover every group (x - y_g
  // >= 0) and the weight row (sum w_g y_g >= required). Columns: in a partial cover the y_g
  // first, then the x_j of the columns in play.
  const int G = static_cast<int>(kept_rows);
  const double inf = std::numeric_limits<double>::max();  // COIN_DBL_MAX
  const int num_rows = full ? G : G + 1;
  std::vector<double> row_lo(static_cast<std::size_t>(num_rows), full ? 1.0 : 0.0);
  std::vector<double> row_hi(static_cast<std::size_t>(num_rows), inf);
  if (!full) row_lo[static_cast<std::size_t>(G)] = static_cast<double>(r.required);
  auto add_x = [&](const std::vector<std::size_t>& which, Programme& p) {
    for (std::size_t j : which) {
      for (std::uint32_t g : rows_of[j]) {
        p.index.push_back(static_cast<int>(g));
        p.value.push_back(1.0);
      }
      p.start.push_back(static_cast<CoinBigIndex>(p.index.size()));
      p.obj.push_back(1.0);
      p.col_lo.push_back(0.0);
      p.col_hi.push_back(1.0);
    }
  };
  auto add_y = [&](Programme& p) {
    if (full) return;
    for (int g = 0; g < G; ++g) {
      p.index.push_back(g);
      p.value.push_back(-1.0);
      p.index.push_back(G);
      p.value.push_back(static_cast<double>(weight[static_cast<std::size_t>(g)]));
      p.start.push_back(static_cast<CoinBigIndex>(p.index.size()));
      p.obj.push_back(0.0);
      p.col_lo.push_back(0.0);
      p.col_hi.push_back(1.0);
    }
  };
  const int y_cols = full ? 0 : G;

  auto finish_with = [&](const std::vector<std::size_t>& reduced) {
    r.chosen.clear();
    for (std::size_t j : reduced) r.chosen.push_back(cols[j]);
    std::sort(r.chosen.begin(), r.chosen.end());
    std::vector<std::uint8_t> seen(num_elements, 0);
    r.covered = 0;
    for (std::size_t v : r.chosen) {
      for (std::uint32_t e : sets[v]) {
        r.covered += seen[e] ? 0 : 1;
        seen[e] = 1;
      }
    }
  };

  // The time limits count CPU seconds, as Clp and Cbc do by default: on a loaded machine a
  // wall-clock limit would make the result depend on the load.
  std::clock_t cpu0 = std::clock();
  double budget_s = params.lp_time_limit_s;
  auto cpu_left = [&] {
    return budget_s - static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  };

  // The LP relaxation over every column by column generation (Clp): a master LP over some
  // columns (first the greedy cover's), priced against the rest with its duals; a column
  // with reduced cost 1 - (sum of its rows' duals) < 0 enters, until none does. Before that,
  // each round's duals scaled to feasibility give Farley's bound, master / max_j (1 - d_j),
  // a lower bound on the LP's optimum.
  std::vector<std::size_t> master = start;
  std::vector<std::uint8_t> in_master(cols.size(), 0);
  for (std::size_t j : master) in_master[j] = 1;
  std::vector<double> reduced(cols.size(), 0.0);
  bool lp_done = false;
  double farley = 0.0;
  std::vector<double> x_lp;  // per master column (in `master` order)
  {
    ClpModel clp;
    Clp_setLogLevel(clp.m, 0);
    Programme p0;
    add_y(p0);
    add_x(master, p0);
    Clp_loadProblem(clp.m, static_cast<int>(p0.obj.size()), num_rows, p0.start.data(),
                    p0.index.data(), p0.value.data(), p0.col_lo.data(), p0.col_hi.data(),
                    p0.obj.data(), row_lo.data(), row_hi.data());
    Clp_setOptimizationDirection(clp.m, 1.0);
    // The all-slack basis is dual feasible (every cost >= 0): dual simplex first, then
    // primal simplex from the last basis after each round of entering columns.
    Clp_setMaximumSeconds(clp.m, std::max(cpu_left(), 1e-3));
    Clp_dual(clp.m, 0);
    for (;;) {
      if (!Clp_isProvenOptimal(clp.m)) break;
      const double* y = Clp_dualRowSolution(clp.m);
      double most_negative = 0.0;
      std::vector<std::pair<double, std::size_t>> entering;
      for (std::size_t j = 0; j < cols.size(); ++j) {
        double d = 1.0;
        for (std::uint32_t g : rows_of[j]) d -= y[g];
        reduced[j] = d;
        most_negative = std::min(most_negative, d);
        if (!in_master[j] && d < -1e-9) entering.push_back({d, j});
      }
      const double objective = Clp_objectiveValue(clp.m);
      farley = std::max(farley, objective / (1.0 - most_negative));
      if (entering.empty()) {
        lp_done = true;
        r.lp_bound = objective;
        const double* x = Clp_primalColumnSolution(clp.m);
        x_lp.assign(x + y_cols, x + y_cols + master.size());
        break;
      }
      if (cpu_left() <= 0.0) break;
      // The most negative first (ties to the lower index), a batch at a time.
      const std::size_t batch =
          std::min(entering.size(), std::max<std::size_t>(100, master.size() / 2));
      std::partial_sort(entering.begin(), entering.begin() + static_cast<long>(batch),
                        entering.end());
      std::vector<std::size_t> add;
      for (std::size_t k = 0; k < batch; ++k) add.push_back(entering[k].second);
      Programme p;
      add_x(add, p);
      Clp_addColumns(clp.m, static_cast<int>(add.size()), p.col_lo.data(), p.col_hi.data(),
                     p.obj.data(), p.start.data(), p.index.data(), p.value.data());
      for (std::size_t j : add) {
        in_master[j] = 1;
        master.push_back(j);
      }
      Clp_setMaximumSeconds(clp.m, std::max(cpu_left(), 1e-3));
      Clp_primal(clp.m, 0);
    }
  }
  r.lp_columns = master.size();

  // LP rounding: the columns the LP takes at >= t, completed greedily; the best of these
  // and the plain greedy cover is the incumbent.
  std::vector<std::size_t> best = start;
  if (lp_done) {
    std::vector<std::size_t> by_x(master.size());
    for (std::size_t k = 0; k < by_x.size(); ++k) by_x[k] = k;
    std::stable_sort(by_x.begin(), by_x.end(),
                     [&](std::size_t a, std::size_t b) { return x_lp[a] > x_lp[b]; });
    for (double t : {0.999, 0.5, 0.25, 1e-6}) {
      std::vector<std::size_t> fixed;
      for (std::size_t k : by_x) {
        if (x_lp[k] >= t) fixed.push_back(master[k]);
      }
      const std::vector<std::size_t> rounded = greedy(col_groups, weight, r.required, fixed);
      if (rounded.size() < best.size()) best = rounded;
    }
  }
  r.rounding_views = best.size();

  // The integer programme by Cbc over the columns that can be in a cover smaller than the
  // incumbent: for any cover, views >= LP + the sum of its columns' reduced costs, so a column
  // with LP + d_j > incumbent - 1 is in none (exact). If their matrix has more than
  // max_ilp_nonzeros entries, those of least reduced cost up to it: Cbc's result is then a
  // cover, not a proof.
  const double incumbent = static_cast<double>(best.size());
  std::vector<std::size_t> in_play;
  bool exact = lp_done;
  if (lp_done) {
    std::size_t nonzeros = 0;
    for (std::size_t j = 0; j < cols.size(); ++j) {
      if (r.lp_bound + reduced[j] <= incumbent - 1.0 + 1e-6) {
        in_play.push_back(j);
        nonzeros += rows_of[j].size();
      }
    }
    if (params.max_ilp_nonzeros > 0 && nonzeros > params.max_ilp_nonzeros) {
      exact = false;
      std::stable_sort(in_play.begin(), in_play.end(),
                       [&](std::size_t a, std::size_t b) { return reduced[a] < reduced[b]; });
      std::size_t keep = 0;
      nonzeros = 0;
      while (keep < in_play.size() &&
             nonzeros + rows_of[in_play[keep]].size() <= params.max_ilp_nonzeros) {
        nonzeros += rows_of[in_play[keep++]].size();
      }
      in_play.resize(keep);
      std::sort(in_play.begin(), in_play.end());
    }
  }
  r.ilp_columns = in_play.size();
  cpu0 = std::clock();  // the integer programme's own budget
  budget_s = params.time_limit_s;
  bool proven = false;
  double bound = -inf;
  if (!lp_done) {
    r.message = "Clp: the LP relaxation did not finish within its time limit (" +
                std::to_string(master.size()) + " of " + std::to_string(cols.size()) +
                " columns in its master): the greedy cover";
  } else if (in_play.empty()) {
    proven = true;  // no column can be in a smaller cover
    r.message = "the LP bound proves the incumbent optimal";
  } else {
    Programme p;
    add_y(p);
    add_x(in_play, p);
    r.nonzeros = p.index.size();
    CbcModel cbc;
    Cbc_loadProblem(cbc.m, static_cast<int>(p.obj.size()), num_rows, p.start.data(), p.index.data(),
                    p.value.data(), p.col_lo.data(), p.col_hi.data(), p.obj.data(), row_lo.data(),
                    row_hi.data());
    Cbc_setObjSense(cbc.m, 1.0);
    for (int j = 0; j < static_cast<int>(p.obj.size()); ++j) Cbc_setInteger(cbc.m, j);
    Cbc_setLogLevel(cbc.m, 0);
    Cbc_setParameter(cbc.m, "log", "0");
    Cbc_setParameter(cbc.m, "slog", "0");
    Cbc_setParameter(cbc.m, "threads", "0");  // one thread: deterministic
    Cbc_setMaximumSeconds(cbc.m, cpu_left());
    // No MIP start: Cbc 2.10's skips its own root heuristics, which beat greedy (on
    // paper_room 13 views against 19), and it then spent minutes at the root.
    Cbc_solve(cbc.m);
    const double* x = Cbc_bestSolution(cbc.m);
    if (x != nullptr) {
      std::vector<std::size_t> found;
      for (std::size_t k = 0; k < in_play.size(); ++k) {
        if (x[static_cast<std::size_t>(y_cols) + k] > 0.5) found.push_back(in_play[k]);
      }
      if (found.size() < best.size()) best = found;
    }
    const bool cbc_proven = Cbc_isProvenOptimal(cbc.m) != 0;
    // Within the columns in play Cbc's bound holds; a cover beyond them has at least the
    // incumbent's views (exact) or is unknown (restricted).
    bound = Cbc_getBestPossibleObjValue(cbc.m);
    if (exact) {
      proven = cbc_proven;
      bound = std::min(bound, incumbent);
    } else {
      bound = -inf;
    }
    r.message = "Cbc over " + std::to_string(in_play.size()) + " of " +
                std::to_string(cols.size()) + " columns: " +
                std::string(cbc_proven ? "optimal among them"
                            : Cbc_isSecondsLimitReached(cbc.m)
                                ? "stopped by the time limit"
                                : "stopped, status " + std::to_string(Cbc_status(cbc.m))) +
                " after " + std::to_string(Cbc_getNodeCount(cbc.m)) + " nodes";
  }
  finish_with(best);
  const double views = static_cast<double>(r.chosen.size());
  // The objective is a count: every bound rounds up.
  const double lp_int =
      lp_done ? std::ceil(r.lp_bound - 1e-6) : std::max(1.0, std::ceil(farley - 1e-6));
  const double bb = bound > -inf ? std::ceil(bound - 1e-6) : lp_int;
  r.lower_bound = proven ? views : std::min(views, std::max(lp_int, bb));
  r.gap = views > 0.0 ? (views - r.lower_bound) / views : 0.0;
  if (r.lower_bound >= views) {
    r.status = CoverStatus::kOptimal;
  } else {
    r.status = exact || !lp_done ? CoverStatus::kTimeLimit : CoverStatus::kRestricted;
  }
  r.time_s = seconds_since(t0);
  return r;
}

}  // namespace harmex::oracle
