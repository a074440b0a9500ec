// sim::draw_start_poses: the candidates of a box room by count, the clearance from every
// solid, reachability only (a closed pocket is never drawn), distinct and reproducible
// draws, the 2D layer, and a world with no cell clear enough.
#include "harmex/sim/start_poses.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <tuple>

#include "harmex/core/error.hpp"

namespace harmex::sim {
namespace {

using V = Eigen::Vector3d;

BoxSolid box(const V& lo, const V& hi) { return BoxSolid{Eigen::AlignedBox3d(lo, hi)}; }

/// A closed room with inside [0, n * 0.2]^3, 0.2 m walls, bounds hugging the walls, and a
/// closed 3-cell cube pocket (hollow inside a solid block) in one corner when `pocket`.
WorldSpec room(int n, bool pocket) {
  const double e = n * 0.2, lo = -0.2, hi = e + 0.2;
  WorldSpec spec;
  spec.name = "room";
  spec.resolution_m = 0.2;
  spec.bounds = Eigen::AlignedBox3d(V::Constant(lo), V::Constant(hi));
  for (int axis = 0; axis < 3; ++axis) {
    V a = V::Constant(lo), b = V::Constant(hi);
    b[axis] = 0.0;
    spec.solids.push_back(box(a, b));
    a = V::Constant(lo);
    a[axis] = e;
    spec.solids.push_back(box(a, V::Constant(hi)));
  }
  if (pocket) {
    // A 1.4 m shell whose inside (0.2 .. 1.2)^3 is free but closed.
    spec.solids.push_back(box(V(0, 0, 0), V(1.4, 1.4, 0.2)));
    spec.solids.push_back(box(V(0, 0, 1.2), V(1.4, 1.4, 1.4)));
    spec.solids.push_back(box(V(0, 0, 0), V(0.2, 1.4, 1.4)));
    spec.solids.push_back(box(V(1.2, 0, 0), V(1.4, 1.4, 1.4)));
    spec.solids.push_back(box(V(0, 0, 0), V(1.4, 0.2, 1.4)));
    spec.solids.push_back(box(V(0, 1.2, 0), V(1.4, 1.4, 1.4)));
  }
  spec.start.position = V::Constant(e - 0.5);
  return spec;
}

TEST(StartPoses, CandidatesOfABoxRoomAreItsInsideLessTheClearance) {
  const GroundTruth truth{World(room(10, false))};
  // 0.4 m = 2 cells: the two layers next to each wall are out, 6^3 of 10^3 cells remain.
  EXPECT_EQ(start_candidates(truth, 0.4).size(), 6u * 6 * 6);
  // 0: every reachable cell.
  EXPECT_EQ(start_candidates(truth, 0.0).size(), 10u * 10 * 10);
  // 0.25 m: a cell whose centre is 0.2 m from a wall cell's centre is out, 0.28 m (a
  // diagonal) is in: one layer per wall.
  EXPECT_EQ(start_candidates(truth, 0.25).size(), 8u * 8 * 8);
}

TEST(StartPoses, DrawsAreReachableClearDistinctAndReproducible) {
  const World world(room(10, true));
  const GroundTruth truth(world);
  StartDrawParams p;
  p.count = 20;
  p.seed = 7;
  p.clearance_m = 0.3;
  const std::vector<StartPose> a = draw_start_poses(truth, p);
  ASSERT_EQ(a.size(), 20u);
  std::set<std::tuple<double, double, double>> cells;
  for (const StartPose& s : a) {
    const Eigen::Vector3i k = truth.index_of(s.position);
    EXPECT_NE(truth.flags(k) & GroundTruth::kReachable, 0) << s.position.transpose();
    // Never inside the closed pocket, whose free inside is (0.2, 1.2)^3.
    EXPECT_FALSE((s.position.array() > 0.2).all() && (s.position.array() < 1.2).all());
    // No solid cell centre within the clearance.
    for (int dz = -2; dz <= 2; ++dz)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const Eigen::Vector3i n = k + Eigen::Vector3i(dx, dy, dz);
          if ((truth.center(n) - s.position).norm() <= 0.3) {
            EXPECT_EQ(truth.flags(n) & GroundTruth::kSolid, 0) << s.position.transpose();
          }
        }
    EXPECT_GE(s.yaw_deg, 0.0);
    EXPECT_LT(s.yaw_deg, 360.0);
    EXPECT_EQ(s.pitch_deg, 0.0);
    cells.emplace(s.position.x(), s.position.y(), s.position.z());
  }
  EXPECT_EQ(cells.size(), 20u);  // without replacement
  const std::vector<StartPose> b = draw_start_poses(truth, p);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position);
    EXPECT_EQ(a[i].yaw_deg, b[i].yaw_deg);
  }
  p.seed = 8;
  const std::vector<StartPose> c = draw_start_poses(truth, p);
  int same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i].position == c[i].position;
  EXPECT_LT(same, 5);
}

TEST(StartPoses, MoreDrawsThanCellsReuseThemAllEvenly) {
  const GroundTruth truth{World(room(4, false))};
  StartDrawParams p;
  p.clearance_m = 0.0;
  p.count = 2 * 64;  // the 4^3 inside, twice
  std::map<std::tuple<double, double, double>, int> uses;
  for (const StartPose& s : draw_start_poses(truth, p))
    ++uses[{s.position.x(), s.position.y(), s.position.z()}];
  EXPECT_EQ(uses.size(), 64u);
  for (const auto& [cell, n] : uses) EXPECT_EQ(n, 2);
}

TEST(StartPoses, TwoDimensionalDrawsStayInTheStartsLayer) {
  WorldSpec spec = room(10, false);
  spec.mode_2d = true;
  const GroundTruth truth{World(spec)};
  StartDrawParams p;
  p.count = 10;
  for (const StartPose& s : draw_start_poses(truth, p)) {
    EXPECT_DOUBLE_EQ(s.position.z(), truth.center(truth.start_index()).z());
  }
  // The layer's 10 x 10 cells less two per wall side (no z clearance in 2D).
  EXPECT_EQ(start_candidates(truth, 0.4).size(), 6u * 6);
}

TEST(StartPoses, NoCellClearEnoughOrBadParamsAreErrors) {
  const GroundTruth truth{World(room(4, false))};
  StartDrawParams p;
  p.clearance_m = 0.5;  // the 0.8 m room has no cell 0.5 m from every wall
  EXPECT_THROW(draw_start_poses(truth, p), InvalidArgument);
  p.clearance_m = 0.0;
  p.count = 0;
  EXPECT_THROW(draw_start_poses(truth, p), InvalidArgument);
  p.count = 1;
  p.clearance_m = -1.0;
  EXPECT_THROW(draw_start_poses(truth, p), InvalidArgument);
}

}  // namespace
}  // namespace harmex::sim
