// oracle::solve_open_tour and the geodesic distances: tours on a line (known optima), against
// exhaustive search on seeded random instances, the spanning-tree bound, and grid distances
// that agree with plan::astar.
#include "harmex/oracle/tour.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "art_world.hpp"
#include "harmex/core/error.hpp"
#include "harmex/core/seeded_random.hpp"
#include "harmex/plan/astar.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::oracle {
namespace {

using Matrix = std::vector<std::vector<double>>;

Matrix line_metric(const std::vector<double>& x) {
  Matrix d(x.size(), std::vector<double>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < x.size(); ++j) d[i][j] = std::abs(x[i] - x[j]);
  }
  return d;
}

double length_of(const Matrix& d, const std::vector<std::size_t>& p) {
  double s = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) s += d[p[k - 1]][p[k]];
  return s;
}

bool is_open_tour(const std::vector<std::size_t>& order, std::size_t n) {
  if (order.size() != n || order.front() != 0) return false;
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i) {
    if (sorted[i] != i) return false;
  }
  return true;
}

TEST(Tour, OnALineGoesToTheNearSideFirst) {
  // Start at 0; stops at 1, -1.5, 3. Nearest neighbour: 1, 3, -1.5 (7.5); the best tour takes
  // -1.5 first: 1.5 + 2.5 + 2 = 6.
  const Matrix d = line_metric({0.0, 1.0, -1.5, 3.0});
  const OpenTour t = solve_open_tour(d);
  EXPECT_DOUBLE_EQ(t.nearest_neighbour_length, 7.5);
  EXPECT_DOUBLE_EQ(t.length, 6.0);
  EXPECT_EQ(t.order, (std::vector<std::size_t>{0, 2, 1, 3}));
  EXPECT_DOUBLE_EQ(length_of(d, t.order), t.length);
  EXPECT_GT(t.improving_moves, 0);
  // The spanning tree of points on a line is their span.
  EXPECT_DOUBLE_EQ(t.lower_bound, 4.5);
  // From one end: straight along.
  const OpenTour end = solve_open_tour(line_metric({0.0, 3.0, 1.0, 2.0}));
  EXPECT_EQ(end.order, (std::vector<std::size_t>{0, 2, 3, 1}));
  EXPECT_DOUBLE_EQ(end.length, 3.0);
  EXPECT_DOUBLE_EQ(end.lower_bound, 3.0);
}

TEST(Tour, TrivialAndBadMatrices) {
  EXPECT_TRUE(solve_open_tour({}).order.empty());
  const OpenTour one = solve_open_tour({{0.0}});
  EXPECT_EQ(one.order, (std::vector<std::size_t>{0}));
  EXPECT_DOUBLE_EQ(one.length, 0.0);
  EXPECT_THROW(solve_open_tour({{0.0, 1.0}}), InvalidArgument);
  EXPECT_THROW(solve_open_tour({{0.0, -1.0}, {-1.0, 0.0}}), InvalidArgument);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(solve_open_tour({{0.0, inf}, {inf, 0.0}}), InvalidArgument);
}

TEST(Tour, BetweenTheSpanningTreeAndNearestNeighbourAndNearTheOptimum) {
  std::mt19937_64 rng(stream_seed(3, "oracle.tour"));
  int optimal = 0;
  const int trials = 30;
  for (int trial = 0; trial < trials; ++trial) {
    const std::size_t n = 3 + uniform_below(rng, 6);  // up to 8 nodes: 7! orders
    std::vector<Eigen::Vector2d> p(n);
    for (auto& q : p) q = Eigen::Vector2d(uniform_unit(rng), uniform_unit(rng)) * 10.0;
    Matrix d(n, std::vector<double>(n));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) d[i][j] = (p[i] - p[j]).norm();
    }
    const OpenTour t = solve_open_tour(d);
    ASSERT_TRUE(is_open_tour(t.order, n)) << trial;
    EXPECT_NEAR(length_of(d, t.order), t.length, 1e-9);
    EXPECT_LE(t.length, t.nearest_neighbour_length + 1e-9);
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    double best = std::numeric_limits<double>::infinity();
    do {
      best = std::min(best, length_of(d, perm));
    } while (std::next_permutation(perm.begin() + 1, perm.end()));
    EXPECT_GE(t.length, best - 1e-9);
    EXPECT_LE(t.lower_bound, best + 1e-9);
    EXPECT_NEAR(t.lower_bound, spanning_tree_weight(d), 1e-12);
    optimal += t.length <= best + 1e-9 ? 1 : 0;
  }
  // 2-opt and Or-opt are near-optimal at this size: most tours are the optimum.
  EXPECT_GE(optimal, trials * 8 / 10);
}

TEST(Tour, GeodesicDistancesAreTheAStarPathLengths) {
  const sim::World world(testing::l_rooms());
  const sim::GroundTruth truth(world);
  const map::DenseGrid grid = free_space_grid(truth);
  EXPECT_EQ(grid.count(map::CellState::kFree), truth.reachable_cells());
  const std::vector<map::CellIndex> cells{{2, 2, 2}, {6, 6, 2}, {1, 1, 1}, {5, 4, 2}, {7, 7, 3}};
  const Matrix d = geodesic_distances(grid, cells, TourParams{});
  // Through the door by hand: (2,2) to (5,3) is one diagonal and two straight steps, then
  // two straight steps through the door (diagonals there would cut its corners), then one
  // diagonal to (6,6): 4 + 2 sqrt(2) cells.
  EXPECT_NEAR(d[0][1], 0.2 * (4.0 + 2.0 * std::sqrt(2.0)), 1e-12);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_DOUBLE_EQ(d[i][i], 0.0);
    for (std::size_t j = 0; j < cells.size(); ++j) {
      const plan::AStarResult a = plan::astar(grid, cells[i], cells[j]);
      ASSERT_TRUE(a.found());
      EXPECT_NEAR(d[i][j], a.length_m, 1e-9) << i << " " << j;
    }
  }
  // Face moves only: Manhattan through the door, (2,2,2) to (6,6,2) = 3 + 1 + 2 + 1 + 1 = 8.
  TourParams faces;
  faces.diagonal_moves = false;
  EXPECT_NEAR(geodesic_distances(grid, {cells[0], cells[1]}, faces)[0][1], 0.2 * 8, 1e-12);
  EXPECT_THROW(geodesic_distances(grid, {{0, 0, 0}}, TourParams{}), InvalidArgument);
}

}  // namespace
}  // namespace harmex::oracle
