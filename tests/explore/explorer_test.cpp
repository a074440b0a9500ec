#include "harmex/explore/explorer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "harmex/core/error.hpp"
#include "harmex/explore/planning_grid.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/make_planner.hpp"
#include "harmex/plan/path_utils.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sources/sim_depth_source.hpp"

namespace harmex::explore {

using plan::make_planner;
using plan::Planner;
using plan::PlannerConfig;
using plan::PlanRequest;
using plan::PlanResult;
using plan::PlanStatus;
using sources::SimDepthSource;

using plan::begin_plan;
using plan::into_unknown;
using plan::PlanningStart;
using plan::segment_is_free;
namespace {

Eigen::AlignedBox3d box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return {Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)};
}

// A closed room of 4 x 3 x 2 m (0.2 m cells) with a partition wall and a doorway.
sim::WorldSpec small_world() {
  sim::WorldSpec w;
  w.name = "small";
  w.resolution_m = 0.2;
  w.bounds = box(0, 0, 0, 4.4, 3.4, 2.4);
  const double t = 0.2;
  w.solids = {
      sim::BoxSolid{box(0, 0, 0, 4.4, 3.4, t)},     sim::BoxSolid{box(0, 0, 2.2, 4.4, 3.4, 2.4)},
      sim::BoxSolid{box(0, 0, 0, t, 3.4, 2.4)},     sim::BoxSolid{box(4.2, 0, 0, 4.4, 3.4, 2.4)},
      sim::BoxSolid{box(0, 0, 0, 4.4, t, 2.4)},     sim::BoxSolid{box(0, 3.2, 0, 4.4, 3.4, 2.4)},
      sim::BoxSolid{box(2.0, 0, 0, 2.2, 1.8, 2.4)}, sim::BoxSolid{box(2.0, 2.6, 0, 2.2, 3.4, 2.4)}};
  w.start.position = {1.0, 1.0, 1.1};
  w.camera.max_range_m = 4.0;
  return w;
}

struct Rig {
  explicit Rig(const sim::WorldSpec& spec, std::uint64_t seed = 1)
      : world(sim::World::build(spec)),
        truth(world),
        camera(world, spec.camera, seed),
        source(camera) {
    params.map.resolution_m = spec.resolution_m;
    params.bounds = spec.bounds;
    params.scan_spacing_m = spec.scan_spacing_m;
    params.mode_2d = spec.mode_2d;
    params.max_scans = 300;
  }
  CoverageProbe probe() const {
    return [this](const map::OccupancyMap& m) {
      const sim::Coverage c = truth.coverage(m);
      return CoverageSample{c.surface_fraction, c.volume_fraction};
    };
  }
  sim::World world;
  sim::GroundTruth truth;
  sim::DepthCamera camera;
  SimDepthSource source;
  ExplorerParams params;
};

PlannerConfig config_for(const sim::WorldSpec& spec) {
  PlannerConfig pc;
  pc.intrinsics = spec.camera.intrinsics();
  pc.max_range_m = spec.camera.max_range_m;
  return pc;
}

// Every pose of the travelled path lies in a cell the final map holds free.
void expect_path_in_free_space(const ExplorationResult& r) {
  for (const auto& p : r.path) {
    EXPECT_EQ(r.map.state_at(p.position), map::CellState::kFree) << p.position.transpose();
  }
}

TEST(Explorer, HarmonicCompletesASmallWorld) {
  const sim::WorldSpec spec = small_world();
  Rig rig(spec);
  auto planner = make_planner("harmonic", config_for(spec));
  Explorer explorer(rig.params, rig.source, *planner, rig.probe());
  const ExplorationResult r = explorer.run(spec.start.position, 0.0, 0.0);
  EXPECT_EQ(r.termination, Termination::kComplete) << r.message;
  EXPECT_GE(r.explored_surface_fraction, 0.99);
  EXPECT_GE(r.explored_volume_fraction, 0.95);
  // On a converged field the streamline never needs its guard.
  EXPECT_EQ(r.fallbacks, 0);
  EXPECT_GT(r.scans, 3);
  EXPECT_GT(r.path_length_m, 1.0);
  EXPECT_EQ(static_cast<int>(r.trace.size()), r.scans);
  expect_path_in_free_space(r);
  // The final map has no reachable frontier left.
  const map::DenseGrid grid = planning_grid(r.map, rig.params, r.path.back().position, {});
  EXPECT_EQ(r.frontier_cells_left, map::frontier_cells(grid).size());
}

TEST(Explorer, SameSeedSameResult) {
  const sim::WorldSpec spec = small_world();
  ExplorationResult a, b;
  for (ExplorationResult* out : {&a, &b}) {
    Rig rig(spec, 7);
    auto planner = make_planner("harmonic", config_for(spec));
    Explorer explorer(rig.params, rig.source, *planner, rig.probe());
    *out = explorer.run(spec.start.position, 0.0, 0.0);
  }
  EXPECT_EQ(a.scans, b.scans);
  EXPECT_DOUBLE_EQ(a.path_length_m, b.path_length_m);
  EXPECT_EQ(a.integration_ops, b.integration_ops);
  EXPECT_EQ(a.planning_ops, b.planning_ops);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_EQ(a.path[i].position, b.path[i].position);
  }
}

TEST(Explorer, TwoDimensionalModeStaysInThePlane) {
  sim::WorldSpec spec = small_world();
  spec.mode_2d = true;
  Rig rig(spec);
  auto planner = make_planner("harmonic", config_for(spec));
  Explorer explorer(rig.params, rig.source, *planner, rig.probe());
  const ExplorationResult r = explorer.run(spec.start.position, 0.0, 0.0);
  EXPECT_EQ(r.termination, Termination::kComplete) << r.message;
  for (const auto& p : r.path) {
    EXPECT_DOUBLE_EQ(p.position.z(), spec.start.position.z());
    EXPECT_DOUBLE_EQ(p.pitch_deg, 0.0);
  }
  EXPECT_GE(r.explored_surface_fraction, 0.99);
}

// A depth source blind to one wall (a textureless surface for stereo): its pixels come back
// invalid, so the space before that wall can never be cleared.
class BlindWallSource : public DepthSource {
 public:
  BlindWallSource(DepthSource& inner, double blind_x) : inner_(inner), blind_x_(blind_x) {}
  PinholeIntrinsics intrinsics() const override { return inner_.intrinsics(); }
  double max_range_m() const override { return inner_.max_range_m(); }
  Scan capture(const Eigen::Isometry3d& T) override {
    Scan scan = inner_.capture(T);
    DepthImage& d = scan.depth;
    const PinholeIntrinsics k = intrinsics();
    for (int v = 0; v < d.height; ++v)
      for (int u = 0; u < d.width; ++u) {
        const float z = d.at(u, v);
        if (!DepthImage::is_valid(z)) continue;
        const Eigen::Vector3d p = T * (k.ray(u, v) * static_cast<double>(z));
        if (p.x() > blind_x_) d.at(u, v) = std::nanf("");
      }
    return scan;
  }

 private:
  DepthSource& inner_;
  double blind_x_;
};

TEST(Explorer, FrontierNoPoseCanClearEndsUnreachable) {
  sim::WorldSpec spec = small_world();
  Rig rig(spec);
  BlindWallSource blind(rig.source, 4.0);  // the far wall x in [4.2, 4.4) returns nothing
  auto planner = make_planner("harmonic", config_for(spec));
  Explorer explorer(rig.params, blind, *planner, rig.probe());
  const ExplorationResult r = explorer.run(spec.start.position, 0.0, 0.0);
  EXPECT_EQ(r.termination, Termination::kUnreachableFrontiers) << r.message;
  EXPECT_GT(r.unreachable_frontier_cells, 0u);
  EXPECT_LT(r.scans, rig.params.max_scans);
  // What was given up and never seen after is the unknown by the blind wall (the frontier
  // cells stand in front of it, at x < 4.0); cells given up elsewhere were seen later.
  std::size_t still_unknown = 0;
  for (const auto& c : r.given_up_cells) {
    if (r.map.state_at(c) != map::CellState::kUnknown) continue;
    ++still_unknown;
    EXPECT_GT(c.x(), 3.8) << c.transpose();
  }
  EXPECT_GT(still_unknown, 0u);
}

TEST(Explorer, EnclosedStartIsCompleteAfterOneScan) {
  sim::WorldSpec spec = small_world();
  // A one-cell cavity: solid all around the start cell [1.0, 1.2)^2 x [1.0, 1.2).
  spec.solids.push_back(sim::BoxSolid{box(0.8, 0.8, 0.8, 1.4, 1.4, 1.0)});
  spec.solids.push_back(sim::BoxSolid{box(0.8, 0.8, 1.2, 1.4, 1.4, 1.4)});
  spec.solids.push_back(sim::BoxSolid{box(0.8, 0.8, 1.0, 1.0, 1.4, 1.2)});
  spec.solids.push_back(sim::BoxSolid{box(1.2, 0.8, 1.0, 1.4, 1.4, 1.2)});
  spec.solids.push_back(sim::BoxSolid{box(1.0, 0.8, 1.0, 1.2, 1.0, 1.2)});
  spec.solids.push_back(sim::BoxSolid{box(1.0, 1.2, 1.0, 1.2, 1.4, 1.2)});
  spec.start.position = {1.1, 1.1, 1.1};
  Rig rig(spec);
  auto planner = make_planner("harmonic", config_for(spec));
  Explorer explorer(rig.params, rig.source, *planner, rig.probe());
  const ExplorationResult r = explorer.run(spec.start.position, 0.0, 0.0);
  EXPECT_EQ(r.termination, Termination::kComplete) << r.message;
  EXPECT_EQ(r.scans, 1);
  EXPECT_DOUBLE_EQ(r.path_length_m, 0.0);
}

// A source whose pose estimate is the true pose shifted by a fixed offset (a biased
// tracker), and which records the poses it is handed between scans.
class OffsetPoseSource : public DepthSource {
 public:
  OffsetPoseSource(DepthSource& inner, Eigen::Vector3d offset) : inner_(inner), offset_(offset) {}
  PinholeIntrinsics intrinsics() const override { return inner_.intrinsics(); }
  double max_range_m() const override { return inner_.max_range_m(); }
  Scan capture(const Eigen::Isometry3d& T) override {
    Scan scan = inner_.capture(T);
    scan.T_world_camera.pretranslate(offset_);
    seen.push_back(T);
    scans.push_back(seen.size() - 1);
    return scan;
  }
  void pass_through(const Eigen::Isometry3d& T) override { seen.push_back(T); }
  double pass_spacing_m() const override { return 0.1; }
  double pass_spacing_deg() const override { return 5.0; }

  std::vector<Eigen::Isometry3d> seen;  // every pose handed over, in order
  std::vector<std::size_t> scans;       // which of them were captures

 private:
  DepthSource& inner_;
  Eigen::Vector3d offset_;
};

double turn_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

TEST(Explorer, IntegratesAtTheEstimatedPoseAndHandsOverTheMotionInSmallSteps) {
  const sim::WorldSpec spec = small_world();
  Rig rig(spec);
  rig.params.max_scans = 12;
  const Eigen::Vector3d offset(0.04, -0.03, 0.0);  // 5 cm of error at every scan
  OffsetPoseSource biased(rig.source, offset);
  auto planner = make_planner("harmonic", config_for(spec));
  Explorer explorer(rig.params, biased, *planner, rig.probe());
  const ExplorationResult r = explorer.run(spec.start.position, 0.0, 0.0);
  ASSERT_GE(r.scans, 2);
  EXPECT_NEAR(r.ate_m, offset.norm(), 1e-9);
  EXPECT_NEAR(r.drift_percent, 100.0 * offset.norm() / r.path_length_m, 1e-6);
  EXPECT_EQ(r.pose_failures, 0);
  // The loop believed the camera was at the estimate; the true camera is where it moved.
  for (const auto& p : r.path) {
    if (!p.scan) continue;
    EXPECT_NEAR((p.estimated_position - p.position - offset).norm(), 0.0, 1e-9);
  }
  // Every capture was at a true scan pose of the path, and between scans the source saw the
  // motion in steps of at most its spacing (the first capture is the start).
  ASSERT_EQ(static_cast<int>(biased.scans.size()), r.scans);
  ASSERT_GT(biased.seen.size(), biased.scans.size());
  for (std::size_t i = 1; i < biased.seen.size(); ++i) {
    const Eigen::Isometry3d& a = biased.seen[i - 1];
    const Eigen::Isometry3d& b = biased.seen[i];
    EXPECT_LE((b.translation() - a.translation()).norm(), 0.1 + 1e-9) << i;
    EXPECT_LE(turn_deg(a, b), 5.0 * std::sqrt(2.0) + 1e-6) << i;
  }
  std::size_t k = 0;
  for (const auto& p : r.path) {
    if (!p.scan) continue;
    ASSERT_LT(k, biased.scans.size());
    EXPECT_NEAR((biased.seen[biased.scans[k]].translation() - p.position).norm(), 0.0, 1e-12);
    ++k;
  }
}

// A source that, at its second scan only, believes the camera is inside the partition wall
// in front of the start (a pose jump of a tracker) and so integrates nothing there.
class JumpIntoWallSource : public DepthSource {
 public:
  explicit JumpIntoWallSource(DepthSource& inner) : inner_(inner) {}
  PinholeIntrinsics intrinsics() const override { return inner_.intrinsics(); }
  double max_range_m() const override { return inner_.max_range_m(); }
  Scan capture(const Eigen::Isometry3d& T) override {
    Scan scan = inner_.capture(T);
    if (++captures_ == 2) {
      scan.T_world_camera.translation() = Eigen::Vector3d(2.1, 1.0, 1.1);  // x 2.0-2.2: wall
      scan.depth = DepthImage(scan.depth.width, scan.depth.height);        // all invalid
    }
    return scan;
  }

 private:
  DepthSource& inner_;
  int captures_ = 0;
};

TEST(Explorer, AnEstimateInsideAWallPlansFromTheNearestFreeCell) {
  const sim::WorldSpec spec = small_world();
  {
    // Without relocation the second plan has no free cell to start from.
    Rig rig(spec);
    rig.params.relocate_radius_m = 0.0;
    JumpIntoWallSource jumpy(rig.source);
    auto planner = make_planner("harmonic", config_for(spec));
    const ExplorationResult r =
        Explorer(rig.params, jumpy, *planner, rig.probe()).run(spec.start.position, 0.0, 0.0);
    EXPECT_EQ(r.termination, Termination::kUnreachableFrontiers);
    EXPECT_EQ(r.scans, 2);
    EXPECT_EQ(r.relocations, 0);
  }
  Rig rig(spec);
  JumpIntoWallSource jumpy(rig.source);
  auto planner = make_planner("harmonic", config_for(spec));
  const ExplorationResult r =
      Explorer(rig.params, jumpy, *planner, rig.probe()).run(spec.start.position, 0.0, 0.0);
  EXPECT_EQ(r.termination, Termination::kComplete) << r.message;
  EXPECT_EQ(r.relocations, 1);
  EXPECT_GE(r.explored_surface_fraction, 0.99);
  // The second scan's believed position is the wall point; the move from it starts there.
  ASSERT_GE(r.path.size(), 3u);
  int scan_index = 0;
  for (const auto& p : r.path) {
    if (p.scan && ++scan_index == 2) {
      EXPECT_NEAR((p.estimated_position - Eigen::Vector3d(2.1, 1.0, 1.1)).norm(), 0.0, 1e-12);
    }
  }
}

// Plans a straight path to a frontier cell 1-4 m away that the sensor sees along known
// free cells, and whose unknown side lies off that line (so that looking at it and looking
// along the path differ); a stay where there is none.
class StraightToFrontierPlanner : public Planner {
 public:
  std::string name() const override { return "straight"; }
  PlanResult plan(const PlanRequest& request) override {
    PlanningStart ps = begin_plan(request, name());
    // Plans on even where the sensor stands on a frontier (the start does).
    if (ps.done && ps.done->status != PlanStatus::kPath) return *ps.done;
    const map::DenseGrid& g = request.grid;
    const Eigen::Vector3d from = request.sensor_position;
    PlanResult r;
    r.status = PlanStatus::kPath;
    r.path = {from};
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (!ps.free_space.reachable_frontier(i)) continue;
      const map::CellIndex c = g.unlinear(i);
      const Eigen::Vector3d to = g.center(c);
      const Eigen::Vector3d aim = to + g.cell_m() * into_unknown(g, c);
      const double d = (to - from).norm();
      if (d < 1.0 || d > 4.0 || !segment_is_free(g, from, to, g.cell_of(from))) continue;
      if ((to - from).normalized().dot((aim - from).normalized()) > std::cos(0.1)) continue;
      r.path = {from, to};
      r.target = c;
      r.ends_in_target = true;
      r.goal_view_direction = into_unknown(g, c);
      aims.push_back(aim);
      return r;
    }
    return r;
  }
  std::vector<Eigen::Vector3d> aims;  // of every course planned
};

TEST(Explorer, OnTheWayTheCameraLooksAtTheTargetOnceInSight) {
  const sim::WorldSpec spec = small_world();
  for (const bool look : {true, false}) {
    Rig rig(spec);
    rig.params.max_scans = 2;
    rig.params.look_at_target = look;
    StraightToFrontierPlanner planner;
    const ExplorationResult r =
        Explorer(rig.params, rig.source, planner, rig.probe()).run(spec.start.position, 90, 0);
    // The first plan (after scan 1, looking along +y down the 3 m room) is a straight
    // course; scan 2 is 0.5 m along it.
    ASSERT_GE(planner.aims.size(), 1u);  // the loop also plans after the last scan
    ASSERT_EQ(r.scans, 2);
    const PathPose& at = r.path.back();
    ASSERT_TRUE(at.scan);
    EXPECT_NEAR((at.position - spec.start.position).norm(), spec.scan_spacing_m, 1e-9);
    const Eigen::Vector3d forward =
        camera_pose(at.position, at.yaw_deg, at.pitch_deg).linear().col(2);
    const Eigen::Vector3d to_aim = (planner.aims[0] - at.position).normalized();
    const Eigen::Vector3d along_path = (at.position - spec.start.position).normalized();
    const double tenth_deg = std::cos(0.1 * M_PI / 180.0);
    EXPECT_GT(forward.dot(look ? to_aim : along_path), tenth_deg) << look;
    EXPECT_LT(forward.dot(look ? along_path : to_aim), tenth_deg) << look;
  }
}

TEST(Explorer, CompletesASmallWorldAtAnyViewStandoff) {
  // 0 goes into the target cell (the paper's end pose); the default looks at it from 1.5 m;
  // in between a cell that stays a frontier is looked at from ever closer.
  const sim::WorldSpec spec = small_world();
  for (const char* name : {"harmonic", "nearest-frontier"}) {
    for (const double standoff : {0.0, 0.75, 1.5}) {
      Rig rig(spec);
      rig.params.view_standoff_m = standoff;
      auto planner = make_planner(name, config_for(spec));
      const ExplorationResult r =
          Explorer(rig.params, rig.source, *planner, rig.probe()).run(spec.start.position, 0, 0);
      EXPECT_EQ(r.termination, Termination::kComplete) << name << " " << standoff << r.message;
      EXPECT_GE(r.explored_surface_fraction, 0.99) << name << " " << standoff;
      expect_path_in_free_space(r);
    }
  }
}

TEST(Explorer, BadParametersAreErrors) {
  const sim::WorldSpec spec = small_world();
  Rig rig(spec);
  auto planner = make_planner("harmonic", config_for(spec));
  ExplorerParams bad = rig.params;
  bad.scan_spacing_m = 0.0;
  EXPECT_THROW(Explorer(bad, rig.source, *planner), InvalidArgument);
  bad = rig.params;
  bad.relocate_radius_m = -1.0;
  EXPECT_THROW(Explorer(bad, rig.source, *planner), InvalidArgument);
  bad = rig.params;
  bad.view_standoff_m = -0.5;
  EXPECT_THROW(Explorer(bad, rig.source, *planner), InvalidArgument);
  bad = rig.params;
  bad.max_scans = 0;
  EXPECT_THROW(Explorer(bad, rig.source, *planner), InvalidArgument);
  Explorer ok(rig.params, rig.source, *planner);
  EXPECT_THROW(ok.run({100, 0, 0}, 0, 0), InvalidArgument);
  EXPECT_THROW(ok.run({1, 1, std::nan("")}, 0, 0), InvalidArgument);
  EXPECT_THROW(make_planner("no-such-planner", config_for(spec)), InvalidArgument);
}

}  // namespace
}  // namespace harmex::explore
