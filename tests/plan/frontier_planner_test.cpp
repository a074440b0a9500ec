#include "harmex/plan/frontier_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "harmex/core/camera.hpp"
#include "harmex/core/error.hpp"
#include "harmex/explore/explorer.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/astar.hpp"
#include "harmex/plan/path_utils.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sources/sim_depth_source.hpp"
#include "test_worlds.hpp"

namespace harmex::plan {

using explore::ExplorationResult;
using explore::Explorer;
using explore::ExplorerParams;
using explore::PathPose;
using explore::Termination;

using explore::CoverageSample;
using sources::SimDepthSource;

// Worlds the planner tests of this folder share (nearest_frontier_planner_test.cpp declares
// them again): hand-built grids, seeded random half-known ones, and a small exploration
// loop with its own ideal depth sensor, so that "explores to completion" can be tested
// without the full explorer.
namespace testworlds {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

DenseGrid half_known_room(bool two_d) {
  // 20 x 11 (x 5) cells of 0.2 m: x <= 13 known free, x >= 14 unknown, so the frontier is
  // the column x = 13. A pillar at x 6..7, y 3..7 stands between the sensor and it.
  DenseGrid g({20, 11, two_d ? 1 : 5}, Eigen::Vector3d::Zero(), 0.2, CellState::kUnknown);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const CellIndex c = g.unlinear(i);
    if (c.x() <= 13) g.set(i, CellState::kFree);
    if (c.x() >= 6 && c.x() <= 7 && c.y() >= 3 && c.y() <= 7) g.set(i, CellState::kOccupied);
  }
  return g;
}

RandomWorld random_partial_world(int seed, bool two_d) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed) + 100);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomWorld w;
  w.grid = DenseGrid({24, 24, two_d ? 1 : 10}, Eigen::Vector3d(-1.0, 0.5, 2.0), 0.2,
                     CellState::kUnknown);
  const CellIndex s(3 + static_cast<int>(rng() % 18), 3 + static_cast<int>(rng() % 18),
                    two_d ? 0 : 2 + static_cast<int>(rng() % 6));
  const double radius = 5.0 + 8.0 * u(rng);
  for (std::size_t i = 0; i < w.grid.size(); ++i) {
    const CellIndex c = w.grid.unlinear(i);
    if ((c - s).cast<double>().norm() > radius) continue;  // unknown beyond the radius
    w.grid.set(i, u(rng) < 0.15 ? CellState::kOccupied : CellState::kFree);
  }
  w.grid.set(s, CellState::kFree);
  w.sensor = w.grid.center(s) + Eigen::Vector3d(0.05 * u(rng), -0.05 * u(rng), 0.05 * u(rng));
  return w;
}

namespace {

// Marks what a perfect depth camera at the pose sees of `truth` in `known`: every free cell
// a ray crosses, and the first occupied one, out to the range.
void scan(const DenseGrid& truth, DenseGrid& known, const PlannerConfig& config,
          const Eigen::Vector3d& position, double yaw_deg, double pitch_deg) {
  const bool two_d = truth.is_2d();
  const Eigen::Matrix3d r = camera_pose(position, yaw_deg, two_d ? 0.0 : pitch_deg).linear();
  const PinholeIntrinsics& k = config.intrinsics;
  const int w = 64, h = two_d ? 1 : 48;
  const double step = 0.25 * truth.cell_m();
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double v = two_d ? k.cy : (j + 0.5) * k.height / h - 0.5;
      const Eigen::Vector3d d = r * k.ray((i + 0.5) * k.width / w - 0.5, v).normalized();
      // Fine stepping is exact enough here: the test only needs every cell seen eventually.
      for (double t = 0.0; t <= config.max_range_m; t += step) {
        Eigen::Vector3d p = position + t * d;
        if (two_d) p.z() = truth.origin_m().z() + 0.5 * truth.cell_m();
        const std::optional<CellIndex> c = truth.cell_of(p);
        if (!c) break;
        known.set(*c, truth.state(*c));
        if (truth.state(*c) != CellState::kFree) break;
      }
    }
  }
}

DenseGrid truth_world(bool two_d) {
  // A walled room with an inner wall and a doorway, and a pillar; 0.2 m cells.
  const Eigen::Vector3i dims = two_d ? Eigen::Vector3i(30, 20, 1) : Eigen::Vector3i(20, 14, 6);
  DenseGrid g(dims, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const CellIndex c = g.unlinear(i);
    const bool border = c.x() == 0 || c.y() == 0 || c.x() == dims.x() - 1 ||
                        c.y() == dims.y() - 1 || (!two_d && (c.z() == 0 || c.z() == dims.z() - 1));
    const int wall_x = dims.x() / 2;
    const bool door = c.y() >= dims.y() - 6 && c.y() <= dims.y() - 3;
    const bool inner = c.x() == wall_x && !door;
    const bool pillar = c.x() >= 4 && c.x() <= 5 && c.y() >= 4 && c.y() <= 5;
    if (border || inner || pillar) g.set(i, CellState::kOccupied);
  }
  return g;
}

}  // namespace

ExploreOutcome explore(Planner& planner, const PlannerConfig& config, bool two_d, int max_plans) {
  const DenseGrid truth = truth_world(two_d);
  DenseGrid known(truth.dims(), truth.origin_m(), truth.cell_m(), CellState::kUnknown);
  Eigen::Vector3d position = truth.center(CellIndex(2, 2, two_d ? 0 : 2));
  double yaw = 30.0, pitch = 0.0;
  scan(truth, known, config, position, yaw, pitch);
  ExploreOutcome out;
  for (out.steps = 0; out.steps < max_plans; ++out.steps) {
    const PlanResult r = planner.plan({known, position, yaw, pitch});
    if (r.status == PlanStatus::kNoFrontier) {
      out.complete = true;
      break;
    }
    if (r.status != PlanStatus::kPath) break;
    std::string why;
    if (!path_is_free(known, r.path, &why)) {
      ADD_FAILURE() << "plan " << out.steps << ": " << why;
      break;
    }
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      out.path_length_m += (r.path[i] - r.path[i - 1]).norm();
    }
    position = r.path.back();
    view_angles(r.goal_view_direction, yaw, pitch);
    scan(truth, known, config, position, yaw, pitch);
  }
  // Every free cell connected to the start must be known.
  const std::vector<std::uint8_t> reach =
      plan::reachable_mask(truth, CellIndex(2, 2, two_d ? 0 : 2));
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (reach[i] && known.state(i) == CellState::kUnknown) ++out.unknown_reachable_cells;
  }
  return out;
}

namespace {
Eigen::AlignedBox3d box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return {Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)};
}
sim::WorldSpec small_room() {
  sim::WorldSpec w;
  w.name = "small_room";
  w.resolution_m = 0.2;
  w.bounds = box(0, 0, 0, 4.4, 3.4, 2.4);
  w.solids = {
      sim::BoxSolid{box(0, 0, 0, 4.4, 3.4, 0.2)},   sim::BoxSolid{box(0, 0, 2.2, 4.4, 3.4, 2.4)},
      sim::BoxSolid{box(0, 0, 0, 0.2, 3.4, 2.4)},   sim::BoxSolid{box(4.2, 0, 0, 4.4, 3.4, 2.4)},
      sim::BoxSolid{box(0, 0, 0, 4.4, 0.2, 2.4)},   sim::BoxSolid{box(0, 3.2, 0, 4.4, 3.4, 2.4)},
      sim::BoxSolid{box(2.0, 0, 0, 2.2, 1.8, 2.4)}, sim::BoxSolid{box(2.0, 2.6, 0, 2.2, 3.4, 2.4)}};
  w.start.position = {1.0, 1.0, 1.1};
  w.camera.max_range_m = 4.0;
  return w;
}
}  // namespace

PlannerConfig small_room_config(std::uint64_t seed) {
  const sim::WorldSpec spec = small_room();
  PlannerConfig pc;
  pc.intrinsics = spec.camera.intrinsics();
  pc.max_range_m = spec.camera.max_range_m;
  pc.seed = seed;
  return pc;
}

ExplorationResult explore_small_room(Planner& planner, bool two_d) {
  sim::WorldSpec spec = small_room();
  spec.mode_2d = two_d;
  const sim::World world = sim::World::build(spec);
  const sim::GroundTruth truth(world);
  sim::DepthCamera camera(world, spec.camera, 1);
  SimDepthSource source(camera);
  ExplorerParams params;
  params.map.resolution_m = spec.resolution_m;
  params.bounds = spec.bounds;
  params.scan_spacing_m = spec.scan_spacing_m;
  params.mode_2d = spec.mode_2d;
  params.max_scans = 300;
  Explorer explorer(params, source, planner, [&truth](const map::OccupancyMap& m) {
    const sim::Coverage c = truth.coverage(m);
    return CoverageSample{c.surface_fraction, c.volume_fraction};
  });
  return explorer.run(spec.start.position, 0.0, 0.0);
}

}  // namespace testworlds

namespace {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;
using testworlds::half_known_room;

// Three rays in the plane at 0 and +-atan(1/2) from the view axis: fx = 2, pixels 0, 1, 2.
PlannerConfig three_ray_config(double max_range_m) {
  PlannerConfig c;
  c.intrinsics.width = 3;
  c.intrinsics.height = 1;
  c.intrinsics.fx = c.intrinsics.fy = 2.0;
  c.intrinsics.cx = 1.0;
  c.intrinsics.cy = 0.0;
  c.max_range_m = max_range_m;
  return c;
}

FrontierPlannerParams rays(int w, int h) {
  FrontierPlannerParams p;
  p.rays_w = w;
  p.rays_h = h;
  return p;
}

// A 10 x 7 plane of 1 m cells, camera in cell (0, 3) looking along +x. By hand, with the
// rays y = 3.5 + {0, +0.5, -0.5} (x - 0.5):
//  - up ray:     (0,3) (1,3) (1,4) (2,4) (3,4) (3,5) then (4,5), unknown: stops. (3,5) is a
//                frontier (its neighbour (4,5) is unknown): 1 cell, 7 visited.
//  - centre ray: (0,3) ... (8,3) then (9,3), unknown: stops. (8,3) is a frontier: 1, 10.
//  - down ray:   (0,3) (1,3) (1,2) (2,2) (3,2) (3,1) (4,1) then (5,1), occupied: stops.
//                (2,2) and (3,1) are frontiers of the unknown cell (2,1): 2 cells, 8 visited.
// Frontier cells no ray reaches ((8,y) for y != 3, (4,4), (4,6), (5,5), ...) do not count.
DenseGrid hand_counted_plane() {
  DenseGrid g({10, 7, 1}, Eigen::Vector3d::Zero(), 1.0, CellState::kFree);
  for (int y = 0; y < 7; ++y) g.set(CellIndex(9, y, 0), CellState::kUnknown);
  g.set(CellIndex(4, 5, 0), CellState::kUnknown);
  g.set(CellIndex(2, 1, 0), CellState::kUnknown);
  g.set(CellIndex(5, 1, 0), CellState::kOccupied);
  return g;
}

TEST(FrontierPlanner, ScoreEqualsAHandCountIn2D) {
  const DenseGrid g = hand_counted_plane();
  const FrontierPlanner planner(three_ray_config(100.0), rays(3, 1));
  PoseScore stats;
  EXPECT_EQ(planner.score(g, {0.5, 3.5, 0.5}, 0.0, 0.0, &stats), 4);
  EXPECT_EQ(stats.frontier_cells, 4);
  EXPECT_EQ(stats.rays, 3u);
  EXPECT_EQ(stats.cells_visited, 7u + 10u + 8u);
  const std::vector<CellIndex> expected = {CellIndex(3, 1, 0), CellIndex(2, 2, 0),
                                           CellIndex(8, 3, 0), CellIndex(3, 5, 0)};
  EXPECT_EQ(stats.seen, expected);  // linear order
  for (const CellIndex& c : stats.seen) EXPECT_TRUE(map::is_frontier(g, c));

  // Range 3 m: the up ray ends before (3,5) (entered at 3.35 m), the centre ray before
  // (8,3), the down ray reaches (2,2) at 1.68 m but not (3,1) at 3.35 m.
  const FrontierPlanner short_range(three_ray_config(3.0), rays(3, 1));
  EXPECT_EQ(short_range.score(g, {0.5, 3.5, 0.5}, 0.0, 0.0, &stats), 1);
  EXPECT_EQ(stats.seen, std::vector<CellIndex>{CellIndex(2, 2, 0)});

  // Looking the other way (yaw 180) the rays leave the grid at once: nothing is seen.
  EXPECT_EQ(planner.score(g, {0.5, 3.5, 0.5}, 180.0, 0.0), 0);
  // In 2D the pitch and the height are ignored.
  EXPECT_EQ(planner.score(g, {0.5, 3.5, 7.0}, 0.0, 40.0), 4);
}

TEST(FrontierPlanner, ScoreEqualsAHandCountIn3D) {
  // One ray along the optical axis (W = H = 1 hits the principal point) looking along +y
  // at pitch 0 from cell (2, 0, 2): cells (2, 0..6, 2), stopping at the unknown (2, 6, 2).
  // Its frontier (2, 5, 2) counts; (2, 7, 2) beyond it, also a frontier, does not.
  DenseGrid g({5, 10, 5}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  g.set(CellIndex(2, 6, 2), CellState::kUnknown);
  PlannerConfig c;
  c.max_range_m = 10.0;
  const FrontierPlanner one_ray(c, rays(1, 1));
  PoseScore stats;
  EXPECT_EQ(one_ray.score(g, g.center({2, 0, 2}), 90.0, 0.0, &stats), 1);
  EXPECT_EQ(stats.seen, std::vector<CellIndex>{CellIndex(2, 5, 2)});
  EXPECT_EQ(stats.cells_visited, 7u);
  // Pitched straight up from (2, 5, 0) the ray climbs the column (2, 5, 0..4), in which
  // only (2, 5, 2) has an unknown face neighbour.
  EXPECT_EQ(one_ray.score(g, g.center({2, 5, 0}), 0.0, 90.0, &stats), 1);
  EXPECT_EQ(stats.seen, std::vector<CellIndex>{CellIndex(2, 5, 2)});
  EXPECT_EQ(stats.cells_visited, 5u);  // z = 0..4, then the grid's top
}

TEST(FrontierPlanner, GoesToAndLooksAtTheOnlyFrontier) {
  for (const bool two_d : {true, false}) {
    SCOPED_TRACE(two_d ? "2D" : "3D");
    const DenseGrid g = half_known_room(two_d);
    const Eigen::Vector3d sensor =
        g.center(CellIndex(2, 5, two_d ? 0 : 2)) + Eigen::Vector3d(0.03, -0.04, 0.02);
    PlannerConfig c;
    c.seed = 3;
    FrontierPlanner planner(c);
    const PlanResult r = planner.plan({g, sensor, 0.0, 0.0});
    ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
    ASSERT_GE(r.path.size(), 1u);
    EXPECT_EQ(r.path.front(), sensor);
    std::string why;
    EXPECT_TRUE(path_is_free(g, r.path, &why)) << why;
    ASSERT_TRUE(r.target.has_value());
    EXPECT_TRUE(map::is_frontier(g, *r.target));
    EXPECT_EQ(r.target->x(), 13);  // the frontier is the column next to the unknown half
    EXPECT_NEAR(r.goal_view_direction.norm(), 1.0, 1e-9);
    if (two_d) {
      EXPECT_NEAR(r.goal_view_direction.z(), 0.0, 1e-12);
    }
    // The pose at the path's end, looking along the view direction, sees frontier cells,
    // the target among them. (It need not face +x: a pose on the frontier column looking
    // along it sees the column's cells too.)
    double yaw = 0.0, pitch = 0.0;
    view_angles(r.goal_view_direction, yaw, pitch);
    PoseScore seen;
    EXPECT_GT(planner.score(g, r.path.back(), yaw, pitch, &seen), 0);
    EXPECT_NE(std::find(seen.seen.begin(), seen.seen.end(), *r.target), seen.seen.end());
    EXPECT_GT(r.planning_ops, 0u);
    EXPECT_GE(r.solve_time_s, 0.0);
    EXPECT_GE(r.plan_time_s, 0.0);
  }
}

TEST(FrontierPlanner, IsDeterministicForASeed) {
  const DenseGrid g = half_known_room(false);
  const Eigen::Vector3d sensor = g.center(CellIndex(2, 5, 2));
  PlannerConfig c;
  c.seed = 11;
  FrontierPlanner a(c), b(c);
  for (int i = 0; i < 3; ++i) {
    const PlanResult ra = a.plan({g, sensor, 0.0, 0.0});
    const PlanResult rb = b.plan({g, sensor, 0.0, 0.0});
    EXPECT_EQ(ra.path, rb.path);
    EXPECT_EQ(ra.goal_view_direction, rb.goal_view_direction);
    EXPECT_EQ(ra.planning_ops, rb.planning_ops);
    EXPECT_EQ(ra.planning_cell_steps, rb.planning_cell_steps);
  }
}

TEST(FrontierPlanner, KeepsItsGoalUnlessAFreshPoseSeesMore) {
  // Planning twice on the same map from the same place: the second choice is the kept goal
  // or a pose that sees strictly more, so its score never drops. Without the kept goal a
  // fresh draw of 5 poses often does worse.
  const DenseGrid g = half_known_room(false);
  const Eigen::Vector3d sensor = g.center(CellIndex(2, 5, 2));
  int drops_without = 0;
  for (const bool keep : {true, false}) {
    for (std::uint64_t seed = 0; seed < 12; ++seed) {
      PlannerConfig c;
      c.seed = seed;
      FrontierPlannerParams p;
      p.candidates = 5;
      p.keep_goal = keep;
      FrontierPlanner planner(c, p);
      int previous = -1;
      for (int i = 0; i < 3; ++i) {
        const PlanResult r = planner.plan({g, sensor, 0.0, 0.0});
        ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
        if (r.message.find("nearest") != std::string::npos) break;  // a fallback
        double yaw = 0.0, pitch = 0.0;
        view_angles(r.goal_view_direction, yaw, pitch);
        const int s = planner.score(g, r.path.back(), yaw, pitch);
        if (keep) {
          EXPECT_GE(s, previous) << "seed " << seed << " plan " << i;
        } else if (s < previous) {
          ++drops_without;
        }
        previous = s;
      }
    }
  }
  EXPECT_GT(drops_without, 0);  // the property above is not a given
}

TEST(FrontierPlanner, PlanningOpsAreRaysCastWithCellVisitsAndExpansionsBeside) {
  // A known 6 x 6 square in a ring of unknown cells: every ray of every pose ends on the
  // ring, so each pose sees a frontier and no fallback happens. With N = 1 the ops are that
  // pose's rays (Table I: N * W * H), its ray-cell visits as score() reports them are the
  // cell steps, and the A* expansions are kept apart.
  for (const bool two_d : {true, false}) {
    SCOPED_TRACE(two_d ? "2D" : "3D");
    const int nz = two_d ? 1 : 8;
    DenseGrid g({8, 8, nz}, Eigen::Vector3d::Zero(), 0.2, CellState::kUnknown);
    for (int z = two_d ? 0 : 1; z < (two_d ? 1 : nz - 1); ++z)
      for (int y = 1; y < 7; ++y)
        for (int x = 1; x < 7; ++x) g.set(CellIndex(x, y, z), CellState::kFree);
    PlannerConfig c;
    c.seed = 5;
    FrontierPlannerParams p;
    p.candidates = 1;
    FrontierPlanner planner(c, p);
    const CellIndex start(2, 3, two_d ? 0 : 3);  // not a frontier cell
    const PlanResult r = planner.plan({g, g.center(start), 0.0, 0.0});
    ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
    ASSERT_EQ(r.message.find("nearest"), std::string::npos) << r.message;
    double yaw = 0.0, pitch = 0.0;
    view_angles(r.goal_view_direction, yaw, pitch);
    PoseScore stats;
    EXPECT_GT(planner.score(g, r.path.back(), yaw, pitch, &stats), 0);
    EXPECT_EQ(stats.rays, static_cast<std::uint64_t>(two_d ? p.rays_w : p.rays_w * p.rays_h));
    const plan::AStarResult route = plan::astar(g, start, *sensor_cell(g, r.path.back()));
    EXPECT_EQ(r.planning_ops, stats.rays);
    EXPECT_EQ(r.planning_cell_steps, stats.cells_visited);
    EXPECT_GT(r.planning_cell_steps, r.planning_ops);  // a ray visits a cell or more
    EXPECT_EQ(r.search_expansions, route.expansions);
    // N poses: N * W * H rays.
    p.candidates = 7;
    FrontierPlanner seven(c, p);
    const PlanResult r7 = seven.plan({g, g.center(start), 0.0, 0.0});
    ASSERT_EQ(r7.status, PlanStatus::kPath) << r7.message;
    EXPECT_EQ(r7.planning_ops, 7 * stats.rays);
  }
}

TEST(FrontierPlanner, FallsBackToTheNearestFrontierWhenNoPoseSeesOne) {
  // Rays of 1 cm see only the pose's own cell, and the one frontier cell is one of 199
  // free ones: no candidate is likely to stand on it, yet the planner must go there.
  DenseGrid g({200, 1, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  g.set(CellIndex(199, 0, 0), CellState::kUnknown);
  PlannerConfig c;
  c.max_range_m = 0.01;
  FrontierPlannerParams p;
  p.candidates = 3;
  FrontierPlanner planner(c, p);
  const PlanResult r = planner.plan({g, g.center({0, 0, 0}), 0.0, 0.0});
  ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
  EXPECT_NE(r.message.find("nearest frontier"), std::string::npos) << r.message;
  EXPECT_EQ(*r.target, CellIndex(198, 0, 0));
  EXPECT_TRUE(r.path.back().isApprox(g.center({198, 0, 0})));
  EXPECT_TRUE(r.goal_view_direction.isApprox(Eigen::Vector3d::UnitX()));
  // The three poses' rays (a 2D grid: one row of rays_w) are the planning ops, the
  // wavefront's expansions kept beside them.
  ASSERT_TRUE(g.is_2d());
  EXPECT_EQ(r.planning_ops, 3u * static_cast<std::uint64_t>(p.rays_w));
  EXPECT_GT(r.search_expansions, 198u);
}

TEST(FrontierPlanner, NoFrontierSensorFrontierAndOutside) {
  FrontierPlanner planner(PlannerConfig{});
  // All known: nothing to do.
  DenseGrid closed({8, 8, 4}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  EXPECT_EQ(planner.plan({closed, closed.center({1, 1, 1}), 0, 0}).status, PlanStatus::kNoFrontier);
  // A frontier behind a sealed wall is not reachable: also done.
  DenseGrid sealed = closed;
  for (int y = 0; y < 8; ++y)
    for (int z = 0; z < 4; ++z) sealed.set(CellIndex(4, y, z), CellState::kOccupied);
  sealed.set(CellIndex(7, 7, 3), CellState::kUnknown);
  EXPECT_EQ(planner.plan({sealed, sealed.center({1, 1, 1}), 0, 0}).status, PlanStatus::kNoFrontier);
  // Standing on a frontier: a one-point path looking into the unknown neighbour.
  DenseGrid own = closed;
  own.set(CellIndex(1, 1, 2), CellState::kUnknown);
  const Eigen::Vector3d p = own.center({1, 1, 1});
  const PlanResult r = planner.plan({own, p, 0, 0});
  ASSERT_EQ(r.status, PlanStatus::kPath);
  EXPECT_EQ(r.path, std::vector<Eigen::Vector3d>{p});
  EXPECT_TRUE(r.goal_view_direction.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(*r.target, CellIndex(1, 1, 1));
  // Outside the grid: unreachable, not a crash; a NaN is a caller's error.
  EXPECT_EQ(planner.plan({own, {-5.0, 0.1, 0.1}, 0, 0}).status, PlanStatus::kUnreachable);
  EXPECT_THROW(planner.plan({own, {std::nan(""), 0.1, 0.1}, 0, 0}), InvalidArgument);
}

TEST(FrontierPlanner, RejectsBadParams) {
  FrontierPlannerParams p;
  p.candidates = 0;
  EXPECT_THROW(FrontierPlanner(PlannerConfig{}, p), InvalidArgument);
  p = {};
  p.rays_h = 0;
  EXPECT_THROW(FrontierPlanner(PlannerConfig{}, p), InvalidArgument);
  p = {};
  p.min_pitch_deg = 10.0;
  p.max_pitch_deg = -10.0;
  EXPECT_THROW(FrontierPlanner(PlannerConfig{}, p), InvalidArgument);
  PlannerConfig c;
  c.max_range_m = 0.0;
  EXPECT_THROW(FrontierPlanner{c}, InvalidArgument);
}

TEST(FrontierPlanner, PathsStayInFreeSpaceOnRandomWorlds) {
  for (int seed = 0; seed < 16; ++seed) {
    const bool two_d = seed % 2 == 0;
    const testworlds::RandomWorld w = testworlds::random_partial_world(seed, two_d);
    PlannerConfig c;
    c.seed = static_cast<std::uint64_t>(seed);
    FrontierPlanner planner(c);
    const PlanResult r = planner.plan({w.grid, w.sensor, 0.0, 0.0});
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + r.message);
    ASSERT_NE(r.status, PlanStatus::kUnreachable);
    if (r.status == PlanStatus::kNoFrontier) continue;
    EXPECT_EQ(r.path.front(), w.sensor);
    std::string why;
    EXPECT_TRUE(path_is_free(w.grid, r.path, &why)) << why;
    ASSERT_TRUE(r.target.has_value());
    EXPECT_TRUE(map::is_frontier(w.grid, *r.target));
  }
}

TEST(FrontierPlanner, ExploresSmallWorldsToCompletion) {
  for (const bool two_d : {true, false}) {
    SCOPED_TRACE(two_d ? "2D" : "3D");
    PlannerConfig c;
    c.seed = 1;
    FrontierPlanner planner(c);
    const testworlds::ExploreOutcome out = testworlds::explore(planner, c, two_d, 80);
    EXPECT_TRUE(out.complete) << out.steps << " plans";
    EXPECT_EQ(out.unknown_reachable_cells, 0u);
  }
}

TEST(FrontierPlanner, CompletesASmallRoomWithTheExplorer) {
  for (const bool two_d : {false, true}) {
    SCOPED_TRACE(two_d ? "2D" : "3D");
    FrontierPlanner planner(testworlds::small_room_config(0));
    const ExplorationResult r = testworlds::explore_small_room(planner, two_d);
    EXPECT_EQ(r.termination, Termination::kComplete) << r.message;
    if (!two_d) {
      EXPECT_GE(r.explored_surface_fraction, 0.99);
    }
    EXPECT_GT(r.scans, 3);
    EXPECT_GT(r.planning_ops, 0u);
    for (const PathPose& p : r.path) {
      EXPECT_EQ(r.map.state_at(p.position), CellState::kFree) << p.position.transpose();
    }
  }
}

}  // namespace
}  // namespace harmex::plan
