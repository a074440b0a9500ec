#include "harmex/plan/astar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "harmex/core/error.hpp"

namespace harmex::plan {
namespace {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

const double kS2 = std::sqrt(2.0);
const double kS3 = std::sqrt(3.0);

DenseGrid free_grid(const Eigen::Vector3i& dims, double cell_m = 0.2) {
  return DenseGrid(dims, Eigen::Vector3d(-1.0, 2.0, 0.5), cell_m, CellState::kFree);
}

// Independent check of one move: face-adjacent or diagonal, and every cell of the cube it
// spans except the first is free (no corner cut, nothing unknown or occupied entered).
bool legal_move(const DenseGrid& g, const CellIndex& a, const CellIndex& b) {
  const CellIndex d = b - a;
  if (d.cwiseAbs().maxCoeff() != 1) return false;
  for (int x = std::min(a.x(), b.x()); x <= std::max(a.x(), b.x()); ++x)
    for (int y = std::min(a.y(), b.y()); y <= std::max(a.y(), b.y()); ++y)
      for (int z = std::min(a.z(), b.z()); z <= std::max(a.z(), b.z()); ++z) {
        const CellIndex c(x, y, z);
        if (c != a && g.state(c) != CellState::kFree) return false;
      }
  return true;
}

void expect_legal_path(const DenseGrid& g, const AStarResult& r, const CellIndex& start,
                       const CellIndex& goal) {
  ASSERT_TRUE(r.found()) << to_string(r.status);
  ASSERT_FALSE(r.cells.empty());
  EXPECT_EQ(r.cells.front(), start);
  EXPECT_EQ(r.cells.back(), goal);
  for (std::size_t i = 1; i < r.cells.size(); ++i) {
    EXPECT_TRUE(legal_move(g, r.cells[i - 1], r.cells[i]))
        << "step " << i << " " << r.cells[i - 1].transpose() << " -> " << r.cells[i].transpose();
  }
  EXPECT_NEAR(r.length_m, path_length_m(g, r.cells), 1e-9);
}

TEST(AStar, OpenGridLengthIsThe3DDiagonalDistance) {
  const DenseGrid g = free_grid({12, 10, 8});
  const CellIndex s(0, 1, 7), t(11, 6, 2);  // |d| = 11, 5, 5
  const AStarResult r = astar(g, s, t);
  expect_legal_path(g, r, s, t);
  EXPECT_NEAR(r.length_m, 0.2 * (5 * kS3 + 0 * kS2 + 6), 1e-9);
  // The octile heuristic is exact here: only cells on some shortest path get expanded,
  // far fewer than the 960 cells of the grid.
  EXPECT_LT(r.expansions, 200u);
}

TEST(AStar, OpenPlaneLengthIsTheOctileDistance) {
  const DenseGrid g = free_grid({20, 15, 1});
  const CellIndex s(2, 3, 0), t(17, 9, 0);  // |d| = 15, 6
  const AStarResult r = astar(g, s, t);
  expect_legal_path(g, r, s, t);
  EXPECT_NEAR(r.length_m, 0.2 * (6 * kS2 + 9), 1e-9);
  for (const CellIndex& c : r.cells) EXPECT_EQ(c.z(), 0);
}

TEST(AStar, FaceMovesOnlyGiveTheManhattanDistance) {
  const DenseGrid g = free_grid({8, 8, 8});
  AStarParams p;
  p.diagonal = false;
  const AStarResult r = astar(g, {0, 0, 0}, {7, 3, 5}, p);
  expect_legal_path(g, r, {0, 0, 0}, {7, 3, 5});
  EXPECT_NEAR(r.length_m, 0.2 * 15, 1e-9);
  EXPECT_EQ(r.cells.size(), 16u);
}

TEST(AStar, WallWithOneGapGivesTheKnownDetour) {
  // Wall at x = 5 except the gap (5, 9). The gap is entered and left by face moves (a
  // diagonal into it would cut the wall's corner), so the shortest path is
  // octile((1,1),(4,9)) + 2 + octile((6,9),(9,1)) = 2 (5 + 3 sqrt 2) + 2 cells.
  DenseGrid g = free_grid({11, 11, 1}, 0.5);
  for (int y = 0; y < 11; ++y)
    if (y != 9) g.set(CellIndex(5, y, 0), CellState::kOccupied);
  const AStarResult r = astar(g, {1, 1, 0}, {9, 1, 0});
  expect_legal_path(g, r, {1, 1, 0}, {9, 1, 0});
  EXPECT_NEAR(r.length_m, 0.5 * (12 + 6 * kS2), 1e-9);
  EXPECT_NE(std::find(r.cells.begin(), r.cells.end(), CellIndex(4, 9, 0)), r.cells.end());
  EXPECT_NE(std::find(r.cells.begin(), r.cells.end(), CellIndex(6, 9, 0)), r.cells.end());

  // The same wall in 3D, extruded in z, with the gap a one-cell hole at (5, 9, 2).
  DenseGrid g3 = free_grid({11, 11, 5}, 0.5);
  for (int z = 0; z < 5; ++z)
    for (int y = 0; y < 11; ++y)
      if (y != 9 || z != 2) g3.set(CellIndex(5, y, z), CellState::kOccupied);
  const AStarResult r3 = astar(g3, {1, 1, 2}, {9, 1, 2});
  expect_legal_path(g3, r3, {1, 1, 2}, {9, 1, 2});
  EXPECT_NEAR(r3.length_m, 0.5 * (12 + 6 * kS2), 1e-9);
}

TEST(AStar, NeverCutsACorner) {
  // One occupied cell in the middle of a 3x3 plane: the diagonal (0,0) -> (2,2) passes
  // through it, and every diagonal around it would clip it, so only face moves remain.
  DenseGrid g = free_grid({3, 3, 1});
  g.set(CellIndex(1, 1, 0), CellState::kOccupied);
  const AStarResult r = astar(g, {0, 0, 0}, {2, 2, 0});
  expect_legal_path(g, r, {0, 0, 0}, {2, 2, 0});
  EXPECT_NEAR(r.length_m, 0.2 * 4, 1e-9);

  // Two occupied cells touching at a corner seal the diagonal between them.
  DenseGrid d = free_grid({2, 2, 1});
  d.set(CellIndex(1, 0, 0), CellState::kOccupied);
  d.set(CellIndex(0, 1, 0), CellState::kOccupied);
  EXPECT_EQ(astar(d, {0, 0, 0}, {1, 1, 0}).status, AStarStatus::kNoPath);

  // In 3D the body diagonal needs all 6 other cells of its cube: an unknown one blocks it.
  DenseGrid c = free_grid({2, 2, 2});
  c.set(CellIndex(1, 1, 0), CellState::kUnknown);
  EXPECT_FALSE(can_step(c, {0, 0, 0}, {1, 1, 1}));
  EXPECT_TRUE(can_step(c, {0, 0, 0}, {1, 0, 1}));
  const AStarResult rc = astar(c, {0, 0, 0}, {1, 1, 1});
  expect_legal_path(c, rc, {0, 0, 0}, {1, 1, 1});
  EXPECT_NEAR(rc.length_m, 0.2 * (1 + kS2), 1e-9);
}

TEST(AStar, FailsWhenTheGoalIsWalledOff) {
  DenseGrid g = free_grid({9, 9, 9});
  const CellIndex goal(6, 6, 6);
  for (int x = 5; x <= 7; ++x)
    for (int y = 5; y <= 7; ++y)
      for (int z = 5; z <= 7; ++z)
        if (CellIndex(x, y, z) != goal) g.set(CellIndex(x, y, z), CellState::kOccupied);
  const AStarResult r = astar(g, {0, 0, 0}, goal);
  EXPECT_EQ(r.status, AStarStatus::kNoPath);
  EXPECT_TRUE(r.cells.empty());
  EXPECT_GT(r.expansions, 600u);  // it searched the whole outside component
  EXPECT_EQ(reachable_mask(g, {0, 0, 0})[g.linear(goal)], 0);

  // Unknown walls block too; an unknown or occupied goal is refused outright.
  for (int x = 5; x <= 7; ++x)
    for (int y = 5; y <= 7; ++y)
      for (int z = 5; z <= 7; ++z)
        if (CellIndex(x, y, z) != goal) g.set(CellIndex(x, y, z), CellState::kUnknown);
  EXPECT_EQ(astar(g, {0, 0, 0}, goal).status, AStarStatus::kNoPath);
  EXPECT_EQ(astar(g, {0, 0, 0}, {5, 5, 5}).status, AStarStatus::kBlockedGoal);
  EXPECT_EQ(astar(g, {0, 0, 0}, {9, 0, 0}).status, AStarStatus::kOutside);
}

TEST(AStar, StartCellIsExemptAndTrivialPathIsOneCell) {
  DenseGrid g = free_grid({5, 5, 1});
  g.set(CellIndex(0, 0, 0), CellState::kOccupied);
  const AStarResult r = astar(g, {0, 0, 0}, {3, 0, 0});
  expect_legal_path(g, r, {0, 0, 0}, {3, 0, 0});
  EXPECT_NEAR(r.length_m, 0.6, 1e-9);
  const AStarResult same = astar(g, {2, 2, 0}, {2, 2, 0});
  ASSERT_TRUE(same.found());
  EXPECT_EQ(same.cells.size(), 1u);
  EXPECT_EQ(same.length_m, 0.0);
}

TEST(AStar, ExpansionLimitStopsTheSearch) {
  const DenseGrid g = free_grid({30, 30, 1});
  AStarParams p;
  p.max_expansions = 5;
  const AStarResult r = astar(g, {0, 0, 0}, {29, 29, 0}, p);
  EXPECT_EQ(r.status, AStarStatus::kExpansionLimit);
  EXPECT_EQ(r.expansions, 5u);
}

TEST(NearestPath, FindsTheNearestGoalByPathNotByDistance) {
  // Goal A is 3 cells away behind a wall (a long detour); goal B is 8 cells away in the open.
  DenseGrid g = free_grid({20, 20, 1});
  for (int y = 0; y < 18; ++y) g.set(CellIndex(7, y, 0), CellState::kOccupied);
  std::vector<std::uint8_t> goals(g.size(), 0);
  goals[g.linear(CellIndex(8, 5, 0))] = 1;   // A
  goals[g.linear(CellIndex(5, 13, 0))] = 1;  // B
  const AStarResult r = nearest_path(g, {5, 5, 0}, goals);
  expect_legal_path(g, r, {5, 5, 0}, {5, 13, 0});
  EXPECT_NEAR(r.length_m, 0.2 * 8, 1e-9);
  // A marked start is its own nearest goal.
  goals[g.linear(CellIndex(5, 5, 0))] = 1;
  EXPECT_EQ(nearest_path(g, {5, 5, 0}, goals).cells.size(), 1u);
  EXPECT_EQ(nearest_path(g, {5, 5, 0}, std::vector<std::uint8_t>(g.size(), 0)).status,
            AStarStatus::kBlockedGoal);
  EXPECT_THROW(nearest_path(g, {5, 5, 0}, std::vector<std::uint8_t>(3, 1)), InvalidArgument);
}

TEST(AStar, AgreesWithDijkstraAndReachabilityOnRandomWorlds) {
  std::mt19937_64 rng(7);
  for (int world = 0; world < 12; ++world) {
    const bool two_d = world % 2 == 0;
    DenseGrid g = free_grid(two_d ? Eigen::Vector3i(25, 25, 1) : Eigen::Vector3i(12, 12, 12));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double x = u(rng);
      if (x < 0.25)
        g.set(i, CellState::kOccupied);
      else if (x < 0.30)
        g.set(i, CellState::kUnknown);
    }
    const CellIndex s = g.unlinear(rng() % g.size());
    g.set(s, CellState::kFree);
    const std::vector<std::uint8_t> reach = reachable_mask(g, s);
    for (int trial = 0; trial < 10; ++trial) {
      const CellIndex t = g.unlinear(rng() % g.size());
      if (g.state(t) != CellState::kFree) continue;
      const AStarResult a = astar(g, s, t);
      std::vector<std::uint8_t> mask(g.size(), 0);
      mask[g.linear(t)] = 1;
      const AStarResult d = nearest_path(g, s, mask);
      EXPECT_EQ(a.found(), reach[g.linear(t)] == 1);
      EXPECT_EQ(a.found(), d.found());
      if (!a.found()) continue;
      expect_legal_path(g, a, s, t);
      EXPECT_NEAR(a.length_m, d.length_m, 1e-9);
      EXPECT_LE(a.expansions, d.expansions);  // the heuristic only ever helps
    }
  }
}

}  // namespace
}  // namespace harmex::plan
