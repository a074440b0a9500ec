#include "harmex/map/dense_grid.hpp"

#include <gtest/gtest.h>

#include <octomap/OcTree.h>
#include <algorithm>

#include "harmex/core/error.hpp"
#include "harmex/map/frontier.hpp"
#include "test_data.hpp"

namespace harmex::map {
namespace {

// A map whose leaves are set one by one: free box [0,1)^3 at 0.1 m with one occupied voxel.
OccupancyMap free_cube_map() {
  MapParams p;
  p.resolution_m = 0.1;
  OccupancyMap map(p);
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y)
      for (int z = 0; z < 10; ++z)
        map.tree().updateNode(0.05 + 0.1 * x, 0.05 + 0.1 * y, 0.05 + 0.1 * z, false);
  map.tree().updateNode(0.35f, 0.45f, 0.55f, true);
  map.tree().updateNode(0.35f, 0.45f, 0.55f, true);
  return map;
}

TEST(DenseGrid, IndexingRoundTripsAndOutsideIsAWall) {
  DenseGrid g({4, 3, 2}, {1.0, 2.0, 3.0}, 0.5);
  for (std::size_t i = 0; i < g.size(); ++i) EXPECT_EQ(g.linear(g.unlinear(i)), i);
  EXPECT_EQ(g.state(-1, 0, 0), CellState::kOccupied);
  EXPECT_EQ(g.state(0, 0, 2), CellState::kOccupied);
  EXPECT_EQ(g.state(0, 0, 0), CellState::kUnknown);
  EXPECT_EQ(*g.cell_of({1.26, 2.9, 3.99}), CellIndex(0, 1, 1));
  EXPECT_FALSE(g.cell_of({0.99, 2.5, 3.5}).has_value());
  EXPECT_TRUE(g.center(CellIndex(1, 1, 1)).isApprox(Eigen::Vector3d(1.75, 2.75, 3.75)));
}

TEST(DenseGrid, ExtractsKnownBoxAtLeafResolution) {
  const OccupancyMap map = free_cube_map();
  const DenseGrid g = extract_grid(map);
  EXPECT_EQ(g.dims(), Eigen::Vector3i(10, 10, 10));
  EXPECT_NEAR(g.cell_m(), 0.1, 1e-12);
  EXPECT_TRUE(g.origin_m().isApprox(Eigen::Vector3d::Zero(), 1e-9) || g.origin_m().norm() < 1e-9);
  EXPECT_EQ(g.count(CellState::kOccupied), 1u);
  EXPECT_EQ(g.count(CellState::kFree), 999u);
  EXPECT_EQ(g.state(*g.cell_of({0.35, 0.45, 0.55})), CellState::kOccupied);
}

TEST(DenseGrid, CoarseningKeepsOccupiedWins) {
  const OccupancyMap map = free_cube_map();
  GridParams params;
  params.coarsen_levels = 1;
  const DenseGrid g = extract_grid(map, params);
  EXPECT_EQ(g.dims(), Eigen::Vector3i(5, 5, 5));
  EXPECT_NEAR(g.cell_m(), 0.2, 1e-12);
  EXPECT_EQ(g.count(CellState::kOccupied), 1u);
  EXPECT_EQ(g.state(*g.cell_of({0.35, 0.45, 0.55})), CellState::kOccupied);
  EXPECT_EQ(g.count(CellState::kFree) + g.count(CellState::kOccupied), g.size());
}

TEST(DenseGrid, UserBoxConfinesAndPadsWithUnknown) {
  const OccupancyMap map = free_cube_map();
  GridParams params;
  params.bounds =
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.2, 0.0, 0.0), Eigen::Vector3d(0.5, 1.0, 1.0));
  const DenseGrid g = extract_grid(map, params);
  EXPECT_EQ(g.dims(), Eigen::Vector3i(7, 10, 10));
  EXPECT_EQ(g.state(0, 5, 5), CellState::kUnknown);  // x in [-0.2,-0.1): never seen
  EXPECT_EQ(g.state(3, 5, 5), CellState::kFree);
  EXPECT_EQ(g.state(7, 5, 5), CellState::kOccupied);  // beyond the box: a wall
  GridParams too_coarse;
  too_coarse.coarsen_levels = 9;
  EXPECT_THROW(extract_grid(map, too_coarse), InvalidArgument);
  GridParams inverted;
  inverted.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0, 0, 0));
  EXPECT_THROW(extract_grid(map, inverted), InvalidArgument);
  EXPECT_THROW(extract_grid(OccupancyMap{}), InvalidArgument);
}

TEST(DenseGrid, SliceIsOneCellThick) {
  const OccupancyMap map = free_cube_map();
  const DenseGrid g = extract_slice(map, 0.55);
  EXPECT_TRUE(g.is_2d());
  EXPECT_EQ(g.dims(), Eigen::Vector3i(10, 10, 1));
  EXPECT_EQ(g.count(CellState::kOccupied), 1u);
}

TEST(Frontier, FreeBoxInUnknownSpaceHasItsSurfaceAsFrontier) {
  DenseGrid g({7, 7, 7}, Eigen::Vector3d::Zero(), 1.0);
  for (int x = 2; x <= 4; ++x)
    for (int y = 2; y <= 4; ++y)
      for (int z = 2; z <= 4; ++z) g.set(CellIndex(x, y, z), CellState::kFree);
  const auto cells = frontier_cells(g);
  EXPECT_EQ(cells.size(), 26u);  // every cell of the 3^3 block but the centre
  EXPECT_FALSE(is_frontier(g, CellIndex(3, 3, 3)));
  const auto clusters = frontier_clusters(g);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].size(), 26u);
}

DenseGrid closed_box() {
  // Free 3^3 interior surrounded by a shell of occupied cells, unknown outside.
  DenseGrid g({7, 7, 7}, Eigen::Vector3d::Zero(), 1.0);
  for (int x = 1; x <= 5; ++x)
    for (int y = 1; y <= 5; ++y)
      for (int z = 1; z <= 5; ++z) {
        const bool shell = x == 1 || x == 5 || y == 1 || y == 5 || z == 1 || z == 5;
        g.set(CellIndex(x, y, z), shell ? CellState::kOccupied : CellState::kFree);
      }
  return g;
}

TEST(Frontier, BoxClosedByWallsHasNone) {
  EXPECT_TRUE(frontier_cells(closed_box()).empty());
  EXPECT_TRUE(frontier_clusters(closed_box()).empty());
}

TEST(Frontier, OneCellHoleMakesFrontierAtTheHole) {
  DenseGrid g = closed_box();
  g.set(CellIndex(5, 3, 3), CellState::kFree);  // the hole, unknown beyond it at x = 6
  const auto cells = frontier_cells(g);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0], CellIndex(5, 3, 3));
}

TEST(Frontier, GridEdgeIsAWallNotAFrontier) {
  DenseGrid g({3, 3, 3}, Eigen::Vector3d::Zero(), 1.0, CellState::kFree);
  EXPECT_TRUE(frontier_cells(g).empty());
}

TEST(Frontier, TwoSeparateHolesAreTwoClusters) {
  DenseGrid g = closed_box();
  g.set(CellIndex(5, 3, 3), CellState::kFree);
  g.set(CellIndex(1, 2, 2), CellState::kFree);
  g.set(CellIndex(1, 2, 3), CellState::kFree);
  const auto clusters = frontier_clusters(g);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].size(), 2u);
  EXPECT_EQ(clusters[1].size(), 1u);
}

TEST(Frontier, TwoDimensionalGridUsesFourNeighbours) {
  DenseGrid g({5, 5, 1}, Eigen::Vector3d::Zero(), 1.0);
  for (int x = 1; x <= 3; ++x)
    for (int y = 1; y <= 3; ++y) g.set(CellIndex(x, y, 0), CellState::kFree);
  EXPECT_EQ(frontier_cells(g).size(), 8u);
}

TEST(RealMap, Geb079LoadsWithExpectedBoxAndGrid) {
  const std::string path = harmex::testing::shared_data("octomap/geb079.bt");
  HARMEX_REQUIRE_FILE(path);
  const OccupancyMap map = OccupancyMap::load(path);
  EXPECT_NEAR(map.resolution_m(), 0.08, 1e-9);
  Eigen::Vector3d lo, hi;
  ASSERT_TRUE(map.known_bounds(lo, hi));
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3d(-8.0, -7.52, -0.32), 1e-2)) << lo.transpose();
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(30.96, 7.44, 2.8), 1e-2)) << hi.transpose();
  GridParams params;
  params.coarsen_levels = 1;
  const DenseGrid g = extract_grid(map, params);
  // (30.96 + 8) / 0.16 = 243.5 -> 244 cells; (7.44 + 7.52) / 0.16 = 93.5 -> 94; 3.12/0.16 = 19.5 ->
  // 20
  EXPECT_EQ(g.dims(), Eigen::Vector3i(244, 94, 20));
  EXPECT_NEAR(g.cell_m(), 0.16, 1e-9);
  const std::size_t f = g.count(CellState::kFree), o = g.count(CellState::kOccupied),
                    u = g.count(CellState::kUnknown);
  EXPECT_EQ(f + o + u, g.size());
  EXPECT_GT(f, 100000u);
  EXPECT_GT(o, 10000u);
  EXPECT_GT(u, 1000u);
  // A coarse cell is occupied exactly when some leaf in it is.
  const DenseGrid fine = extract_grid(map);
  EXPECT_EQ(fine.dims(), Eigen::Vector3i(487, 187, 39));
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const CellIndex c = g.unlinear(i);
    bool any_occ = false, any_free = false;
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const CellState s = fine.state(2 * c.x() + dx, 2 * c.y() + dy, 2 * c.z() + dz);
          const bool inside = fine.contains(2 * c.x() + dx, 2 * c.y() + dy, 2 * c.z() + dz);
          any_occ |= inside && s == CellState::kOccupied;
          any_free |= inside && s == CellState::kFree;
        }
    const CellState expect =
        any_occ ? CellState::kOccupied : (any_free ? CellState::kFree : CellState::kUnknown);
    mismatches += g.state(i) != expect;
  }
  EXPECT_EQ(mismatches, 0u);
}

}  // namespace
}  // namespace harmex::map
