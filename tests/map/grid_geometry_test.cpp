// The grid geometry DenseGrid and HarmonicField share: indexing, the half-open cells, the 2D
// rule (plane_units ignores the height, cell_of does not), and which way a cell looks into
// the unknown.
#include "harmex/map/grid_geometry.hpp"

#include <gtest/gtest.h>

#include <random>

#include "harmex/core/error.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/map/frontier.hpp"

namespace harmex::map {
namespace {

using Eigen::Vector3d;

TEST(GridGeometry, CellsAreHalfOpenAndCentresRoundTrip) {
  const GridGeometry g({5, 4, 3}, Vector3d(-1.0, 0.5, 2.0), 0.25);
  EXPECT_EQ(g.size(), 60u);
  std::mt19937_64 rng(3);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const CellIndex c = g.unlinear(i);
    ASSERT_TRUE(g.contains(c));
    EXPECT_EQ(g.linear(c), i);
    EXPECT_EQ(g.cell_of(g.center(c)), c);
    EXPECT_TRUE(g.grid_units(g.center(c)).isApprox(c.cast<double>() + Vector3d::Constant(0.5)));
  }
  // The min corner belongs to the first cell, the max corner to none.
  EXPECT_EQ(g.cell_of(g.origin_m()), CellIndex(0, 0, 0));
  EXPECT_FALSE(g.cell_of(g.box().max()).has_value());
  // A point on a face belongs to the cell above it.
  EXPECT_EQ(g.cell_of(Vector3d(-0.5, 0.75, 2.25)), CellIndex(2, 1, 1));
  EXPECT_FALSE(g.cell_of(Vector3d(-1.01, 0.6, 2.1)).has_value());
  EXPECT_FALSE(g.cell_of(Vector3d(std::nan(""), 0.6, 2.1)).has_value());
  EXPECT_EQ(GridGeometry::floor_cell(Vector3d(-0.5, 3.0, 2.9)), CellIndex(-1, 3, 2));
}

TEST(GridGeometry, TheHeightCountsInCellOfButNotInPlaneUnits) {
  const GridGeometry flat({6, 5, 1}, Vector3d(0.0, 0.0, 1.0), 0.2);
  ASSERT_TRUE(flat.is_2d());
  const Vector3d above(0.5, 0.3, 7.0);
  EXPECT_FALSE(flat.cell_of(above).has_value());
  EXPECT_EQ(flat.cell_at_units(flat.plane_units(above)), CellIndex(2, 1, 0));
  EXPECT_EQ(flat.plane_units(above).z(), 0.5);
  EXPECT_NEAR(flat.grid_units(above).z(), 30.0, 1e-12);  // the height survives grid_units
  // In 3D, plane_units is grid_units.
  const GridGeometry box({6, 5, 4}, Vector3d(0.0, 0.0, 1.0), 0.2);
  EXPECT_EQ(box.plane_units(above), box.grid_units(above));
}

TEST(GridGeometry, SameGeometryAllowsRoundingInTheOrigin) {
  const GridGeometry a({6, 5, 4}, Vector3d(0.1, 0.2, 0.3), 0.2);
  EXPECT_TRUE(a.same_geometry(GridGeometry({6, 5, 4}, Vector3d(0.1 + 1e-12, 0.2, 0.3), 0.2)));
  EXPECT_FALSE(a.same_geometry(GridGeometry({6, 5, 4}, Vector3d(0.1 + 1e-6, 0.2, 0.3), 0.2)));
  EXPECT_FALSE(a.same_geometry(GridGeometry({6, 5, 3}, Vector3d(0.1, 0.2, 0.3), 0.2)));
  EXPECT_FALSE(a.same_geometry(GridGeometry({6, 5, 4}, Vector3d(0.1, 0.2, 0.3), 0.1)));
  // DenseGrid is its geometry.
  const DenseGrid g({6, 5, 4}, Vector3d(0.1, 0.2, 0.3), 0.2);
  EXPECT_TRUE(a.same_geometry(g));
  EXPECT_EQ(g.size(), g.cells().size());
}

TEST(GridGeometry, BadGeometryThrows) {
  EXPECT_THROW(GridGeometry({0, 1, 1}, Vector3d::Zero(), 1.0), InvalidArgument);
  EXPECT_THROW(GridGeometry({1, 1, 1}, Vector3d::Zero(), 0.0), InvalidArgument);
  EXPECT_THROW(GridGeometry({1, 1, 1}, Vector3d::Zero(), std::nan("")), InvalidArgument);
  EXPECT_THROW(GridGeometry({1, 1, 1}, Vector3d(0, std::nan(""), 0), 1.0), InvalidArgument);
  EXPECT_THROW(DenseGrid({2, -1, 1}, Vector3d::Zero(), 1.0), InvalidArgument);
  // Too many cells is refused before the cells are allocated (this one would need 8 GB).
  EXPECT_THROW(DenseGrid({2048, 2048, 2048}, Vector3d::Zero(), 0.1), InvalidArgument);
  EXPECT_NO_THROW(GridGeometry({512, 512, 512}, Vector3d::Zero(), 0.1));  // exactly the limit
}

TEST(UnknownNeighbourDirection, PointsAtTheUnknownNeighbours) {
  DenseGrid g({5, 5, 5}, Vector3d::Zero(), 1.0, CellState::kFree);
  const CellIndex c(2, 2, 2);
  EXPECT_FALSE(unknown_neighbour_direction(g, c).has_value());
  g.set(CellIndex(3, 2, 2), CellState::kUnknown);
  EXPECT_EQ(*unknown_neighbour_direction(g, c), Vector3d::UnitX());
  g.set(CellIndex(2, 1, 2), CellState::kUnknown);
  EXPECT_TRUE(unknown_neighbour_direction(g, c)->isApprox(Vector3d(1, -1, 0).normalized()));
  // An occupied neighbour does not count; a diagonal one is no face neighbour.
  g.set(CellIndex(2, 2, 1), CellState::kOccupied);
  g.set(CellIndex(3, 3, 2), CellState::kUnknown);
  EXPECT_TRUE(unknown_neighbour_direction(g, c)->isApprox(Vector3d(1, -1, 0).normalized()));
  // Opposite neighbours cancel out: toward the first of them (+x before -x).
  g.set(CellIndex(2, 1, 2), CellState::kFree);
  g.set(CellIndex(1, 2, 2), CellState::kUnknown);
  EXPECT_EQ(*unknown_neighbour_direction(g, c), Vector3d::UnitX());
  // Outside the grid is a wall, never unknown.
  EXPECT_FALSE(unknown_neighbour_direction(g, CellIndex(0, 0, 0)).has_value());
}

TEST(UnknownNeighbourDirection, TwoDimensionalGridsLookInThePlane) {
  DenseGrid g({5, 5, 1}, Vector3d::Zero(), 1.0, CellState::kFree);
  g.set(CellIndex(2, 3, 0), CellState::kUnknown);
  EXPECT_EQ(*unknown_neighbour_direction(g, CellIndex(2, 2, 0)), Vector3d::UnitY());
  EXPECT_FALSE(unknown_neighbour_direction(g, CellIndex(0, 0, 0)).has_value());
}

}  // namespace
}  // namespace harmex::map
