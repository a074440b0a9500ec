// oracle::solve_cover: set covers with known optima (one greedy gets wrong), partial covers,
// what is covered already, the bounds, and agreement with exhaustive search on seeded
// random instances.
#include "harmex/oracle/cover.hpp"

#include <Clp_C_Interface.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "harmex/core/error.hpp"
#include "harmex/core/seeded_random.hpp"

namespace harmex::oracle {
namespace {

using Sets = std::vector<std::vector<std::uint32_t>>;

std::size_t covered_by(const Sets& sets, const std::vector<std::size_t>& chosen, std::size_t n) {
  std::vector<std::uint8_t> seen(n, 0);
  for (std::size_t j : chosen) {
    for (std::uint32_t e : sets[j]) seen[e] = 1;
  }
  return static_cast<std::size_t>(std::count(seen.begin(), seen.end(), 1));
}

/// Two rows of 7; the rows are the optimum (2 sets), and greedy takes the three sets that
/// split the columns 4 + 2 + 1 (8 > 7 elements first).
Sets greedy_trap() {
  Sets s(5);
  for (std::uint32_t e = 0; e < 7; ++e) s[0].push_back(e);   // row 1
  for (std::uint32_t e = 7; e < 14; ++e) s[1].push_back(e);  // row 2
  s[2] = {0, 1, 2, 3, 7, 8, 9, 10};
  s[3] = {4, 5, 11, 12};
  s[4] = {6, 13};
  return s;
}

TEST(Cover, FindsTheOptimumWhereGreedyDoesNot) {
  const Sets sets = greedy_trap();
  EXPECT_EQ(greedy_cover(sets, 14, 14), (std::vector<std::size_t>{2, 3, 4}));
  const CoverResult r = solve_cover(sets, 14, 0, CoverParams{});
  EXPECT_EQ(r.status, CoverStatus::kOptimal) << r.message;
  EXPECT_EQ(r.chosen, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(r.covered, 14u);
  EXPECT_EQ(r.required, 14u);
  EXPECT_EQ(r.greedy_views, 3u);
  EXPECT_DOUBLE_EQ(r.lower_bound, 2.0);
  EXPECT_DOUBLE_EQ(r.gap, 0.0);
  EXPECT_LE(r.lp_bound, 2.0 + 1e-9);
  EXPECT_GE(r.lp_bound, 14.0 / 8.0 - 1e-9);  // no set has more than 8 of the 14
}

TEST(Cover, DominatedSetsAreDroppedAndIdenticalCellsMerged) {
  Sets sets = greedy_trap();
  sets.push_back({0, 1});     // inside row 1
  sets.push_back({7, 8, 9});  // inside row 2
  sets.push_back(sets[0]);    // a copy of row 1: the lower index stays
  sets.push_back({});         // sees nothing
  const CoverResult r = solve_cover(sets, 14, 0, CoverParams{});
  EXPECT_EQ(r.chosen, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(r.columns, 5u);  // the trap's five
  // Cells by the sets that see them: {0,1,2,3}, {4,5}, {6} in row 1, the same in row 2.
  // Every group of row 1 includes row 1's set, so none dominates another: 6 rows.
  EXPECT_EQ(r.rows, 6u);
  CoverParams keep;
  keep.prune_dominated = false;
  const CoverResult k = solve_cover(sets, 14, 0, keep);
  EXPECT_EQ(k.columns, sets.size() - 1);  // only the empty set goes
  EXPECT_EQ(k.chosen.size(), 2u);
}

TEST(Cover, APartialCoverAndCellsCoveredAlreadyLowerWhatIsRequired) {
  // Ten cells; one set sees five, the others one each.
  Sets sets{{0, 1, 2, 3, 4}, {5}, {6}, {7}, {8}, {9}};
  CoverParams p;
  p.coverage_fraction = 0.5;
  CoverResult r = solve_cover(sets, 10, 0, p);
  EXPECT_EQ(r.required, 5u);
  EXPECT_EQ(r.chosen, (std::vector<std::size_t>{0}));
  EXPECT_EQ(r.status, CoverStatus::kOptimal);
  // 0.7 of 10: the big set and two singles.
  p.coverage_fraction = 0.7;
  r = solve_cover(sets, 10, 0, p);
  EXPECT_EQ(r.required, 7u);
  EXPECT_EQ(r.chosen.size(), 3u);
  EXPECT_GE(r.covered, 7u);
  EXPECT_LE(r.lp_bound, 3.0 + 1e-9);
  // Four more cells covered already (14 in all): 0.7 of 14 is 9.8, so 10 - 4 = 6 of these.
  r = solve_cover(sets, 10, 4, p);
  EXPECT_EQ(r.required, 6u);
  EXPECT_EQ(r.chosen.size(), 2u);
  // Enough covered already: nothing to do.
  r = solve_cover(sets, 10, 30, p);
  EXPECT_EQ(r.status, CoverStatus::kNothingToCover);
  EXPECT_TRUE(r.chosen.empty());
  // A fraction of exactly 1 of everything.
  r = solve_cover(sets, 10, 0, CoverParams{});
  EXPECT_EQ(r.chosen.size(), 6u);
  EXPECT_DOUBLE_EQ(r.lp_bound, 6.0);
}

TEST(Cover, CellsNoSetSeesMakeAFullCoverInfeasible) {
  const Sets sets{{0, 1}, {1, 2}};
  const CoverResult r = solve_cover(sets, 4, 0, CoverParams{});
  EXPECT_EQ(r.status, CoverStatus::kInfeasible);
  EXPECT_TRUE(r.chosen.empty());
  CoverParams p;
  p.coverage_fraction = 0.75;
  EXPECT_EQ(solve_cover(sets, 4, 0, p).chosen.size(), 2u);
}

TEST(Cover, BadInputIsAnError) {
  EXPECT_THROW(solve_cover({{1, 0}}, 2, 0, CoverParams{}), InvalidArgument);
  EXPECT_THROW(solve_cover({{0, 0}}, 2, 0, CoverParams{}), InvalidArgument);
  EXPECT_THROW(solve_cover({{0, 2}}, 2, 0, CoverParams{}), InvalidArgument);
  CoverParams p;
  p.coverage_fraction = 0.0;
  EXPECT_THROW(p.validate(), InvalidArgument);
  p.coverage_fraction = 1.5;
  EXPECT_THROW(p.validate(), InvalidArgument);
  p = {};
  p.time_limit_s = 0.0;
  try {
    p.validate();
    FAIL() << "a zero time limit passed";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cover.time_limit_s"), std::string::npos);
  }
}

/// The fewest sets covering at least `required` of n elements, by trying every subset.
std::size_t exhaustive_minimum(const Sets& sets, std::size_t n, std::size_t required) {
  std::size_t best = sets.size() + 1;
  for (std::uint32_t mask = 0; mask < (1u << sets.size()); ++mask) {
    std::vector<std::size_t> chosen;
    for (std::size_t j = 0; j < sets.size(); ++j) {
      if (mask & (1u << j)) chosen.push_back(j);
    }
    if (chosen.size() < best && covered_by(sets, chosen, n) >= required) best = chosen.size();
  }
  return best;
}

TEST(Cover, AgreesWithExhaustiveSearchOnRandomInstances) {
  std::mt19937_64 rng(stream_seed(7, "oracle.cover"));
  int greedy_worse = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 8 + uniform_below(rng, 10);
    const std::size_t m = 6 + uniform_below(rng, 8);
    Sets sets(m);
    for (auto& s : sets) {
      for (std::uint32_t e = 0; e < n; ++e) {
        if (uniform_unit(rng) < 0.3) s.push_back(e);
      }
    }
    // Every element in some set, so a full cover exists.
    for (std::uint32_t e = 0; e < n; ++e) {
      auto& s = sets[uniform_below(rng, m)];
      if (!std::binary_search(s.begin(), s.end(), e))
        s.insert(std::upper_bound(s.begin(), s.end(), e), e);
    }
    CoverParams p;
    p.coverage_fraction = trial % 2 == 0 ? 1.0 : 0.8;
    const CoverResult r = solve_cover(sets, n, 0, p);
    ASSERT_EQ(r.status, CoverStatus::kOptimal) << trial << ": " << r.message;
    EXPECT_EQ(r.chosen.size(), exhaustive_minimum(sets, n, r.required)) << trial;
    EXPECT_GE(covered_by(sets, r.chosen, n), r.required) << trial;
    EXPECT_EQ(r.covered, covered_by(sets, r.chosen, n));
    EXPECT_LE(r.lp_bound, static_cast<double>(r.chosen.size()) + 1e-9) << trial;
    EXPECT_GE(r.greedy_views, r.chosen.size());
    const std::vector<std::size_t> g = greedy_cover(sets, n, r.required);
    EXPECT_GE(covered_by(sets, g, n), r.required);
    greedy_worse += g.size() > r.chosen.size() ? 1 : 0;
  }
  // Some of these instances fool greedy, so the solver is doing more than greedy does.
  EXPECT_GT(greedy_worse, 0);
}

/// A seeded random instance: n cells, m sets each seeing a cell with probability p, every
/// cell in some set.
Sets random_sets(std::mt19937_64& rng, std::size_t n, std::size_t m, double p) {
  Sets sets(m);
  for (auto& s : sets) {
    for (std::uint32_t e = 0; e < n; ++e) {
      if (uniform_unit(rng) < p) s.push_back(e);
    }
  }
  for (std::uint32_t e = 0; e < n; ++e) {
    auto& s = sets[uniform_below(rng, m)];
    if (!std::binary_search(s.begin(), s.end(), e)) {
      s.insert(std::upper_bound(s.begin(), s.end(), e), e);
    }
  }
  return sets;
}

/// The LP relaxation of the plain cover (no reductions) solved in one go by Clp.
double full_lp(const Sets& sets, std::size_t n) {
  std::vector<CoinBigIndex> start{0};
  std::vector<int> index;
  std::vector<double> value, lo(sets.size(), 0.0), hi(sets.size(), 1.0), obj(sets.size(), 1.0);
  for (const auto& s : sets) {
    for (std::uint32_t e : s) {
      index.push_back(static_cast<int>(e));
      value.push_back(1.0);
    }
    start.push_back(static_cast<CoinBigIndex>(index.size()));
  }
  std::vector<double> row_lo(n, 1.0), row_hi(n, std::numeric_limits<double>::max());
  Clp_Simplex* clp = Clp_newModel();
  Clp_setLogLevel(clp, 0);
  Clp_loadProblem(clp, static_cast<int>(sets.size()), static_cast<int>(n), start.data(),
                  index.data(), value.data(), lo.data(), hi.data(), obj.data(), row_lo.data(),
                  row_hi.data());
  Clp_dual(clp, 0);
  const double v = Clp_isProvenOptimal(clp) ? Clp_objectiveValue(clp) : -1.0;
  Clp_deleteModel(clp);
  return v;
}

TEST(Cover, ColumnGenerationReachesTheLpOverEverySet) {
  std::mt19937_64 rng(stream_seed(5, "oracle.cover.lp"));
  for (int trial = 0; trial < 3; ++trial) {
    const std::size_t n = 80, m = 400;
    const Sets sets = random_sets(rng, n, m, 0.05);
    CoverParams p;
    p.time_limit_s = 0.2;  // the LP takes milliseconds; the integer programme is not at issue
    const CoverResult r = solve_cover(sets, n, 0, p);
    ASSERT_TRUE(std::isfinite(r.lp_bound)) << r.message;
    EXPECT_NEAR(r.lp_bound, full_lp(sets, n), 1e-6) << trial;
    EXPECT_LE(r.lp_columns, r.columns);
    EXPECT_LE(r.lower_bound, static_cast<double>(r.chosen.size()));
    EXPECT_LE(r.rounding_views, r.greedy_views);
    EXPECT_LE(r.chosen.size(), r.rounding_views);
    EXPECT_EQ(r.covered, n);
  }
}

TEST(Cover, AnLpStoppedEarlyLeavesFarleysBoundAndTheGreedyCover) {
  std::mt19937_64 rng(stream_seed(5, "oracle.cover.lp"));
  const Sets sets = random_sets(rng, 80, 400, 0.05);
  CoverParams p;
  p.lp_time_limit_s = 1e-9;  // one master solve, then out of time
  const CoverResult r = solve_cover(sets, 80, 0, p);
  EXPECT_EQ(r.status, CoverStatus::kTimeLimit);
  EXPECT_TRUE(std::isnan(r.lp_bound));
  EXPECT_EQ(r.chosen.size(), r.greedy_views);
  EXPECT_EQ(covered_by(sets, r.chosen, 80), 80u);
  // Farley's bound from the first master's duals: below the LP's optimum, and at least 1.
  EXPECT_GE(r.lower_bound, 1.0);
  EXPECT_LE(r.lower_bound, std::ceil(full_lp(sets, 80) - 1e-6));
  EXPECT_GT(r.gap, 0.0);
}

TEST(Cover, AnIntegerProgrammeOverTooFewColumnsIsACoverButNoProof) {
  std::mt19937_64 rng(stream_seed(9, "oracle.cover.restricted"));
  int restricted = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Sets sets = random_sets(rng, 40, 60, 0.1);
    CoverParams p;
    p.max_ilp_nonzeros = 12;  // about 3 of these sets
    const CoverResult r = solve_cover(sets, 40, 0, p);
    EXPECT_LE(r.nonzeros, 12u);
    EXPECT_EQ(covered_by(sets, r.chosen, 40), 40u);
    const CoverResult all = solve_cover(sets, 40, 0, CoverParams{});
    ASSERT_EQ(all.status, CoverStatus::kOptimal);
    EXPECT_GE(r.chosen.size(), all.chosen.size());
    if (r.status == CoverStatus::kRestricted) {
      ++restricted;
      EXPECT_DOUBLE_EQ(r.lower_bound, std::ceil(r.lp_bound - 1e-6));
      EXPECT_GT(r.gap, 0.0);
    } else {
      // Proven only by the LP bound itself.
      EXPECT_EQ(r.status, CoverStatus::kOptimal);
      EXPECT_EQ(r.chosen.size(), all.chosen.size());
      EXPECT_DOUBLE_EQ(std::ceil(r.lp_bound - 1e-6), static_cast<double>(r.chosen.size()));
    }
  }
  EXPECT_GT(restricted, 0);
}

}  // namespace
}  // namespace harmex::oracle
