// The loop's per-scan records (ExplorerParams::record_scans): replayed, they give the map's
// occupied cells and the planning grid's frontier after every scan; recording changes no
// result of the run.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <tuple>

#include "explore/scan_recorder.hpp"
#include "harmex/explore/explorer.hpp"
#include "harmex/explore/planning_grid.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/make_planner.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sources/sim_depth_source.hpp"

namespace harmex::explore {
namespace {

using Key = std::tuple<int, int, int>;

Eigen::AlignedBox3d box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return {Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)};
}

// A closed room of 4 x 3 x 2 m (0.2 m cells) with a partition wall and a doorway, and a
// pillar, so that later scans see cells the first ones could not.
sim::WorldSpec room() {
  sim::WorldSpec w;
  w.name = "room";
  w.resolution_m = 0.2;
  w.bounds = box(0, 0, 0, 4.4, 3.4, 2.4);
  const double t = 0.2;
  w.solids = {
      sim::BoxSolid{box(0, 0, 0, 4.4, 3.4, t)},      sim::BoxSolid{box(0, 0, 2.2, 4.4, 3.4, 2.4)},
      sim::BoxSolid{box(0, 0, 0, t, 3.4, 2.4)},      sim::BoxSolid{box(4.2, 0, 0, 4.4, 3.4, 2.4)},
      sim::BoxSolid{box(0, 0, 0, 4.4, t, 2.4)},      sim::BoxSolid{box(0, 3.2, 0, 4.4, 3.4, 2.4)},
      sim::BoxSolid{box(2.0, 0, 0, 2.2, 1.8, 2.4)},  sim::BoxSolid{box(2.0, 2.6, 0, 2.2, 3.4, 2.4)},
      sim::BoxSolid{box(1.2, 2.2, 0, 1.6, 2.6, 2.4)}};
  w.start.position = {1.0, 1.0, 1.1};
  w.camera.max_range_m = 4.0;
  return w;
}

struct Rig {
  explicit Rig(const sim::WorldSpec& spec)
      : world(sim::World::build(spec)),
        truth(world),
        camera(world, spec.camera, 1),
        source(camera) {
    params.map.resolution_m = spec.resolution_m;
    params.bounds = spec.bounds;
    params.scan_spacing_m = spec.scan_spacing_m;
    params.mode_2d = spec.mode_2d;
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
  sources::SimDepthSource source;
  ExplorerParams params;
};

plan::PlannerConfig config_for(const sim::WorldSpec& spec) {
  plan::PlannerConfig pc;
  pc.intrinsics = spec.camera.intrinsics();
  pc.max_range_m = spec.camera.max_range_m;
  return pc;
}

Key key_of_point(const Eigen::Vector3d& p, double res) {
  return {static_cast<int>(std::floor(p.x() / res)), static_cast<int>(std::floor(p.y() / res)),
          static_cast<int>(std::floor(p.z() / res))};
}

// The map's occupied cells whose centres lie in the bounds.
std::set<Key> occupied_in(const map::OccupancyMap& m, const Eigen::AlignedBox3d& bounds) {
  std::set<Key> out;
  for (const Eigen::Vector3d& c : m.occupied_centers()) {
    if (bounds.contains(c)) out.insert(key_of_point(c, m.resolution_m()));
  }
  return out;
}

// Applies the records one by one, checking each is a true change of the state before it.
struct Replay {
  std::set<Key> occupied, frontier;
  std::size_t applied = 0;

  static Key key(const LatticeKey& k) { return {k.x(), k.y(), k.z()}; }
  static void change(std::set<Key>& set, const std::vector<LatticeKey>& add,
                     const std::vector<LatticeKey>& remove, const char* what) {
    for (const LatticeKey& k : remove) EXPECT_EQ(set.erase(key(k)), 1u) << what << " removed";
    for (const LatticeKey& k : add) EXPECT_TRUE(set.insert(key(k)).second) << what << " added";
  }
  static void expect_ordered(const std::vector<LatticeKey>& cells) {
    for (std::size_t i = 1; i < cells.size(); ++i) {
      const auto a = std::make_tuple(cells[i - 1].z(), cells[i - 1].y(), cells[i - 1].x());
      const auto b = std::make_tuple(cells[i].z(), cells[i].y(), cells[i].x());
      EXPECT_LT(a, b);
    }
  }
  void apply(const ScanRecord& r) {
    for (const auto* l :
         {&r.occupied_added, &r.occupied_removed, &r.frontier_added, &r.frontier_removed}) {
      expect_ordered(*l);
    }
    change(occupied, r.occupied_added, r.occupied_removed, "occupied");
    change(frontier, r.frontier_added, r.frontier_removed, "frontier");
    ++applied;
  }
};

// After every scan (the progress callback), the replayed records are the map and the grid.
void expect_replay_matches(const sim::WorldSpec& spec, const std::string& planner_name,
                           int max_scans) {
  Rig rig(spec);
  rig.params.max_scans = max_scans;
  auto planner = plan::make_planner(planner_name, config_for(spec));
  Explorer explorer(rig.params, rig.source, *planner, rig.probe());
  Replay replay;
  int checked = 0;
  const auto check = [&](const ExplorationResult& r) {
    ASSERT_EQ(r.recording.scans.size(), static_cast<std::size_t>(r.scans));
    while (replay.applied < r.recording.scans.size())
      replay.apply(r.recording.scans[replay.applied]);
    const ScanRecord& last = r.recording.scans.back();
    EXPECT_EQ(last.scan, r.scans);
    ASSERT_LT(last.path_index, r.path.size());
    EXPECT_TRUE(r.path[last.path_index].scan);
    EXPECT_EQ(r.path[last.path_index].position, r.path.back().position);
    EXPECT_EQ(replay.occupied, occupied_in(r.map, spec.bounds)) << "scan " << r.scans;
    EXPECT_EQ(replay.frontier.size(), r.frontier_cells_left) << "scan " << r.scans;
    if (r.unreachable_frontier_cells == 0) {  // nothing walled off: the grid is rebuilt as is
      const map::DenseGrid grid = planning_grid(r.map, rig.params, r.path.back().position, {});
      std::set<Key> cells;
      for (const map::CellIndex& c : map::frontier_cells(grid)) {
        cells.insert(key_of_point(grid.center(c), spec.resolution_m));
      }
      EXPECT_EQ(replay.frontier, cells) << "scan " << r.scans;
    }
    ++checked;
  };
  const ExplorationResult r = explorer.run(spec.start.position, 0.0, 0.0, check);
  EXPECT_EQ(checked, r.scans);
  EXPECT_GT(r.scans, 5);
  const ScanRecording& rec = r.recording;
  EXPECT_DOUBLE_EQ(rec.resolution_m, spec.resolution_m);
  EXPECT_EQ(rec.lattice_min, LatticeKey(0, 0, 0));
  EXPECT_EQ(rec.lattice_dims, Eigen::Vector3i(22, 17, 12));  // 4.4 x 3.4 x 2.4 m
  EXPECT_NEAR(rec.hfov_deg, spec.camera.hfov_deg, 1e-9);
  EXPECT_GT(rec.vfov_deg, 0.0);
  EXPECT_DOUBLE_EQ(rec.max_range_m, spec.camera.max_range_m);
}

TEST(ScanRecording, ReplayedGivesTheMapAndTheFrontierAfterEveryScan) {
  expect_replay_matches(room(), "harmonic", 40);
  sim::WorldSpec flat = room();
  flat.mode_2d = true;
  expect_replay_matches(flat, "nearest-frontier", 25);
}

TEST(ScanRecording, OnOrOffTheRunIsTheSame) {
  const sim::WorldSpec spec = room();
  ExplorationResult with, without;
  for (const bool record : {true, false}) {
    Rig rig(spec);
    rig.params.max_scans = 60;
    rig.params.record_scans = record;
    auto planner = plan::make_planner("harmonic", config_for(spec));
    Explorer explorer(rig.params, rig.source, *planner, rig.probe());
    (record ? with : without) = explorer.run(spec.start.position, 0.0, 0.0);
  }
  EXPECT_EQ(with.recording.scans.size(), static_cast<std::size_t>(with.scans));
  EXPECT_TRUE(without.recording.scans.empty());
  EXPECT_EQ(with.termination, without.termination);
  EXPECT_EQ(with.message, without.message);
  EXPECT_EQ(with.scans, without.scans);
  EXPECT_EQ(with.replans, without.replans);
  EXPECT_EQ(with.solves, without.solves);
  EXPECT_EQ(with.path_length_m, without.path_length_m);
  EXPECT_EQ(with.integration_ops, without.integration_ops);
  EXPECT_EQ(with.planning_ops, without.planning_ops);
  EXPECT_EQ(with.explored_surface_fraction, without.explored_surface_fraction);
  EXPECT_EQ(with.explored_volume_fraction, without.explored_volume_fraction);
  EXPECT_EQ(with.frontier_cells_left, without.frontier_cells_left);
  ASSERT_EQ(with.path.size(), without.path.size());
  for (std::size_t i = 0; i < with.path.size(); ++i) {
    EXPECT_EQ(with.path[i].position, without.path[i].position) << i;
    EXPECT_EQ(with.path[i].yaw_deg, without.path[i].yaw_deg) << i;
    EXPECT_EQ(with.path[i].pitch_deg, without.path[i].pitch_deg) << i;
  }
  ASSERT_EQ(with.trace.size(), without.trace.size());
  for (std::size_t i = 0; i < with.trace.size(); ++i) {
    EXPECT_EQ(with.trace[i].frontier_cells, without.trace[i].frontier_cells) << i;
    EXPECT_EQ(with.trace[i].solve_iterations, without.trace[i].solve_iterations) << i;
  }
  EXPECT_EQ(with.map.occupied_centers(), without.map.occupied_centers());
}

// A cell that turns free is reported as no longer occupied; cells outside the bounds are
// left out; the frontier is the change from the last record.
TEST(ScanRecorder, ReportsCellsThatTurnOccupiedAndFreeAndOnlyInsideTheBounds) {
  map::OccupancyMap m(map::MapParams{});  // 0.2 m
  const Eigen::AlignedBox3d bounds = box(0, 0, 0, 2.0, 1.0, 1.0);
  PinholeIntrinsics k;
  ScanRecording rec;
  ScanRecorder recorder(m, bounds, k, 3.0, rec);
  EXPECT_EQ(rec.lattice_dims, Eigen::Vector3i(10, 5, 5));
  EXPECT_NEAR(rec.hfov_deg, 2.0 * std::atan(64.0 / 100.0) * 180.0 / std::numbers::pi, 1e-12);
  const map::DenseGrid grid(Eigen::Vector3i(10, 5, 5), Eigen::Vector3d::Zero(), 0.2,
                            map::CellState::kFree);
  const Eigen::Vector3d origin(0.1, 0.5, 0.5);
  const Eigen::Vector3d hit(1.1, 0.5, 0.5);      // cell (5, 2, 2)
  const Eigen::Vector3d outside(2.5, 0.5, 0.5);  // beyond x = 2 m
  m.integrate_cloud({hit, outside}, origin, 0.0);
  recorder.record(1, 0, m, grid, {map::CellIndex(1, 2, 2), map::CellIndex(0, 2, 2)}, rec);
  ASSERT_EQ(rec.scans.size(), 1u);
  EXPECT_EQ(rec.scans[0].occupied_added, std::vector<LatticeKey>{LatticeKey(5, 2, 2)});
  EXPECT_TRUE(rec.scans[0].occupied_removed.empty());
  EXPECT_EQ(rec.scans[0].frontier_added,
            (std::vector<LatticeKey>{LatticeKey(0, 2, 2), LatticeKey(1, 2, 2)}));
  // Beams through the hit cell to a point beyond it clear it, a few scans later.
  const Eigen::Vector3d beyond(1.9, 0.5, 0.5);
  int scan = 1;
  while (m.state_at(hit) == map::CellState::kOccupied && scan < 20) {
    m.integrate_cloud({beyond}, origin, 0.0);
    recorder.record(++scan, 0, m, grid, {map::CellIndex(1, 2, 2)}, rec);
  }
  ASSERT_EQ(m.state_at(hit), map::CellState::kFree);
  const ScanRecord& last = rec.scans.back();
  EXPECT_EQ(last.occupied_removed, std::vector<LatticeKey>{LatticeKey(5, 2, 2)});
  EXPECT_EQ(rec.scans[1].occupied_added, std::vector<LatticeKey>{LatticeKey(9, 2, 2)});
  EXPECT_EQ(rec.scans[1].frontier_removed, std::vector<LatticeKey>{LatticeKey(0, 2, 2)});
  EXPECT_TRUE(rec.scans[1].frontier_added.empty());
  for (std::size_t i = 2; i < rec.scans.size(); ++i) {
    EXPECT_TRUE(rec.scans[i].occupied_added.empty()) << i;
    EXPECT_TRUE(rec.scans[i].frontier_added.empty() && rec.scans[i].frontier_removed.empty()) << i;
  }
}

}  // namespace
}  // namespace harmex::explore
