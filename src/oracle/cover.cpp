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
}

const char* to_string(CoverStatus s) {
  switch (s) {
    case CoverStatus::kOptimal:
      return "optimal";
    case CoverStatus::kTimeLimit:
      return "time_limit";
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

/// Greedy weighted partial cover: columns (row ids each), row weights; picks the column with
/// the most uncovered weight (ties to the lower index) until `required` weight is covered,
/// then drops picks that became redundant (latest first). Returns column indices, ascending.
std::vector<std::size_t> greedy(const std::vector<Ids>& columns,
                                const std::vector<std::uint64_t>& weight, std::uint64_t required) {
  std::vector<std::uint8_t> covered(weight.size(), 0);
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
  std::vector<std::size_t> picks;
  std::uint64_t done = 0;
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

  // The integer programme: x_j for the columns (0..J-1), then in a partial cover y_g.
  const int J = static_cast<int>(cols.size());
  const int G = static_cast<int>(kept_rows);
  const double inf = std::numeric_limits<double>::max();  // COIN_DBL_MAX
  Programme lp;
  lp.rows = full ? G : G + 1;
  for (int j = 0; j < J; ++j) {
    for (std::uint32_t g : rows_of[j]) {
      lp.index.push_back(static_cast<int>(g));
      lp.value.push_back(1.0);
    }
    lp.start.push_back(static_cast<CoinBigIndex>(lp.index.size()));
    lp.obj.push_back(1.0);
  }
  if (!full) {
    for (int g = 0; g < G; ++g) {
      lp.index.push_back(g);
      lp.value.push_back(-1.0);
      lp.index.push_back(G);
      lp.value.push_back(static_cast<double>(weight[g]));
      lp.start.push_back(static_cast<CoinBigIndex>(lp.index.size()));
      lp.obj.push_back(0.0);
    }
  }
  lp.cols = static_cast<int>(lp.obj.size());
  lp.col_lo.assign(lp.cols, 0.0);
  lp.col_hi.assign(lp.cols, 1.0);
  lp.row_lo.assign(lp.rows, full ? 1.0 : 0.0);
  if (!full) lp.row_lo[G] = static_cast<double>(r.required);
  lp.row_hi.assign(lp.rows, inf);
  r.nonzeros = lp.index.size();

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

  // The LP relaxation by Clp's dual simplex (the all-slack basis is dual feasible: every
  // cost is >= 0). The time limit counts CPU seconds, as Clp and Cbc do by default: on a
  // loaded machine a wall-clock limit would make the result depend on the load.
  const std::clock_t cpu0 = std::clock();
  {
    ClpModel clp;
    Clp_setLogLevel(clp.m, 0);
    Clp_loadProblem(clp.m, lp.cols, lp.rows, lp.start.data(), lp.index.data(), lp.value.data(),
                    lp.col_lo.data(), lp.col_hi.data(), lp.obj.data(), lp.row_lo.data(),
                    lp.row_hi.data());
    Clp_setOptimizationDirection(clp.m, 1.0);
    Clp_setMaximumSeconds(clp.m, params.time_limit_s);
    Clp_dual(clp.m, 0);
    if (Clp_isProvenOptimal(clp.m)) {
      r.lp_bound = Clp_objectiveValue(clp.m);
    } else {
      finish_with(start);
      r.status = CoverStatus::kTimeLimit;
      r.lower_bound = 0.0;
      r.gap = r.chosen.empty() ? 0.0 : 1.0;
      r.message = "Clp: the LP relaxation did not finish (status " +
                  std::to_string(Clp_status(clp.m)) + "): the greedy cover";
      r.time_s = seconds_since(t0);
      return r;
    }
  }

  // Branch and cut by Cbc, one thread (deterministic), for what is left of the time limit.
  // Not from the greedy cover: Cbc 2.10's MIP start skips its own root heuristics (on
  // paper_room they find 13 views where the greedy has 19) and spent minutes at the root.
  const double left_s =
      params.time_limit_s - static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  std::vector<std::size_t> best = start;
  bool proven = false;
  double bound = -inf;
  if (left_s > 0.0) {
    CbcModel cbc;
    Cbc_loadProblem(cbc.m, lp.cols, lp.rows, lp.start.data(), lp.index.data(), lp.value.data(),
                    lp.col_lo.data(), lp.col_hi.data(), lp.obj.data(), lp.row_lo.data(),
                    lp.row_hi.data());
    Cbc_setObjSense(cbc.m, 1.0);
    for (int j = 0; j < lp.cols; ++j) Cbc_setInteger(cbc.m, j);
    Cbc_setLogLevel(cbc.m, 0);
    Cbc_setParameter(cbc.m, "log", "0");
    Cbc_setParameter(cbc.m, "slog", "0");
    Cbc_setParameter(cbc.m, "threads", "0");
    Cbc_setMaximumSeconds(cbc.m, left_s);  // CPU seconds, Cbc's default time mode
    Cbc_solve(cbc.m);
    const double* x = Cbc_bestSolution(cbc.m);
    if (x != nullptr) {
      std::vector<std::size_t> found;
      for (int j = 0; j < J; ++j) {
        if (x[j] > 0.5) found.push_back(static_cast<std::size_t>(j));
      }
      if (found.size() <= best.size()) best = found;
    }
    proven = Cbc_isProvenOptimal(cbc.m) != 0 && x != nullptr;
    bound = Cbc_getBestPossibleObjValue(cbc.m);
    r.message = "Cbc: " +
                std::string(proven ? "integer optimum"
                            : Cbc_isSecondsLimitReached(cbc.m)
                                ? "stopped by the time limit"
                                : "stopped, status " + std::to_string(Cbc_status(cbc.m))) +
                " after " + std::to_string(Cbc_getNodeCount(cbc.m)) + " nodes";
  } else {
    r.message = "the LP relaxation used the whole time limit: the greedy cover";
  }
  finish_with(best);
  const double views = static_cast<double>(r.chosen.size());
  // The objective is a count: every bound rounds up.
  const double lp_int = std::ceil(r.lp_bound - 1e-6);
  const double bb = std::isfinite(bound) && bound > -inf ? std::ceil(bound - 1e-6) : lp_int;
  r.lower_bound = proven ? views : std::min(views, std::max(lp_int, bb));
  r.gap = views > 0.0 ? (views - r.lower_bound) / views : 0.0;
  r.status = r.lower_bound >= views ? CoverStatus::kOptimal : CoverStatus::kTimeLimit;
  r.time_s = seconds_since(t0);
  return r;
}

}  // namespace harmex::oracle
