// A course aimed at a frontier cluster (PlanResult::target_cluster) is dropped once the
// given fraction of the cluster is no longer frontier (or its path is blocked), whether its
// target cell is seen or not; a course without a cluster keeps today's rule (its target
// cell alone).
#include "harmex/explore/course.hpp"

#include <gtest/gtest.h>

#include "harmex/map/frontier.hpp"

namespace harmex::explore {
namespace {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

// A 2D room whose right edge x = 11 is unknown: the frontier column x = 10, ten cells.
DenseGrid room() {
  DenseGrid g({12, 10, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  for (int y = 0; y < 10; ++y) g.set(CellIndex(11, y, 0), CellState::kUnknown);
  return g;
}

plan::PlanResult plan_to_column(const DenseGrid& g, double fraction) {
  plan::PlanResult p;
  p.status = plan::PlanStatus::kPath;
  p.path = {g.center(CellIndex(2, 5, 0)), g.center(CellIndex(10, 5, 0))};
  p.target = CellIndex(10, 5, 0);
  p.ends_in_target = true;
  if (fraction > 0.0) {
    for (int y = 0; y < 10; ++y) p.target_cluster.push_back(CellIndex(10, y, 0));
    p.replan_seen_fraction = fraction;
  }
  return p;
}

TEST(Course, AClusterCourseEndsOnceItsFractionIsSeen) {
  DenseGrid g = room();
  const Course cluster = Course::from_plan(plan_to_column(g, 0.2), g);
  const Course cell = Course::from_plan(plan_to_column(g, 0.0), g);
  EXPECT_TRUE(cluster.still_good(g));
  EXPECT_TRUE(cell.still_good(g));
  // One cell of ten seen (its unknown neighbour mapped): under a fifth, kept.
  g.set(CellIndex(11, 0, 0), CellState::kOccupied);
  EXPECT_FALSE(map::is_frontier(g, CellIndex(10, 0, 0)));
  EXPECT_TRUE(cluster.still_good(g));
  // Two of ten: a fifth, dropped; the cell course still goes on.
  g.set(CellIndex(11, 1, 0), CellState::kOccupied);
  EXPECT_TRUE(cluster.cluster_seen(g));
  EXPECT_FALSE(cluster.still_good(g));
  EXPECT_FALSE(cell.cluster_seen(g));
  EXPECT_TRUE(cell.still_good(g));
  // The target cell itself seen ends the cell course, not the cluster course (one of ten).
  DenseGrid h = room();
  h.set(CellIndex(11, 5, 0), CellState::kOccupied);
  EXPECT_TRUE(Course::from_plan(plan_to_column(h, 0.2), h).still_good(h));
  EXPECT_FALSE(Course::from_plan(plan_to_column(h, 0.0), h).still_good(h));
  // A blocked path ends both.
  DenseGrid b = room();
  b.set(CellIndex(6, 5, 0), CellState::kOccupied);
  EXPECT_FALSE(Course::from_plan(plan_to_column(b, 0.2), b).still_good(b));
  EXPECT_FALSE(Course::from_plan(plan_to_column(b, 0.0), b).still_good(b));
}

}  // namespace
}  // namespace harmex::explore
