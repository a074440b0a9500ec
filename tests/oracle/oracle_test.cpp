// oracle::run_oracle end to end on worlds small enough to work out by hand: a straight
// closed corridor and an L of two rooms (the views and the tour length), a sealed bent
// slot no camera can look into (unobservable, not a failure), the start scan, and the
// invariants of every result on seeded random worlds.
#include "harmex/oracle/oracle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "art_world.hpp"
#include "harmex/core/error.hpp"
#include "harmex/core/seeded_random.hpp"
#include "harmex/plan/astar.hpp"

namespace harmex::oracle {
namespace {

using testing::art_world;
using testing::Layer;
using testing::repeat;
using testing::solid_layer;

/// What every result must satisfy: the bounds below what was found, every chosen view
/// seeing a target cell, the views covering the target, the tour from the start through
/// every chosen view once with legs of geodesic length.
void check_invariants(const sim::World& world, const sim::GroundTruth& truth,
                      const sim::StartPose& start, const OracleParams& p, const OracleResult& r) {
  const std::size_t views = r.cover.chosen.size();
  ASSERT_EQ(r.views.size(), views);
  EXPECT_LE(r.cover.lp_bound, static_cast<double>(views) + 1e-6);
  EXPECT_LE(r.cover.lower_bound, static_cast<double>(views));
  EXPECT_GE(r.cover.lower_bound, std::ceil(r.cover.lp_bound - 1e-6));
  EXPECT_EQ(r.observable_cells + r.unobservable_cells, r.surface_cells);
  EXPECT_EQ(r.unobservable.size(), r.unobservable_cells);
  // Recast every chosen view (and the start scan) and count what they see.
  const SurfaceCells cells(truth);
  const ViewCaster caster(world, truth, cells, world.spec().camera, p.visibility.ray_stride_px);
  std::vector<std::uint8_t> seen(cells.size(), 0);
  if (p.start_scan) {
    for (std::uint32_t id :
         caster.cells_seen(start.position, start.yaw_deg, truth.is_2d() ? 0.0 : start.pitch_deg)) {
      seen[id] = 1;
    }
  }
  const std::vector<std::uint8_t> by_start = seen;
  for (const OracleView& v : r.views) {
    const std::vector<std::uint32_t> ids =
        caster.cells_seen(v.pose.position_m, v.pose.yaw_deg, v.pose.pitch_deg);
    EXPECT_EQ(ids.size(), v.cells_seen);
    const bool sees_target = std::any_of(ids.begin(), ids.end(), [&](std::uint32_t id) {
      return by_start[id] == 0;  // every cell it sees is observable; the target lacks the start's
    });
    EXPECT_TRUE(sees_target) << "a chosen view sees nothing the start scan does not";
    for (std::uint32_t id : ids) seen[id] = 1;
  }
  const auto covered = static_cast<std::size_t>(std::count(seen.begin(), seen.end(), 1));
  EXPECT_EQ(covered, r.covered_cells);
  EXPECT_GE(static_cast<double>(covered),
            std::ceil(p.cover.coverage_fraction * r.observable_cells - 1e-9));
  if (p.cover.coverage_fraction == 1.0) {
    EXPECT_EQ(covered, r.observable_cells);
  }
  for (const Eigen::Vector3i& k : r.unobservable) EXPECT_EQ(seen[cells.id_of(k)], 0);
  // The tour: legs that are the grid's shortest paths (plan::astar), from the start.
  const map::DenseGrid grid = free_space_grid(truth);
  Eigen::Vector3i at = truth.index_of(start.position);
  Eigen::Vector3d start_view = truth.center(at);
  if (truth.is_2d()) start_view.z() = start.position.z();
  double path = (start.position - start_view).norm();
  if (r.views.empty()) path = 0.0;
  for (std::size_t k = 0; k < r.views.size(); ++k) {
    const Eigen::Vector3i& c = r.views[k].pose.cell;
    const plan::AStarResult a = plan::astar(grid, at - truth.min_index(), c - truth.min_index());
    ASSERT_TRUE(a.found());
    path += a.length_m;
    EXPECT_NEAR(r.views[k].path_m, path, 1e-9) << "view " << k;
    at = c;
  }
  EXPECT_NEAR(r.tour_length_m, path, 1e-9);
  EXPECT_LE(r.tour_lower_bound_m, r.tour_length_m + 1e-9);
  EXPECT_LE(r.tour_length_m, r.nearest_neighbour_length_m + 1e-9);
  // Each chosen view exactly once.
  std::multiset<std::tuple<int, int, int, double, double>> chosen, toured;
  for (const OracleView& v : r.views) {
    toured.insert(
        {v.pose.cell.x(), v.pose.cell.y(), v.pose.cell.z(), v.pose.yaw_deg, v.pose.pitch_deg});
  }
  const std::vector<ViewPose> all = candidate_views(truth, start.position, p.candidates);
  for (std::size_t c : r.cover.chosen) {
    const ViewPose& v = all[c];
    chosen.insert({v.cell.x(), v.cell.y(), v.cell.z(), v.yaw_deg, v.pitch_deg});
  }
  EXPECT_EQ(chosen, toured);
  EXPECT_EQ(std::set(toured.begin(), toured.end()).size(), toured.size());
}

TEST(Oracle, ACorridorTakesOneViewFromEachEndLookingAlongIt) {
  // From x = 2 and x = 10 on the axis (the lattice's only two positions at 1.6 m): no view
  // sees both end walls, so at least 2 views; a view at x = 2 looking +x sees the side walls
  // from x = 4.9 on (half-angle 32.5 deg at 1.5 cells aside) and the floor and ceiling from
  // 5.6 (25.5 deg), one at x = 10 looking -x up to x = 8.1 and 7.4, so these two are a
  // cover, and none with both views at one end is (a view sees nothing within 2.3 cells
  // beside it). The tour: from the start at x = 2 to x = 10, 8 cells.
  const sim::WorldSpec spec = testing::corridor();
  const sim::World world(spec);
  const sim::GroundTruth truth(world);
  OracleParams p;
  p.candidates.view_spacing_m = 1.6;
  p.start_scan = false;
  const OracleResult r = run_oracle(world, truth, spec.start, p);
  EXPECT_EQ(r.candidate_positions, 2u);
  EXPECT_EQ(r.candidates, 72u);
  EXPECT_EQ(r.surface_cells, 150u);
  EXPECT_EQ(r.unobservable_cells, 0u);
  EXPECT_EQ(r.cover.status, CoverStatus::kOptimal) << r.cover.message;
  ASSERT_EQ(r.views.size(), 2u);
  EXPECT_EQ(r.views[0].pose.cell, Eigen::Vector3i(2, 2, 2));
  EXPECT_EQ(r.views[1].pose.cell, Eigen::Vector3i(10, 2, 2));
  EXPECT_GT(std::cos(r.views[0].pose.yaw_deg * M_PI / 180.0), 0.5);   // looking +x
  EXPECT_LT(std::cos(r.views[1].pose.yaw_deg * M_PI / 180.0), -0.5);  // looking -x
  EXPECT_NEAR(r.tour_length_m, 1.6, 1e-9);
  EXPECT_NEAR(r.tour_lower_bound_m, 1.6, 1e-9);
  EXPECT_LE(r.cover.lp_bound, 2.0 + 1e-9);
  EXPECT_GE(r.cover.lp_bound, 1.0);
  check_invariants(world, truth, spec.start, p, r);
}

TEST(Oracle, TheStartScanCountsAsSeen) {
  // Looking down the corridor from the start (yaw 0) is the view at x = 2 already: one more
  // view from x = 10, the same 1.6 m.
  sim::WorldSpec spec = testing::corridor();
  spec.start.yaw_deg = 0.0;
  const sim::World world(spec);
  const sim::GroundTruth truth(world);
  OracleParams p;
  p.candidates.view_spacing_m = 1.6;
  const OracleResult r = run_oracle(world, truth, spec.start, p);
  EXPECT_GT(r.start_scan_cells, 0u);
  ASSERT_EQ(r.views.size(), 1u);
  EXPECT_EQ(r.views[0].pose.cell, Eigen::Vector3i(10, 2, 2));
  EXPECT_NEAR(r.tour_length_m, 1.6, 1e-9);
  EXPECT_EQ(r.covered_cells, r.observable_cells);
  check_invariants(world, truth, spec.start, p, r);
}

TEST(Oracle, AnLOfTwoRoomsTakesTwoViewsInEachRoomAndTheTourGoesThroughTheDoor) {
  // A wide camera (150 deg square): two opposite views from a room's one candidate cell see
  // its walls, one view cannot (a pinhole sees only what is in front of it), and neither
  // room's views see into the other beyond a few cells through the one-cell door. So 4 views,
  // 2 at A's (2, 2, 2), 2 at B's (6, 6, 2), and the tour through the door (5, 4, 2):
  // (2,2) -> (5,3) is sqrt(2) + 2 cells, the door 2 straight steps, (5,5) -> (6,6) sqrt(2).
  sim::WorldSpec spec = testing::l_rooms();
  spec.camera.width = 256;
  spec.camera.height = 256;
  spec.camera.hfov_deg = 150.0;
  spec.camera.max_range_m = 10.0;
  const sim::World world(spec);
  const sim::GroundTruth truth(world);
  OracleParams p;
  p.candidates.view_spacing_m = 0.8;  // 4 cells from (2, 2, 2): A's and B's centres only
  p.start_scan = false;
  const OracleResult r = run_oracle(world, truth, spec.start, p);
  EXPECT_EQ(r.candidate_positions, 2u);
  EXPECT_EQ(r.unobservable_cells, 0u);
  EXPECT_EQ(r.cover.status, CoverStatus::kOptimal) << r.cover.message;
  ASSERT_EQ(r.views.size(), 4u);
  EXPECT_EQ(r.views[0].pose.cell, Eigen::Vector3i(2, 2, 2));
  EXPECT_EQ(r.views[1].pose.cell, Eigen::Vector3i(2, 2, 2));
  EXPECT_EQ(r.views[2].pose.cell, Eigen::Vector3i(6, 6, 2));
  EXPECT_EQ(r.views[3].pose.cell, Eigen::Vector3i(6, 6, 2));
  const double through_door_m = 0.2 * (4.0 + 2.0 * std::sqrt(2.0));
  EXPECT_NEAR(r.tour_length_m, through_door_m, 1e-9);
  EXPECT_NEAR(r.tour_lower_bound_m, through_door_m, 1e-9);
  EXPECT_GT(r.tour_length_m, 0.2 * std::hypot(4.0, 4.0));  // longer than the straight line
  EXPECT_LE(r.cover.lp_bound, 4.0 + 1e-9);
  check_invariants(world, truth, spec.start, p, r);
}

TEST(Oracle, ASealedBentSlotIsUnobservableNotAFailure) {
  // A room (inside x, y, z 1..5) with a slot one cell across into its -y wall: down from
  // (3, 0, 3) to (3, -2, 3), then along +x to (7, -2, 3), sealed. No straight ray from the
  // room turns the corner, so the slot's far end cannot be seen from any candidate (all in
  // the room, clear of its walls).
  const int nx = 10, ny = 10;
  Layer inside(ny, std::string(nx, '#'));
  for (int y = 4; y <= 8; ++y) {
    for (int x = 1; x <= 5; ++x) inside[y][x] = '.';
  }
  Layer slot = inside;  // at z = 3: the room's y 1..5 is rows 4..8; the slot runs below
  slot[3][3] = slot[2][3] = slot[1][3] = '.';
  for (int x = 4; x <= 7; ++x) slot[1][x] = '.';
  std::vector<Layer> layers{solid_layer(nx, ny), inside, inside, slot, inside, inside,
                            solid_layer(nx, ny)};
  const sim::WorldSpec spec = art_world(layers, {3, 6, 3});
  const sim::World world(spec);
  const sim::GroundTruth truth(world);
  // The slot is reachable free space, so its walls are surface cells.
  ASSERT_NE(truth.flags({7, 1, 3}) & sim::GroundTruth::kReachable, 0);
  ASSERT_NE(truth.flags({8, 1, 3}) & sim::GroundTruth::kSurface, 0);  // the seal
  OracleParams p;
  p.candidates.view_spacing_m = 0.2;
  const OracleResult r = run_oracle(world, truth, spec.start, p);
  EXPECT_GT(r.unobservable_cells, 0u);
  auto unobservable = [&](const Eigen::Vector3i& k) {
    return std::find(r.unobservable.begin(), r.unobservable.end(), k) != r.unobservable.end();
  };
  // The seal and the walls round the slot's last cells.
  for (const Eigen::Vector3i& k :
       {Eigen::Vector3i(8, 1, 3), Eigen::Vector3i(7, 0, 3), Eigen::Vector3i(7, 2, 3),
        Eigen::Vector3i(7, 1, 2), Eigen::Vector3i(7, 1, 4), Eigen::Vector3i(6, 0, 3)}) {
    EXPECT_TRUE(unobservable(k)) << k.transpose();
  }
  // The room's own walls are all seen, and the rest is covered.
  EXPECT_FALSE(unobservable({3, 3, 1}));
  EXPECT_EQ(r.cover.status, CoverStatus::kOptimal) << r.cover.message;
  EXPECT_EQ(r.covered_cells, r.observable_cells);
  check_invariants(world, truth, spec.start, p, r);
}

TEST(Oracle, SameInputsSameResultAndInvariantsOnRandomWorlds) {
  std::mt19937_64 rng(stream_seed(11, "oracle.random_worlds"));
  for (int trial = 0; trial < 3; ++trial) {
    // A closed room 12 x 8 x 5 inside with a few random pillars and a 2D variant.
    const int nx = 14, ny = 10, nz = 7;
    Layer inside(ny, std::string(nx, '#'));
    for (int y = 1; y < ny - 1; ++y) {
      for (int x = 1; x < nx - 1; ++x) inside[y][x] = '.';
    }
    for (int k = 0; k < 3; ++k) {
      const int x = 3 + static_cast<int>(uniform_below(rng, nx - 6));
      const int y = 3 + static_cast<int>(uniform_below(rng, ny - 6));
      inside[y][x] = '#';
    }
    std::vector<Layer> layers{solid_layer(nx, ny)};
    for (const Layer& l : repeat(inside, nz - 2)) layers.push_back(l);
    layers.push_back(solid_layer(nx, ny));
    sim::WorldSpec spec = art_world(layers, {1, 1, 3});
    spec.start.yaw_deg = 360.0 * uniform_unit(rng);
    spec.camera.width = 64;
    spec.camera.height = 48;
    spec.camera.max_range_m = 3.0;
    spec.mode_2d = trial == 2;
    const sim::World world(spec);
    const sim::GroundTruth truth(world);
    OracleParams p;
    p.candidates.view_spacing_m = 0.6;
    p.cover.coverage_fraction = trial == 1 ? 0.9 : 1.0;
    const OracleResult a = run_oracle(world, truth, spec.start, p);
    const OracleResult b = run_oracle(world, truth, spec.start, p);
    ASSERT_EQ(a.cover.status, CoverStatus::kOptimal) << trial << ": " << a.cover.message;
    EXPECT_EQ(a.cover.chosen, b.cover.chosen) << trial;
    EXPECT_EQ(a.tour_length_m, b.tour_length_m) << trial;
    EXPECT_GT(a.views.size(), 0u);
    check_invariants(world, truth, spec.start, p, a);
  }
}

TEST(Oracle, AStartOutsideTheReachableSpaceIsAnError) {
  const sim::WorldSpec spec = testing::corridor();
  const sim::World world(spec);
  const sim::GroundTruth truth(world);
  sim::StartPose bad = spec.start;
  bad.position = Eigen::Vector3d(0.1, 0.1, 0.1);  // in the wall
  EXPECT_THROW(run_oracle(world, truth, bad, OracleParams{}), InvalidArgument);
  OracleParams p;
  p.cover.time_limit_s = -1.0;
  EXPECT_THROW(run_oracle(world, truth, spec.start, p), InvalidArgument);
}

}  // namespace
}  // namespace harmex::oracle
