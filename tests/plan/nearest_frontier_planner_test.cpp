#include "harmex/plan/nearest_frontier_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "harmex/core/error.hpp"
#include "harmex/explore/explorer.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/astar.hpp"
#include "harmex/plan/path_utils.hpp"
#include "test_worlds.hpp"

namespace harmex::plan {

using explore::ExplorationResult;
using explore::Explorer;
using explore::ExplorerParams;
using explore::PathPose;
using explore::Termination;

namespace testworlds {  // defined in frontier_planner_test.cpp
}  // namespace testworlds

namespace {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

TEST(NearestFrontierPlanner, GoesToTheNearestFrontierCellAndLooksIntoIt) {
  for (const bool two_d : {true, false}) {
    SCOPED_TRACE(two_d ? "2D" : "3D");
    const DenseGrid g = testworlds::half_known_room(two_d);
    const int z = two_d ? 0 : 2;
    // From (10, 5) the frontier column x = 13 is 3 cells straight ahead.
    const Eigen::Vector3d sensor = g.center(CellIndex(10, 5, z)) + Eigen::Vector3d(0.05, 0, 0);
    NearestFrontierPlanner planner(PlannerConfig{});
    const PlanResult r = planner.plan({g, sensor, 0.0, 0.0});
    ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
    EXPECT_EQ(*r.target, CellIndex(13, 5, z));
    ASSERT_EQ(r.path.size(), 4u);
    EXPECT_EQ(r.path.front(), sensor);
    EXPECT_TRUE(r.path.back().isApprox(g.center(CellIndex(13, 5, z))));
    EXPECT_TRUE(r.goal_view_direction.isApprox(Eigen::Vector3d::UnitX()))
        << r.goal_view_direction.transpose();
    EXPECT_GE(r.planning_ops, 4u);  // the wavefront popped at least (10..13, 5)
    std::string why;
    EXPECT_TRUE(path_is_free(g, r.path, &why)) << why;
  }
}

TEST(NearestFrontierPlanner, WalksAroundTheObstacleToTheFrontier) {
  // Behind the pillar (x 6..7, y 3..7) the nearest frontier cell is reached around it.
  const DenseGrid g = testworlds::half_known_room(true);
  const Eigen::Vector3d sensor = g.center(CellIndex(4, 5, 0));
  const PlanResult r = NearestFrontierPlanner(PlannerConfig{}).plan({g, sensor, 0, 0});
  ASSERT_EQ(r.status, PlanStatus::kPath);
  EXPECT_EQ(r.target->x(), 13);
  std::string why;
  EXPECT_TRUE(path_is_free(g, r.path, &why)) << why;
  // Shortest: down to (5, 2) (one diagonal, two straight; a diagonal past the pillar's
  // corner would cut it), then along y = 2 to x = 13: sqrt(2) + 10 cells.
  double length = 0.0;
  for (std::size_t i = 1; i < r.path.size(); ++i) length += (r.path[i] - r.path[i - 1]).norm();
  EXPECT_NEAR(length, 0.2 * (10 + std::sqrt(2.0)), 1e-9);
}

TEST(NearestFrontierPlanner, ViewDirectionIsTheClustersUnknownSide) {
  // A frontier sheet on the floor of a box (unknown under z = 0 is out of the grid, so
  // make the bottom layer unknown): the view looks straight down into it.
  DenseGrid g({10, 10, 6}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y) g.set(CellIndex(x, y, 0), CellState::kUnknown);
  const Eigen::Vector3d d = NearestFrontierPlanner::view_direction(g, CellIndex(0, 0, 1));
  EXPECT_TRUE(d.isApprox(-Eigen::Vector3d::UnitZ())) << d.transpose();
  // In 2D a frontier edge of a known square: the view is square to the edge, not along it.
  DenseGrid p({12, 12, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kUnknown);
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 12; ++y) p.set(CellIndex(x, y, 0), CellState::kFree);
  const Eigen::Vector3d e = NearestFrontierPlanner::view_direction(p, CellIndex(7, 0, 0));
  EXPECT_TRUE(e.isApprox(Eigen::Vector3d::UnitX())) << e.transpose();

  // Near a corner of the known square (x < 8, y < 8) the cluster's mean side turns toward
  // +y, more than kMaxLookOffsetDeg away from the goal's own unknown side (+x), so the view
  // stays on the goal's own side: else the goal would never be cleared.
  DenseGrid l({12, 12, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kUnknown);
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y) l.set(CellIndex(x, y, 0), CellState::kFree);
  const Eigen::Vector3d own = NearestFrontierPlanner::view_direction(l, CellIndex(7, 6, 0));
  EXPECT_TRUE(own.isApprox(Eigen::Vector3d::UnitX())) << own.transpose();
  // At the corner itself both sides are its own: the view is the diagonal between them.
  const Eigen::Vector3d corner = NearestFrontierPlanner::view_direction(l, CellIndex(7, 7, 0));
  EXPECT_GT(corner.x(), 0.5);
  EXPECT_GT(corner.y(), 0.5);
  EXPECT_NEAR(corner.norm(), 1.0, 1e-9);
}

TEST(NearestFrontierPlanner, NoFrontierSensorFrontierAndOutside) {
  NearestFrontierPlanner planner(PlannerConfig{});
  DenseGrid closed({6, 6, 6}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  EXPECT_EQ(planner.plan({closed, closed.center({1, 1, 1}), 0, 0}).status, PlanStatus::kNoFrontier);
  // A frontier sealed off behind occupied cells is not reachable.
  DenseGrid sealed = closed;
  for (int y = 0; y < 6; ++y)
    for (int z = 0; z < 6; ++z) sealed.set(CellIndex(3, y, z), CellState::kOccupied);
  sealed.set(CellIndex(5, 5, 5), CellState::kUnknown);
  const PlanResult none = planner.plan({sealed, sealed.center({1, 1, 1}), 0, 0});
  EXPECT_EQ(none.status, PlanStatus::kNoFrontier);
  EXPECT_NE(none.message.find("3 frontier cells"), std::string::npos) << none.message;
  // On a frontier: one point, looking at the unknown neighbours (two here: -x and -y).
  DenseGrid own = closed;
  own.set(CellIndex(0, 2, 2), CellState::kUnknown);
  own.set(CellIndex(1, 1, 2), CellState::kUnknown);
  const Eigen::Vector3d p = own.center({1, 2, 2});
  const PlanResult r = planner.plan({own, p, 0, 0});
  ASSERT_EQ(r.status, PlanStatus::kPath);
  EXPECT_EQ(r.path, std::vector<Eigen::Vector3d>{p});
  EXPECT_TRUE(r.goal_view_direction.isApprox(Eigen::Vector3d(-1, -1, 0).normalized()));
  EXPECT_EQ(planner.plan({own, {9.0, 0.1, 0.1}, 0, 0}).status, PlanStatus::kUnreachable);
  EXPECT_THROW(planner.plan({own, {0.1, std::nan(""), 0.1}, 0, 0}), InvalidArgument);
  PlannerConfig bad;
  bad.max_range_m = -1.0;
  EXPECT_THROW(NearestFrontierPlanner{bad}, InvalidArgument);
}

TEST(NearestFrontierPlanner, OccupiedSensorCellCanStillBeLeft) {
  // Inflation may close the sensor's own cell; the robot is there, so it may leave it.
  DenseGrid g = testworlds::half_known_room(true);
  g.set(CellIndex(3, 5, 0), CellState::kOccupied);
  const PlanResult r = NearestFrontierPlanner(PlannerConfig{}).plan({g, g.center({3, 5, 0}), 0, 0});
  ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
  std::string why;
  EXPECT_TRUE(path_is_free(g, r.path, &why)) << why;
}

TEST(NearestFrontierPlanner, PathsStayInFreeSpaceAndReachTheNearestOnRandomWorlds) {
  for (int seed = 0; seed < 16; ++seed) {
    const bool two_d = seed % 2 == 1;
    const testworlds::RandomWorld w = testworlds::random_partial_world(seed, two_d);
    const PlanResult r = NearestFrontierPlanner(PlannerConfig{}).plan({w.grid, w.sensor, 0, 0});
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + r.message);
    ASSERT_NE(r.status, PlanStatus::kUnreachable);
    if (r.status == PlanStatus::kNoFrontier) continue;
    EXPECT_EQ(r.path.front(), w.sensor);
    std::string why;
    EXPECT_TRUE(path_is_free(w.grid, r.path, &why)) << why;
    ASSERT_TRUE(r.target.has_value());
    EXPECT_TRUE(map::is_frontier(w.grid, *r.target));
    EXPECT_NEAR(r.goal_view_direction.norm(), 1.0, 1e-9);
    // No reachable frontier cell is nearer by A* than the one chosen.
    const std::optional<CellIndex> s = sensor_cell(w.grid, w.sensor);
    const plan::AStarResult to_target = plan::astar(w.grid, *s, *r.target);
    ASSERT_TRUE(to_target.found());
    const std::vector<CellIndex> frontier = map::frontier_cells(w.grid);
    for (std::size_t i = 0; i < frontier.size(); i += 1 + frontier.size() / 60) {
      const plan::AStarResult a = plan::astar(w.grid, *s, frontier[i]);
      if (a.found()) {
        EXPECT_GE(a.length_m, to_target.length_m - 1e-9);
      }
    }
  }
}

TEST(NearestFrontierPlanner, ExploresSmallWorldsToCompletion) {
  for (const bool two_d : {true, false}) {
    SCOPED_TRACE(two_d ? "2D" : "3D");
    PlannerConfig c;
    NearestFrontierPlanner planner(c);
    const testworlds::ExploreOutcome out = testworlds::explore(planner, c, two_d, 150);
    EXPECT_TRUE(out.complete) << out.steps << " plans";
    EXPECT_EQ(out.unknown_reachable_cells, 0u);
  }
}

TEST(NearestFrontierPlanner, CompletesASmallRoomWithTheExplorer) {
  for (const bool two_d : {false, true}) {
    SCOPED_TRACE(two_d ? "2D" : "3D");
    NearestFrontierPlanner planner(testworlds::small_room_config(0));
    const ExplorationResult r = testworlds::explore_small_room(planner, two_d);
    EXPECT_EQ(r.termination, Termination::kComplete) << r.message;
    if (!two_d) {
      EXPECT_GE(r.explored_surface_fraction, 0.99);
    }
    EXPECT_GT(r.scans, 3);
    for (const PathPose& p : r.path) {
      EXPECT_EQ(r.map.state_at(p.position), CellState::kFree) << p.position.transpose();
    }
  }
}

}  // namespace
}  // namespace harmex::plan
