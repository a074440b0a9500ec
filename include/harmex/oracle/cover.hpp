// The offline oracle's choice of views: the fewest views that together see a required share
// of the surface, a minimum set cover solved as an integer programme by COIN-OR Cbc, its LP
// relaxation by Clp (design/exploration-planners.md, "An offline oracle for a known world").
//
//   minimise  sum_v x_v
//   subject to  sum_{v sees c} x_v >= 1        for every target cell c   (coverage_fraction 1)
//   or          sum_{v sees c} x_v >= y_c,  sum_c y_c >= required        (a partial cover)
//   x_v, y_c in {0, 1}.
//
// Before the solve, exact reductions: a view whose cells another view also sees (a subset,
// or the same set at a higher index) is dropped, since swapping it for that view keeps any
// cover a cover with no more views; cells seen by exactly the same views become one row (a
// partial cover weighs its y by the cell count); in a plain cover, a row whose views include
// all the views of another row is dropped (covering that one covers it).
//
// The LP relaxation over every view is solved by column generation: a master LP over the
// greedy cover's views (most new cells first, ties to the lower index), priced against all
// the others with its duals until no view has a negative reduced cost; its optimum is a lower
// bound on the number of views of any cover. Rounding its solution (the views it takes at
// >= t, completed greedily) gives the incumbent. Cbc then solves the integer programme over
// the views that can be in a cover smaller than the incumbent (LP + reduced cost <=
// incumbent - 1: exact); where their matrix has more than max_ilp_nonzeros entries it takes
// those of least reduced cost, and its answer is a cover but no proof (status kRestricted,
// the gap from the LP bound). The greedy or rounded cover is kept where Cbc has nothing better.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace harmex::oracle {

struct CoverParams {
  /// Cover at least this share of all the cells to cover (those already covered count),
  /// in (0, 1].
  double coverage_fraction = 1.0;
  /// The integer programme's budget (Cbc's branch and cut), in CPU seconds (Cbc's own
  /// clock, not the wall: a loaded machine does not change the result), > 0. A solve it
  /// stops reports its gap; only a solve that finishes within it is the same everywhere (Cbc
  /// runs one thread).
  double time_limit_s = 60.0;
  /// The LP relaxation's budget (Clp's column generation), CPU seconds, > 0; it stops with
  /// Farley's bound instead of the LP's optimum. The bound is worth the wait: two_floors'
  /// LP (51,334 views, 13,129 rows) takes about 75 s.
  double lp_time_limit_s = 300.0;
  /// Drop dominated views and rows before the solve (exact: the optimum is unchanged).
  bool prune_dominated = true;
  /// The largest integer programme (matrix entries) Cbc gets: beyond it, the views of least
  /// reduced cost up to it. Cbc's root (its LP, cuts, feasibility pump) grows with the
  /// matrix: on maze (9,087 rows) it left the root with no cover better than LP rounding's 88
  /// views from 4,000 views (612k entries) in a minute, found 80 from 2,000 and 76 from 1,000
  /// (153k). 0: no limit.
  std::size_t max_ilp_nonzeros = 250000;
  /// Throws InvalidArgument naming the field ("cover.coverage_fraction: ...").
  void validate() const;
};

enum class CoverStatus {
  kOptimal,         ///< the chosen views are proven fewest
  kTimeLimit,       ///< stopped by the time limit: a cover, `gap` from the best bound
  kRestricted,      ///< the integer programme saw only some views: a cover, no proof
  kNothingToCover,  ///< what is already covered meets the fraction: no view needed
  kInfeasible,      ///< the sets cannot cover the required number of cells
};

/// "optimal", "time_limit", "restricted", "nothing_to_cover", "infeasible".
const char* to_string(CoverStatus s);

struct CoverResult {
  CoverStatus status = CoverStatus::kInfeasible;
  std::vector<std::size_t> chosen;  ///< indices into the sets, ascending
  std::size_t required = 0;         ///< cells the chosen sets had to cover
  std::size_t covered = 0;          ///< cells they cover
  /// The LP relaxation's optimum over every view: no cover has fewer views (NaN if the
  /// column generation did not finish within lp_time_limit_s).
  double lp_bound = std::numeric_limits<double>::quiet_NaN();
  /// The best proven lower bound on the number of views (an integer; >= ceil(lp_bound);
  /// without the LP, Farley's bound from the last duals).
  double lower_bound = std::numeric_limits<double>::quiet_NaN();
  /// (views - lower_bound) / views: 0 when optimal.
  double gap = std::numeric_limits<double>::quiet_NaN();
  std::size_t greedy_views = 0;    ///< the greedy cover's size
  std::size_t rounding_views = 0;  ///< the best of greedy and LP rounding: Cbc's to beat
  std::size_t columns = 0;         ///< views left after dropping dominated ones
  std::size_t rows = 0;            ///< rows of the programme (groups of cells)
  std::size_t lp_columns = 0;      ///< views in the column generation's last master LP
  std::size_t ilp_columns = 0;     ///< views the integer programme took
  std::size_t nonzeros = 0;        ///< matrix entries of the integer programme
  double time_s = 0.0;
  std::string message;  ///< what the solver said, in words
};

/// The fewest of `sets` (each the ascending ids, below num_elements, of the cells it covers)
/// that cover at least ceil(coverage_fraction * (num_elements + precovered)) - precovered of
/// the num_elements cells, `precovered` other cells being covered already. Throws
/// InvalidArgument for an id out of range or a set not strictly ascending.
CoverResult solve_cover(const std::vector<std::vector<std::uint32_t>>& sets,
                        std::size_t num_elements, std::size_t precovered,
                        const CoverParams& params);

/// The greedy cover of the same problem (no reductions, no solver), ascending.
std::vector<std::size_t> greedy_cover(const std::vector<std::vector<std::uint32_t>>& sets,
                                      std::size_t num_elements, std::size_t required);

}  // namespace harmex::oracle
