// oracle::candidate_views and the visibility of the views: lattice positions clear of the
// walls, the fan of orientations, the 2D layer, and the cells a view sees by ray casting.
#include "harmex/oracle/candidates.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "art_world.hpp"
#include "harmex/core/error.hpp"
#include "harmex/oracle/visibility.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::oracle {
namespace {

using testing::art_world;
using testing::corridor;
using testing::Layer;
using testing::repeat;
using testing::solid_layer;

/// A closed box with inside 5 x 5 x 5 cells (x, y, z 1..5).
sim::WorldSpec box_room() {
  const Layer inside = {"#######", "#.....#", "#.....#", "#.....#",
                        "#.....#", "#.....#", "#######"};
  std::vector<Layer> layers{solid_layer(7, 7)};
  for (const Layer& l : repeat(inside, 5)) layers.push_back(l);
  layers.push_back(solid_layer(7, 7));
  return art_world(layers, {3, 3, 3});
}

TEST(Candidates, EveryClearCellAtTheCellSpacingWithTwelveYawsAndThreePitches) {
  const sim::World world(box_room());
  const sim::GroundTruth truth(world);
  CandidateParams p;
  p.view_spacing_m = 0.2;  // the cell: every clear cell
  const std::vector<ViewPose> views = candidate_views(truth, world.spec().start.position, p);
  // Clear of the walls by one cell: the inner 3 x 3 x 3.
  ASSERT_EQ(views.size(), 27u * 12 * 3);
  std::set<std::tuple<int, int, int>> cells;
  for (const ViewPose& v : views) {
    cells.insert({v.cell.x(), v.cell.y(), v.cell.z()});
    EXPECT_TRUE((v.cell.array() >= 2).all() && (v.cell.array() <= 4).all()) << v.cell;
    EXPECT_TRUE(v.position_m.isApprox(truth.center(v.cell)));
  }
  EXPECT_EQ(cells.size(), 27u);
  // Per position: pitches outer, yaws inner, exactly 0, 30, ..., 330.
  for (int k = 0; k < 36; ++k) {
    EXPECT_DOUBLE_EQ(views[k].yaw_deg, 30.0 * (k % 12));
    EXPECT_DOUBLE_EQ(views[k].pitch_deg, p.pitches_deg[k / 12]);
  }
  // A clearance of 2 cells leaves the centre only; 0 every inside cell.
  p.clearance_cells = 2;
  EXPECT_EQ(candidate_views(truth, world.spec().start.position, p).size(), 36u);
  p.clearance_cells = 0;
  EXPECT_EQ(candidate_views(truth, world.spec().start.position, p).size(), 125u * 36);
}

TEST(Candidates, TheLatticeIsAnchoredAtTheStart) {
  const sim::World world(corridor());
  const sim::GroundTruth truth(world);
  CandidateParams p;
  p.view_spacing_m = 1.6;  // 8 cells from x = 2: x = 2 and 10 on the axis
  const std::vector<ViewPose> views = candidate_views(truth, world.spec().start.position, p);
  ASSERT_EQ(views.size(), 2u * 36);
  EXPECT_EQ(views.front().cell, Eigen::Vector3i(2, 2, 2));
  EXPECT_EQ(views.back().cell, Eigen::Vector3i(10, 2, 2));
  // 0.4 m: every other cell of x 2..10.
  p.view_spacing_m = 0.4;
  EXPECT_EQ(candidate_views(truth, world.spec().start.position, p).size(), 5u * 36);
}

TEST(Candidates, TwoDimensionalWorldsKeepTheStartsLayerAndHeightAndPitchZero) {
  sim::WorldSpec spec = box_room();
  spec.mode_2d = true;
  spec.start.position.z() = 0.75;  // inside cell z = 3, off its centre
  const sim::World world(spec);
  const sim::GroundTruth truth(world);
  CandidateParams p;
  p.view_spacing_m = 0.2;
  const std::vector<ViewPose> views = candidate_views(truth, spec.start.position, p);
  ASSERT_EQ(views.size(), 9u * 12);  // the 3 x 3 clear cells of the layer, yaws only
  for (const ViewPose& v : views) {
    EXPECT_EQ(v.cell.z(), 3);
    EXPECT_DOUBLE_EQ(v.position_m.z(), 0.75);
    EXPECT_DOUBLE_EQ(v.pitch_deg, 0.0);
  }
}

TEST(Candidates, BadParamsNameTheField) {
  auto message = [](const CandidateParams& p) {
    try {
      p.validate();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CandidateParams p;
  p.view_spacing_m = 0.0;
  EXPECT_NE(message(p).find("candidates.view_spacing_m"), std::string::npos);
  p = {};
  p.clearance_cells = -1;
  EXPECT_NE(message(p).find("candidates.clearance_cells"), std::string::npos);
  p = {};
  p.yaw_step_deg = 0.0;
  EXPECT_NE(message(p).find("candidates.yaw_step_deg"), std::string::npos);
  p = {};
  p.pitches_deg = {95.0};
  EXPECT_NE(message(p).find("candidates.pitches_deg"), std::string::npos);
  EXPECT_EQ(message(CandidateParams{}), "");
}

TEST(Visibility, AViewDownTheCorridorSeesTheFarEndAndNotTheWallBehind) {
  const sim::World world(corridor());
  const sim::GroundTruth truth(world);
  const SurfaceCells cells(truth);
  // The inside walls, 6-adjacent to the inside: 2 x (11 x 3) side, 2 x (11 x 3) floor and
  // ceiling, 2 x (3 x 3) ends.
  ASSERT_EQ(cells.size(), 4u * 33 + 18);
  const ViewCaster caster(world, truth, cells, world.spec().camera, 1);
  EXPECT_EQ(caster.rays_per_view(), 128u * 96);
  const Eigen::Vector3d at = truth.center({2, 2, 2});
  const std::vector<std::uint32_t> seen = caster.cells_seen(at, 0.0, 0.0);
  ASSERT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  ASSERT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
  auto sees = [&](const Eigen::Vector3i& k) {
    const std::int32_t id = cells.id_of(k);
    EXPECT_GE(id, 0) << k.transpose() << " is not a surface cell";
    return std::binary_search(seen.begin(), seen.end(), static_cast<std::uint32_t>(id));
  };
  for (int y = 1; y <= 3; ++y) {
    for (int z = 1; z <= 3; ++z) EXPECT_TRUE(sees({12, y, z})) << y << " " << z;  // far end
    for (int z = 1; z <= 3; ++z) EXPECT_FALSE(sees({0, y, z}));                   // behind
  }
  // The side walls from where the half field of view (32.5 deg) reaches them, 1.5 cells
  // aside: 2.36 cells ahead of the camera at x = 2.5, so cell 5 on, and not cell 3 or before.
  EXPECT_TRUE(sees({5, 0, 2}));
  EXPECT_TRUE(sees({11, 4, 2}));
  EXPECT_FALSE(sees({3, 0, 2}));
  EXPECT_FALSE(sees({2, 4, 2}));
  // A range shorter than the corridor: the far end is out of reach.
  sim::CameraParams near = world.spec().camera;
  near.max_range_m = 1.0;
  const ViewCaster short_caster(world, truth, cells, near, 1);
  const std::vector<std::uint32_t> short_seen = short_caster.cells_seen(at, 0.0, 0.0);
  EXPECT_FALSE(std::binary_search(short_seen.begin(), short_seen.end(),
                                  static_cast<std::uint32_t>(cells.id_of({12, 2, 2}))));
  EXPECT_LT(short_seen.size(), seen.size());
}

TEST(Visibility, SubsampledRaysSeeASubsetAndThreadsDoNotChangeTheResult) {
  const sim::World world(corridor());
  const sim::GroundTruth truth(world);
  const SurfaceCells cells(truth);
  CandidateParams cp;
  cp.view_spacing_m = 0.4;
  const std::vector<ViewPose> views = candidate_views(truth, world.spec().start.position, cp);
  const ViewCaster full(world, truth, cells, world.spec().camera, 1);
  const ViewCaster sub(world, truth, cells, world.spec().camera, 3);
  EXPECT_EQ(sub.rays_per_view(), 43u * 32);  // u = 1, 4, ..., 127; v = 1, ..., 94
  VisibilityParams one, two;
  one.threads = 1;
  two.threads = 2;
  const Visibility a = compute_visibility(full, views, one);
  const Visibility b = compute_visibility(full, views, two);
  const Visibility c = compute_visibility(sub, views, two);
  EXPECT_EQ(a.seen, b.seen);
  EXPECT_EQ(a.seen_by, b.seen_by);
  EXPECT_EQ(a.rays_cast, views.size() * 128u * 96);
  std::size_t fewer = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    EXPECT_TRUE(
        std::includes(a.seen[v].begin(), a.seen[v].end(), c.seen[v].begin(), c.seen[v].end()));
    fewer += c.seen[v].size() < a.seen[v].size() ? 1 : 0;
  }
  EXPECT_GT(fewer, 0u);
  for (std::size_t id = 0; id < cells.size(); ++id) {
    std::uint32_t n = 0;
    for (const auto& s : a.seen) n += std::binary_search(s.begin(), s.end(), id) ? 1 : 0;
    EXPECT_EQ(a.seen_by[id], n);
  }
}

}  // namespace
}  // namespace harmex::oracle
