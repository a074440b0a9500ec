// The open tour: Held-Karp against brute force on random asymmetric instances, a line of
// places a hand can check (where the nearest neighbour is not optimal), and the heuristic's
// guarantees (each place once, never worse than its nearest-neighbour start).
#include "harmex/plan/open_tour.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "harmex/core/error.hpp"

namespace harmex::plan {
namespace {

Eigen::MatrixXd random_costs(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  Eigen::MatrixXd c(n + 1, n + 1);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) c(i, j) = i == j ? 0.0 : u(rng);
  return c;
}

double brute_force(const Eigen::MatrixXd& c) {
  std::vector<int> order(c.rows() - 1);
  std::iota(order.begin(), order.end(), 1);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, tour_cost(c, order));
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

bool visits_each_once(const OpenTour& t, int n) {
  std::vector<int> sorted = t.order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 1);
  return sorted == all;
}

TEST(OpenTour, FourPlacesOnALineGoToTheNearEndFirst) {
  // The start at 4 m on a line, places at 0, 6, 9 and 12 m: the nearest (6 m) first costs
  // 2 + 3 + 3 + 12 = 20 m; the far side first 4 + 6 + 3 + 3 = 16 m, the optimum.
  const std::vector<double> x = {4.0, 0.0, 6.0, 9.0, 12.0};
  Eigen::MatrixXd c(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) c(i, j) = std::abs(x[i] - x[j]);
  for (const int exact : {12, 0}) {
    OpenTourParams p;
    p.exact_max_nodes = exact;  // Held-Karp, then the heuristic
    const OpenTour t = open_tour(c, p);
    EXPECT_EQ(t.exact, exact > 0);
    EXPECT_EQ(t.order, (std::vector<int>{1, 2, 3, 4})) << "exact_max_nodes " << exact;
    EXPECT_DOUBLE_EQ(t.cost, 16.0);
  }
}

TEST(OpenTour, HeldKarpIsOptimalOnRandomAsymmetricInstances) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const int n = 1 + static_cast<int>(seed % 7);
    const Eigen::MatrixXd c = random_costs(n, seed);
    const OpenTour t = open_tour(c);
    ASSERT_TRUE(t.exact);
    EXPECT_TRUE(visits_each_once(t, n));
    EXPECT_NEAR(t.cost, brute_force(c), 1e-9) << "seed " << seed;
    EXPECT_NEAR(t.cost, tour_cost(c, t.order), 1e-9);
  }
}

TEST(OpenTour, TheHeuristicVisitsEachOnceAndBeatsItsStart) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const int n = 7 + static_cast<int>(seed % 4) * 10;
    const Eigen::MatrixXd c = random_costs(n, 100 + seed);
    OpenTourParams p;
    p.exact_max_nodes = 0;
    const OpenTour t = open_tour(c, p);
    EXPECT_FALSE(t.exact);
    EXPECT_TRUE(visits_each_once(t, n));
    p.max_passes = 0;  // nearest neighbour alone
    EXPECT_LE(t.cost, open_tour(c, p).cost + 1e-9);
  }
}

TEST(OpenTour, TheHeuristicIsNearTheOptimumOnPlacesInAPlane) {
  // Costs like the planner's: distances between points (metric, symmetric between places).
  // 2-opt and Or-opt leave a local optimum; on such instances it is within 10 % here.
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 10.0);
    const int n = 8;
    std::vector<Eigen::Vector2d> x(n + 1);
    for (auto& p : x) p = Eigen::Vector2d(u(rng), u(rng));
    Eigen::MatrixXd c(n + 1, n + 1);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) c(i, j) = (x[i] - x[j]).norm();
    OpenTourParams p;
    p.exact_max_nodes = 0;
    const OpenTour t = open_tour(c, p);
    EXPECT_LE(t.cost, 1.1 * brute_force(c)) << "seed " << seed;
  }
}

TEST(OpenTour, EmptyAndBadInputs) {
  EXPECT_TRUE(open_tour(Eigen::MatrixXd::Zero(1, 1)).order.empty());
  EXPECT_THROW(open_tour(Eigen::MatrixXd::Zero(2, 3)), InvalidArgument);
  Eigen::MatrixXd c = Eigen::MatrixXd::Ones(3, 3);
  c(1, 2) = -1.0;
  EXPECT_THROW(open_tour(c), InvalidArgument);
  OpenTourParams p;
  p.exact_max_nodes = 17;
  EXPECT_THROW(open_tour(Eigen::MatrixXd::Ones(3, 3), p), InvalidArgument);
}

}  // namespace
}  // namespace harmex::plan
