#include "harmex/plan/path_utils.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace harmex::plan {
namespace {

using Eigen::Vector3d;
using map::CellIndex;
using map::CellState;
using map::DenseGrid;

// Distance from q to the polyline path (0 if q lies on it).
double distance_to_path(const std::vector<Vector3d>& path, const Vector3d& q) {
  double best = (q - path.front()).norm();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vector3d a = path[i - 1], d = path[i] - a;
    const double t = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * d - q).norm());
  }
  return best;
}

TEST(StopShort, AStraightPathEndsExactlyTheStandoffShortOfTheAim) {
  const std::vector<Vector3d> path = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(4, 0, 0)};
  const auto kept = stop_short(path, Vector3d(4, 0, 0), 1.5);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_NEAR((kept.back() - Vector3d(2.5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(kept[1], path[1]);
}

TEST(StopShort, AStartWithinTheStandoffStaysWhereItIs) {
  const std::vector<Vector3d> path = {Vector3d(0, 0, 0), Vector3d(0.5, 0, 0)};
  const auto kept = stop_short(path, Vector3d(1, 0, 0), 1.5);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept.front(), path.front());
  EXPECT_TRUE(stop_short({}, Vector3d::Zero(), 1.0).empty());
}

TEST(StopShort, ZeroStandoffKeepsThePath) {
  const std::vector<Vector3d> path = {Vector3d(0, 0, 0), Vector3d(1, 2, 0), Vector3d(3, 2, 1)};
  EXPECT_EQ(stop_short(path, path.back(), 0.0), path);
}

TEST(StopShort, RandomPathsAreCutOnThePathAtTheFirstCrossing) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vector3d> path = {Vector3d::Zero()};
    for (int k = 0; k < 12; ++k) path.push_back(path.back() + Vector3d(u(rng), u(rng), u(rng)));
    const Vector3d aim = path.back() + 0.2 * Vector3d(u(rng), u(rng), u(rng));
    const double standoff = 1.0 + 0.5 * u(rng);  // the aim is within 0.35 of the end
    const auto kept = stop_short(path, aim, standoff);
    ASSERT_FALSE(kept.empty());
    EXPECT_EQ(kept.front(), path.front());
    // Every point kept lies on the original path, and all but the start and the end
    // are the path's own points, none within the standoff.
    for (std::size_t i = 0; i < kept.size(); ++i) {
      EXPECT_LT(distance_to_path(path, kept[i]), 1e-9) << trial;
      if (i > 0 && i + 1 < kept.size()) {
        EXPECT_EQ(kept[i], path[i]) << trial;
        EXPECT_GE((kept[i] - aim).norm(), standoff) << trial;
      }
    }
    if ((path.front() - aim).norm() >= standoff) {
      // The cut is on the sphere about the aim (the path crosses it, ending inside).
      EXPECT_NEAR((kept.back() - aim).norm(), standoff, 1e-9) << trial;
    } else {
      EXPECT_EQ(kept.size(), 1u);
    }
  }
}

TEST(SegmentIsFree, ACornerBetweenTwoWallsIsNoGap) {
  // The diagonal from cell (0, 0) to (1, 1) passes exactly through their shared corner.
  DenseGrid g({4, 4, 1}, Vector3d(0.0, 0.0, 2.0), 0.5, CellState::kFree);
  const Vector3d a = g.center({0, 0, 0}), b = g.center({1, 1, 0});
  EXPECT_TRUE(segment_is_free(g, a, b));
  g.set(CellIndex(1, 0, 0), CellState::kOccupied);  // one side of the corner: blocked
  EXPECT_FALSE(segment_is_free(g, a, b));
  EXPECT_FALSE(segment_is_free(g, b, a));
  g.set(CellIndex(1, 0, 0), CellState::kFree);
  g.set(CellIndex(0, 1, 0), CellState::kUnknown);
  EXPECT_FALSE(segment_is_free(g, a, b));
  // Off the corner by a tenth of a cell the segment misses (0, 1).
  EXPECT_TRUE(segment_is_free(g, a, b + Vector3d(0.05, -0.05, 0.0)));
  // In 2D the heights do not matter; the exempt cell may be anything.
  EXPECT_TRUE(segment_is_free(g, a + Vector3d(0, 0, 9.0), b + Vector3d(0.05, -0.05, -4.0)));
  g.set(CellIndex(0, 0, 0), CellState::kOccupied);
  EXPECT_FALSE(segment_is_free(g, a, b + Vector3d(0.05, -0.05, 0.0)));
  EXPECT_TRUE(segment_is_free(g, a, b + Vector3d(0.05, -0.05, 0.0), CellIndex(0, 0, 0)));
  // Leaving the grid is leaving free space.
  EXPECT_TRUE(segment_is_free(g, g.center({2, 2, 0}), Vector3d(1.9, 1.25, 2.0)));
  EXPECT_FALSE(segment_is_free(g, g.center({2, 2, 0}), Vector3d(2.1, 1.25, 2.0)));
}

TEST(SegmentIsFree, ThreeDimensionalCornersBlockOnEveryCellMeetingThere) {
  // Through the corner (1, 1, 1) of the cube: every one of the 7 cells beyond it counts.
  for (int k = 1; k < 8; ++k) {
    DenseGrid g({3, 3, 3}, Vector3d::Zero(), 1.0, CellState::kFree);
    const CellIndex side((k & 1) ? 1 : 0, (k & 2) ? 1 : 0, (k & 4) ? 1 : 0);
    g.set(side, CellState::kOccupied);
    EXPECT_FALSE(segment_is_free(g, Vector3d::Constant(0.5), Vector3d::Constant(1.5)))
        << side.transpose();
  }
}

}  // namespace
}  // namespace harmex::plan
