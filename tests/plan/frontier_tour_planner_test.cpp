// The frontier-tour planner and its parts: clusters (connectivity and the 2 m split),
// geodesic costs (Dijkstra against A*, the Voronoi distances between regions), the tour's
// order on a corridor a hand can check, a cluster no path reaches, the leg that ends in its
// cluster, and the loop on a small room.
#include "harmex/plan/frontier_tour_planner.hpp"

#include <gtest/gtest.h>

#include <random>

#include "harmex/core/error.hpp"
#include "harmex/explore/explorer.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/astar.hpp"
#include "harmex/plan/frontier_clusters.hpp"
#include "harmex/plan/geodesic.hpp"
#include "harmex/plan/path_utils.hpp"
#include "harmex/plan/tour_leg.hpp"
#include "test_worlds.hpp"

namespace harmex::plan {
namespace {

using explore::Termination;
using map::CellIndex;
using map::CellState;
using map::DenseGrid;

std::vector<std::uint8_t> frontier_mask(const DenseGrid& g) {
  std::vector<std::uint8_t> m(g.size(), 0);
  for (std::size_t i = 0; i < g.size(); ++i) m[i] = map::is_frontier(g, g.unlinear(i));
  return m;
}

// The cell of a cluster nearest to `from` by path.
CellIndex nearest_cell(const DenseGrid& g, const CellIndex& from, const FrontierCluster& c) {
  return path_to_cells(g, from, c.cells).cells.back();
}

// A 2D corridor of 0.2 m cells along y = 1, 70 cells long, walled above and below, with an
// unknown cell above it at x = 2, 32, 47 and 62 (0.4, 6.4, 9.4, 12.4 m): four one-cell
// clusters on a line; the sensor at x = 22 (4.4 m).
DenseGrid corridor_with_pockets() {
  DenseGrid g({70, 3, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kOccupied);
  for (int x = 1; x < 69; ++x) g.set(CellIndex(x, 1, 0), CellState::kFree);
  for (const int x : {2, 32, 47, 62}) g.set(CellIndex(x, 2, 0), CellState::kUnknown);
  return g;
}

TEST(FrontierClusters, DiagonalEdgesStayOneClusterAndLongOnesSplitToTheExtent) {
  // A 2D known square whose right edge is unknown: the frontier is the column x = 29, 6 m
  // long, which splits into parts of at most 2 m; a diagonal run of frontier cells (only
  // corner-adjacent) is one cluster.
  DenseGrid g({31, 30, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  for (int y = 0; y < 30; ++y) g.set(CellIndex(30, y, 0), CellState::kUnknown);
  const std::vector<FrontierCluster> parts = cluster_frontier(g, frontier_mask(g));
  ASSERT_GE(parts.size(), 3u);
  std::size_t cells = 0;
  for (const FrontierCluster& c : parts) {
    cells += c.size();
    int lo = 1000, hi = -1;
    for (const CellIndex& x : c.cells) lo = std::min(lo, x.y()), hi = std::max(hi, x.y());
    EXPECT_LE((hi - lo + 1) * 0.2, 2.0 + 1e-9);
  }
  EXPECT_EQ(cells, 30u);
  DenseGrid d({10, 10, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  std::vector<std::uint8_t> diag(d.size(), 0);
  for (int k = 0; k < 5; ++k) diag[d.linear(CellIndex(k, k, 0))] = 1;
  EXPECT_EQ(cluster_frontier(d, diag).size(), 1u);
}

TEST(Geodesic, DijkstraMatchesAStarAndRegionsMatchTheirSeeds) {
  for (int seed = 0; seed < 4; ++seed) {
    const testworlds::RandomWorld w = testworlds::random_partial_world(seed, seed % 2 == 0);
    const CellIndex s = *w.grid.cell_of(w.sensor);
    const GeodesicField f = geodesic_field(w.grid, {{s, 0}});
    std::mt19937_64 rng(seed);
    for (int k = 0; k < 20; ++k) {
      const CellIndex goal = w.grid.unlinear(rng() % w.grid.size());
      const AStarResult a = astar(w.grid, s, goal);
      const double d = f.distance_m[w.grid.linear(goal)];
      if (a.found()) {
        EXPECT_NEAR(d, a.length_m, 1e-9);
      } else if (goal != s) {
        EXPECT_EQ(d, std::numeric_limits<double>::infinity());
      }
    }
  }
  // Two seeds on a line: each cell belongs to the nearer, and the distance between the
  // regions is the seeds' separation.
  DenseGrid line({20, 3, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kOccupied);
  for (int x = 1; x < 19; ++x) line.set(CellIndex(x, 1, 0), CellState::kFree);
  const GeodesicField f = geodesic_field(line, {{CellIndex(3, 1, 0), 0}, {CellIndex(15, 1, 0), 1}});
  EXPECT_EQ(f.label[line.linear(CellIndex(8, 1, 0))], 0);
  EXPECT_EQ(f.label[line.linear(CellIndex(10, 1, 0))], 1);
  const Eigen::MatrixXd d = region_distances(line, f, 2);
  EXPECT_NEAR(d(0, 1), 12 * 0.2, 1e-9);
  EXPECT_NEAR(d(1, 0), 12 * 0.2, 1e-9);
}

TEST(FrontierTourPlanner, TheTourOnACorridorIsTheOptimumNotTheNearestFirst) {
  const DenseGrid g = corridor_with_pockets();
  const CellIndex sensor(22, 1, 0);
  const TourPlan t =
      FrontierTourPlanner::plan_tour(g, sensor, 0.0, frontier_mask(g), FrontierTourPlannerParams{});
  ASSERT_EQ(t.clusters.size(), 4u);
  ASSERT_EQ(t.order.size(), 4u);
  EXPECT_TRUE(t.exact);
  std::vector<int> xs;
  for (const int k : t.order) xs.push_back(t.clusters[k].cells.front().x());
  // The pocket at 0.4 m first (4 m back), then 6.4, 9.4 and 12.4 m: 16 m; the nearest
  // first (6.4 m, 2 m ahead) would take 20 m.
  EXPECT_EQ(xs, (std::vector<int>{2, 32, 47, 62}));
  EXPECT_NEAR(t.cost_m, 16.0, 1e-9);
  EXPECT_EQ(t.unreachable_clusters, 0);
  // The planner's leg goes back to the first of them.
  FrontierTourPlanner planner;
  const PlanResult r = planner.plan({g, g.center(sensor)});
  ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
  EXPECT_EQ(*r.target, CellIndex(2, 1, 0)) << r.message;
  EXPECT_EQ(r.target_cluster, std::vector<CellIndex>{CellIndex(2, 1, 0)});
  EXPECT_DOUBLE_EQ(r.replan_seen_fraction, 0.2);
  EXPECT_EQ(r.fallbacks, 0);
  std::string why;
  EXPECT_TRUE(path_is_free(g, r.path, &why)) << why;
}

TEST(FrontierTourPlanner, AClusterNoPathReachesIsCountedAndLeftOut) {
  // The corridor, and a closed pocket beyond its end wall with a frontier cell of its own.
  DenseGrid g({76, 3, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kOccupied);
  for (int x = 1; x < 69; ++x) g.set(CellIndex(x, 1, 0), CellState::kFree);
  for (const int x : {2, 32}) g.set(CellIndex(x, 2, 0), CellState::kUnknown);
  for (int x = 71; x < 75; ++x) g.set(CellIndex(x, 1, 0), CellState::kFree);
  g.set(CellIndex(73, 2, 0), CellState::kUnknown);
  FrontierTourPlanner planner;
  const PlanResult r = planner.plan({g, g.center(CellIndex(22, 1, 0))});
  ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
  EXPECT_EQ(planner.last_tour().clusters.size(), 3u);
  EXPECT_EQ(planner.last_tour().unreachable_clusters, 1);
  EXPECT_EQ(planner.last_tour().order.size(), 2u);
  EXPECT_NE(r.message.find("1 unreachable"), std::string::npos) << r.message;
  // From inside the pocket, the pocket's cluster is all there is.
  const PlanResult p = planner.plan({g, g.center(CellIndex(71, 1, 0))});
  ASSERT_EQ(p.status, PlanStatus::kPath) << p.message;
  EXPECT_EQ(*p.target, CellIndex(73, 1, 0));
  EXPECT_EQ(planner.last_tour().unreachable_clusters, 2);
}

TEST(FrontierTourPlanner, TheLegEndsInItsClusterPastOtherFrontierCells) {
  // Random worlds: the leg to each cluster in turn ends in that cluster, through free cells,
  // although the other frontier cells are not sinks.
  for (int seed = 0; seed < 4; ++seed) {
    const testworlds::RandomWorld w = testworlds::random_partial_world(seed, seed % 2 == 1);
    const CellIndex s = *w.grid.cell_of(w.sensor);
    if (map::is_frontier(w.grid, s)) continue;
    const std::vector<std::uint8_t> reach = reachable_mask(w.grid, s);
    std::vector<std::uint8_t> mask = frontier_mask(w.grid);
    for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = mask[i] && reach[i];
    const std::vector<FrontierCluster> clusters = cluster_frontier(w.grid, mask);
    FrontierTourPlannerParams p;
    for (std::size_t k = 0; k < std::min<std::size_t>(clusters.size(), 6); ++k) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " cluster " + std::to_string(k));
      const HarmonicPlan leg =
          plan_leg(w.grid, w.sensor, s, clusters[k].cells, nearest_cell(w.grid, s, clusters[k]),
                   p.solver, p.streamline);
      ASSERT_TRUE(leg.streamline.reached_frontier) << leg.streamline.message;
      EXPECT_EQ(leg.streamline.fallbacks, 0);
      const auto& cells = clusters[k].cells;
      EXPECT_NE(std::find(cells.begin(), cells.end(), leg.streamline.target_cell), cells.end());
      std::string why;
      EXPECT_TRUE(path_is_free(w.grid, leg.streamline.points, &why)) << why;
    }
  }
}

TEST(FrontierTourPlanner, TheLegLeavesTheSensorTowardItsCluster) {
  // An open 2D room, a short frontier in the middle of its left wall, the sensor near the
  // back corner of its cell (away from the frontier): the leg is about the straight line,
  // not the field line through the sensor's own position, which sets off backwards.
  DenseGrid g({30, 21, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  for (int y = 9; y <= 11; ++y) g.set(CellIndex(0, y, 0), CellState::kUnknown);
  const std::vector<CellIndex> target = {CellIndex(1, 9, 0), CellIndex(1, 10, 0),
                                         CellIndex(1, 11, 0)};
  const CellIndex s(20, 10, 0);
  const Eigen::Vector3d sensor = g.center(s) + Eigen::Vector3d(0.09, 0.07, 0.0);
  FrontierTourPlannerParams p;
  const HarmonicPlan leg =
      plan_leg(g, sensor, s, target, CellIndex(1, 10, 0), p.solver, p.streamline);
  ASSERT_TRUE(leg.streamline.reached_frontier) << leg.streamline.message;
  double length = 0.0;
  for (std::size_t i = 1; i < leg.streamline.points.size(); ++i) {
    length += (leg.streamline.points[i] - leg.streamline.points[i - 1]).norm();
  }
  const double straight = (g.center(CellIndex(1, 10, 0)) - sensor).norm();
  EXPECT_LT(length, 1.1 * straight) << length << " m against " << straight << " m";
  EXPECT_EQ(leg.streamline.points.front(), sensor);
}

TEST(FrontierTourPlanner, BadParamsThrow) {
  FrontierTourPlannerParams p;
  p.replan_seen_fraction = 0.0;
  EXPECT_THROW(FrontierTourPlanner{p}, InvalidArgument);
  p = FrontierTourPlannerParams{};
  p.min_cluster_cells = 0;
  EXPECT_THROW(FrontierTourPlanner{p}, InvalidArgument);
  p = FrontierTourPlannerParams{};
  p.heading_cost_m_per_rad = -1.0;
  EXPECT_THROW(FrontierTourPlanner{p}, InvalidArgument);
  p = FrontierTourPlannerParams{};
  p.streamline.tracer = StreamlineTracer::kGradient;
  EXPECT_THROW(FrontierTourPlanner{p}, InvalidArgument);
}

TEST(FrontierTourPlanner, CompletesASmallRoomWithTheExplorer) {
  for (const bool two_d : {false, true}) {
    SCOPED_TRACE(two_d ? "2D" : "3D");
    FrontierTourPlanner planner;
    const explore::ExplorationResult r = testworlds::explore_small_room(planner, two_d);
    EXPECT_EQ(r.termination, Termination::kComplete) << r.message;
    if (!two_d) {
      EXPECT_GE(r.explored_surface_fraction, 0.99);
    }
    for (const explore::PathPose& p : r.path) {
      EXPECT_EQ(r.map.state_at(p.position), CellState::kFree) << p.position.transpose();
    }
  }
}

}  // namespace
}  // namespace harmex::plan
