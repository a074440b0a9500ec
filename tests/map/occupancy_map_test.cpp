#include "harmex/map/occupancy_map.hpp"

#include <gtest/gtest.h>

#include <octomap/OcTree.h>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include "harmex/core/error.hpp"
#include "harmex/map/dense_grid.hpp"
#include "test_data.hpp"

namespace harmex::map {
namespace {

// A camera at the origin looking along +x at a wall x = 2.05 (inside the cell [2.0, 2.1)).
struct PlaneScene {
  PinholeIntrinsics k = PinholeIntrinsics::from_hfov(32, 24, 40.0);
  Eigen::Isometry3d pose = camera_pose({0.05, 0.05, 0.05}, 0.0, 0.0);
  double wall_x = 2.05;
  DepthImage depth() const {
    DepthImage d(k.width, k.height);
    // The plane x = wall_x is at z-depth wall_x - x0 in the optical frame for every pixel.
    for (float& v : d.depth_m) v = static_cast<float>(wall_x - pose.translation().x());
    return d;
  }
};

TEST(OccupancyMap, DefaultsAreThePapers) {
  const MapParams p;
  EXPECT_NEAR(std::log(p.prob_hit / (1 - p.prob_hit)), 0.85, 0.005);      // l_occ
  EXPECT_NEAR(std::log(p.prob_miss / (1 - p.prob_miss)), -0.405, 0.005);  // l_free
  OccupancyMap map(p);
  EXPECT_NEAR(map.tree().getProbHit(), 0.7, 1e-6);
  EXPECT_NEAR(map.tree().getProbMiss(), 0.4, 1e-6);
  EXPECT_DOUBLE_EQ(map.tree().getOccupancyThres(), 0.5);
}

TEST(OccupancyMap, DepthImageOfPlaneMarksPlaneOccupiedFrontFreeBehindUnknown) {
  MapParams params;
  params.resolution_m = 0.1;
  OccupancyMap map(params);
  PlaneScene scene;
  const IntegrationStats stats = map.integrate_depth(scene.depth(), scene.k, scene.pose, 10.0);
  EXPECT_EQ(stats.skipped, 0u);
  EXPECT_GT(stats.occupied_updates, 0u);
  EXPECT_GT(stats.free_updates, stats.occupied_updates);
  EXPECT_EQ(stats.ops(), 32u * 24u);  // Table I's unit: one per pixel
  EXPECT_EQ(map.integration_ops(), stats.ops());
  // Neighbouring beams share cells: more ray steps than cells updated.
  EXPECT_GT(stats.ray_steps, stats.free_updates + stats.occupied_updates);
  // Along the optical axis: free in front, occupied at the wall, unknown behind.
  for (double x = 0.15; x < 1.95; x += 0.1) {
    EXPECT_EQ(map.state_at({x, 0.05, 0.05}), CellState::kFree) << "x=" << x;
  }
  EXPECT_EQ(map.state_at({2.05, 0.05, 0.05}), CellState::kOccupied);
  EXPECT_EQ(map.state_at({2.05, 0.35, 0.25}), CellState::kOccupied);
  for (double x = 2.15; x < 4.0; x += 0.1) {
    EXPECT_EQ(map.state_at({x, 0.05, 0.05}), CellState::kUnknown) << "x=" << x;
  }
  // Every occupied voxel lies in the wall's cell layer.
  for (const auto& c : map.occupied_centers()) EXPECT_NEAR(c.x(), 2.05, 1e-4);
}

TEST(OccupancyMap, CellStepsCountTheCellsEachTracedRayStepsThrough) {
  MapParams params;
  params.resolution_m = 0.1;
  params.discretize = false;  // every beam traced as it is
  OccupancyMap map(params);
  const Eigen::Vector3d origin(0.05, 0.05, 0.05);
  // Along x, 20 cells on: the origin's cell, 19 free ones, the end cell.
  IntegrationStats s = map.integrate_cloud({{2.05, 0.05, 0.05}}, origin, 10.0);
  EXPECT_EQ(s.ray_steps, 21u);
  EXPECT_EQ(s.free_updates + s.occupied_updates, 21u);
  // A 6-connected traversal to a cell 3 on in x and 2 in y: 1 + 3 + 2 cells.
  s = map.integrate_cloud({{0.35, 0.25, 0.05}}, origin, 10.0);
  EXPECT_EQ(s.ray_steps, 6u);
  // Two identical beams: twice the steps, each cell still updated once.
  s = map.integrate_cloud({{2.05, 0.05, 0.05}, {2.05, 0.05, 0.05}}, origin, 10.0);
  EXPECT_EQ(s.ray_steps, 42u);
  EXPECT_EQ(s.traced_rays, 2u);
  EXPECT_EQ(s.free_updates + s.occupied_updates, 21u);
  // Beyond max range the beam stops there: 1 + 10 cells to x = 1.05.
  s = map.integrate_cloud({{4.05, 0.05, 0.05}}, origin, 1.0);
  EXPECT_EQ(s.ray_steps, 11u);
  EXPECT_EQ(map.integration_totals().ray_steps, 21u + 6u + 42u + 11u);
  EXPECT_EQ(map.integration_totals().traced_rays, 5u);
}

TEST(OccupancyMap, IntegrationOpsAreRaysCastOnePerValidBeam) {
  MapParams params;
  params.resolution_m = 0.1;
  OccupancyMap map(params);
  const Eigen::Vector3d origin(0.05, 0.05, 0.05);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // A hit, a beam beyond max range (it still clears) and an invalid point: two rays cast.
  IntegrationStats s =
      map.integrate_cloud({{0.85, 0.05, 0.05}, {9.0, 0.05, 0.05}, {nan, 0, 0}}, origin, 2.0);
  EXPECT_EQ(s.rays, 3u);
  EXPECT_EQ(s.skipped, 1u);
  EXPECT_EQ(s.rays_cast(), 2u);
  EXPECT_EQ(s.ops(), 2u);
  // Depth images count per pixel, invalid pixels left out, in the totals as well.
  PlaneScene scene;
  DepthImage d = scene.depth();
  d.depth_m[0] = 0.0f;
  d.depth_m[1] = std::numeric_limits<float>::quiet_NaN();
  s = map.integrate_depth(d, scene.k, scene.pose, 10.0);
  EXPECT_EQ(s.rays, 32u * 24u);
  EXPECT_EQ(s.ops(), 32u * 24u - 2u);
  EXPECT_EQ(map.integration_ops(), 2u + 32u * 24u - 2u);
  EXPECT_EQ(map.integration_totals().rays, 3u + 32u * 24u);
  EXPECT_EQ(map.integration_totals().skipped, 3u);
}

// OctoMap's computeDiscreteUpdate: one ray per end voxel, traced to its centre.
TEST(OccupancyMap, DiscretisedInsertionTracesOneRayPerEndVoxel) {
  MapParams params;
  params.resolution_m = 0.1;
  params.discretize = true;
  const Eigen::Vector3d origin(0.05, 0.05, 0.05);
  // Three points in the voxel [2.0, 2.1) x [0, 0.1)^2, one in the next: two rays.
  OccupancyMap map(params);
  IntegrationStats s = map.integrate_cloud(
      {{2.01, 0.01, 0.02}, {2.09, 0.08, 0.05}, {2.05, 0.03, 0.09}, {2.15, 0.05, 0.05}}, origin,
      10.0);
  EXPECT_EQ(s.rays_cast(), 4u);  // the paper's count is unchanged
  EXPECT_EQ(s.traced_rays, 2u);
  EXPECT_EQ(s.ray_steps, 21u + 22u);
  EXPECT_EQ(map.state_at({2.05, 0.05, 0.05}), CellState::kOccupied);
  EXPECT_EQ(map.state_at({2.15, 0.05, 0.05}), CellState::kOccupied);

  // A whole image: as many rays as distinct end voxels, the same occupied voxels as the
  // exact insertion, and free space that differs from it a little.
  PlaneScene scene;
  scene.wall_x = 2.02;  // off the voxel centres, so that the traced rays do move
  std::set<std::array<int, 3>> end_voxels;
  for (int v = 0; v < scene.k.height; ++v) {
    for (int u = 0; u < scene.k.width; ++u) {
      const Eigen::Vector3d p =
          scene.pose * (scene.k.ray(u, v) * (scene.wall_x - scene.pose.translation().x()));
      end_voxels.insert({static_cast<int>(std::floor(p.x() / 0.1)),
                         static_cast<int>(std::floor(p.y() / 0.1)),
                         static_cast<int>(std::floor(p.z() / 0.1))});
    }
  }
  OccupancyMap merged(params);
  s = merged.integrate_depth(scene.depth(), scene.k, scene.pose, 10.0);
  EXPECT_EQ(s.traced_rays, end_voxels.size());
  EXPECT_LT(s.traced_rays, s.rays_cast() / 2);
  params.discretize = false;  // the default
  OccupancyMap exact(params);
  const IntegrationStats e = exact.integrate_depth(scene.depth(), scene.k, scene.pose, 10.0);
  EXPECT_EQ(e.traced_rays, e.rays_cast());
  EXPECT_EQ(s.occupied_updates, e.occupied_updates);
  EXPECT_EQ(merged.occupied_centers().size(), exact.occupied_centers().size());
  const DenseGrid a = extract_grid(merged);
  const DenseGrid b = extract_grid(exact);
  ASSERT_EQ(a.dims(), b.dims());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a.state(i) != b.state(i);
  EXPECT_GT(differ, 0u);  // not vacuous: the rays did move
  // Measured: 70 of the exact insertion's 1258 free cells are not cleared by the 165 merged
  // rays (5.6 %), and no other cell differs: one ray to a voxel's centre passes fewer cells
  // than the several rays to the points in it.
  EXPECT_LT(static_cast<double>(differ), 0.1 * static_cast<double>(b.count(CellState::kFree)));
}

TEST(OccupancyMap, BeamsBeyondMaxRangeClearButMarkNothing) {
  MapParams params;
  params.resolution_m = 0.1;
  OccupancyMap map(params);
  PlaneScene scene;
  const IntegrationStats stats = map.integrate_depth(scene.depth(), scene.k, scene.pose, 1.0);
  EXPECT_EQ(stats.occupied_updates, 0u);
  EXPECT_EQ(map.state_at({0.55, 0.05, 0.05}), CellState::kFree);
  EXPECT_EQ(map.state_at({2.05, 0.05, 0.05}), CellState::kUnknown);
  EXPECT_EQ(map.state_at({1.55, 0.05, 0.05}), CellState::kUnknown);
}

TEST(OccupancyMap, InvalidDepthsAreSkipped) {
  OccupancyMap map;
  PinholeIntrinsics k = PinholeIntrinsics::from_hfov(4, 1, 60.0);
  DepthImage d(4, 1);
  d.depth_m = {std::numeric_limits<float>::quiet_NaN(), 0.0f,
               std::numeric_limits<float>::infinity(), -1.0f};
  const IntegrationStats stats = map.integrate_depth(d, k, camera_pose({0, 0, 0}, 0, 0), 5.0);
  EXPECT_EQ(stats.rays, 4u);
  EXPECT_EQ(stats.skipped, 4u);
  EXPECT_EQ(stats.ops(), 0u);
  EXPECT_EQ(map.num_leaves(), 0u);
}

TEST(OccupancyMap, RepeatedHitsSaturateAtClamping) {
  OccupancyMap map;
  for (int i = 0; i < 50; ++i) map.integrate_cloud({{1.0, 0.1, 0.1}}, {0.1, 0.1, 0.1}, -1);
  const auto* node = map.tree().search(1.0, 0.1, 0.1);
  ASSERT_NE(node, nullptr);
  EXPECT_NEAR(node->getOccupancy(), MapParams{}.clamp_max, 1e-3);
}

TEST(OccupancyMap, SaveLoadRoundTripKeepsStates) {
  MapParams params;
  params.resolution_m = 0.1;
  OccupancyMap map(params);
  PlaneScene scene;
  map.integrate_depth(scene.depth(), scene.k, scene.pose, 10.0);
  const auto dir = std::filesystem::temp_directory_path() / "harmex_map_roundtrip";
  std::filesystem::create_directories(dir);
  for (const char* ext : {".bt", ".ot"}) {
    const std::string path = (dir / (std::string("m") + ext)).string();
    map.save(path);
    const OccupancyMap back = OccupancyMap::load(path);
    EXPECT_DOUBLE_EQ(back.resolution_m(), 0.1);
    const DenseGrid a = extract_grid(map);
    const DenseGrid b = extract_grid(back);
    EXPECT_EQ(a.dims(), b.dims());
    EXPECT_EQ(a.cells(), b.cells()) << ext;
  }
  std::filesystem::remove_all(dir);
}

TEST(OccupancyMap, BadInputGivesClearErrors) {
  EXPECT_THROW(OccupancyMap::load("/nonexistent/map.bt"), IoError);
  try {
    OccupancyMap::load("/nonexistent/map.bt");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/map.bt"), std::string::npos);
  }
  MapParams zero;
  zero.resolution_m = 0.0;
  EXPECT_THROW(OccupancyMap{zero}, InvalidArgument);
  OccupancyMap map;
  Eigen::Isometry3d nan_pose = camera_pose({0, 0, 0}, 0, 0);
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  PinholeIntrinsics k = PinholeIntrinsics::from_hfov(4, 3, 60.0);
  EXPECT_THROW(map.integrate_depth(DepthImage(4, 3), k, nan_pose, 5.0), InvalidArgument);
  EXPECT_THROW(map.integrate_depth(DepthImage(5, 3), k, camera_pose({0, 0, 0}, 0, 0), 5.0),
               InvalidArgument);
  EXPECT_THROW(map.save("/tmp/map.xyz"), IoError);
}

TEST(OccupancyMap, TruncatedBinaryFileIsAParseError) {
  const std::string src = harmex::testing::shared_data("octomap/geb079.bt");
  HARMEX_REQUIRE_FILE(src);
  const auto path = std::filesystem::temp_directory_path() / "harmex_truncated.bt";
  {
    std::ifstream in(src, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  EXPECT_THROW(OccupancyMap::load(path.string()), ParseError);
  {
    std::ofstream out(path, std::ios::binary);
    out << "# Octomap OcTree binary file\nnot really\n";
  }
  EXPECT_THROW(OccupancyMap::load(path.string()), ParseError);
  std::filesystem::remove(path);
}

// The cases fuzz/fuzz_scan_graph found OctoMap mishandling (tests/data/fuzz_regressions).
TEST(OccupancyMap, ABeamShorterThanAMicrometreIsSkipped) {
  OccupancyMap map;  // 0.2 m cells: the origin sits on a cell face, the point just across it
  const IntegrationStats stats = map.integrate_cloud({{-1e-20, 0.1, 0.1}}, {0.0, 0.1, 0.1}, -1);
  EXPECT_EQ(stats.rays, 1u);
  EXPECT_EQ(stats.skipped, 1u);
  EXPECT_EQ(map.num_leaves(), 0u);
}

// A beam from a cell centre along the cell diagonal runs through a cell corner at every
// step. OctoMap's traversal steps one axis at a time, so it visits one of the two cells beside
// each corner, which the beam only touches (the cave seed 2 bug: such a cell was a wall's).
TEST(OccupancyMap, ABeamThroughVoxelCornersClearsOnlyTheVoxelsItRunsThrough) {
  const Eigen::Vector3d origin(0.5, 0.5, 0.1);
  // The hit, pushed 1 mm on along the beam, as the simulated camera reports it.
  const Eigen::Vector3d hit =
      Eigen::Vector3d(0.2, 0.2, 0.1) - 1e-3 * Eigen::Vector3d(1, 1, 0).normalized();
  auto touched = [](const OccupancyMap& map) {
    int free = 0;
    for (const Eigen::Vector3d& c :
         {Eigen::Vector3d(0.3, 0.5, 0.1), Eigen::Vector3d(0.5, 0.3, 0.1),
          Eigen::Vector3d(0.1, 0.3, 0.1), Eigen::Vector3d(0.3, 0.1, 0.1)}) {
      free += map.state_at(c) == CellState::kFree ? 1 : 0;
    }
    return free;
  };
  OccupancyMap map;
  const IntegrationStats stats = map.integrate_cloud({hit}, origin, -1);
  EXPECT_EQ(stats.free_updates, 2u);  // the origin's cell and (0.3, 0.3)
  EXPECT_EQ(map.state_at({0.5, 0.5, 0.1}), CellState::kFree);
  EXPECT_EQ(map.state_at({0.3, 0.3, 0.1}), CellState::kFree);
  EXPECT_EQ(map.state_at({0.1, 0.1, 0.1}), CellState::kOccupied);
  EXPECT_EQ(touched(map), 0);

  MapParams octomaps;  // OctoMap's own update clears a touched cell at each corner
  octomaps.min_clear_chord_fraction = 0.0;
  OccupancyMap theirs(octomaps);
  EXPECT_EQ(theirs.integrate_cloud({hit}, origin, -1).free_updates, 4u);
  EXPECT_EQ(touched(theirs), 2);

  // A beam that cuts a cell's corner by more than the chord (0.01 of 0.2 m) still clears it:
  // this one crosses x = 0.4 at y = 0.405, 7 mm through the corner of the cell at (0.3, 0.5).
  OccupancyMap cut;
  cut.integrate_cloud({{0.1, 0.12, 0.1}}, origin, -1);
  EXPECT_EQ(cut.state_at({0.3, 0.5, 0.1}), CellState::kFree);
  EXPECT_EQ(cut.state_at({0.5, 0.3, 0.1}), CellState::kUnknown);
}

TEST(OccupancyMap, PointsOutsideTheTreeClearUpToTheRangeOrAreSkipped) {
  OccupancyMap map;  // 0.2 m cells: the tree reaches +-6553.6 m
  const IntegrationStats ranged = map.integrate_cloud({{1e17, 0.1, 0.1}}, {0.1, 0.1, 0.1}, 2.0);
  EXPECT_EQ(ranged.skipped, 0u);
  EXPECT_EQ(ranged.occupied_updates, 0u);
  EXPECT_EQ(map.state_at({1.9, 0.1, 0.1}), CellState::kFree);
  EXPECT_EQ(map.state_at({2.5, 0.1, 0.1}), CellState::kUnknown);
  const IntegrationStats unranged = map.integrate_cloud({{1e17, 0.1, 0.1}}, {0.1, 0.1, 0.1}, -1);
  EXPECT_EQ(unranged.skipped, 1u);
  try {
    map.integrate_cloud({{0.1, 0.1, 0.1}}, {1e17, 0.0, 0.5}, 2.0);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("sensor origin (1e+17 0 0.5) lies outside the map's "
                                         "extent (|x|, |y|, |z| < 6553.6 m at 0.2 m cells)"),
              std::string::npos)
        << e.what();
  }
}

TEST(OccupancyMap, OctreeFilesWhoseNodesRunPastTheDataOrSixteenLevelsAreParseErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "harmex_octree_layout";
  std::filesystem::create_directories(dir);
  auto error_of = [&](const std::string& name, const std::string& bytes) {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    try {
      OccupancyMap::load(path);
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string bt = "# Octomap OcTree binary file\nid OcTree\nsize 3\nres 0.1\ndata\n";
  const std::string ot = "# Octomap OcTree file\nid OcTree\nsize 2\nres 0.1\ndata\n";
  // A .bt root whose first child is an inner node (code 11) and whose data then ends.
  EXPECT_NE(error_of("short.bt", bt + std::string("\x03\x00", 2)).find("in the middle of a node"),
            std::string::npos);
  // Inner nodes all the way down: the 16th level may hold leaves only.
  std::string deep = "# Octomap OcTree binary file\nid OcTree\nsize 18\nres 0.1\ndata\n";
  for (int i = 0; i < 17; ++i) deep += std::string("\x03\x00", 2);
  EXPECT_NE(error_of("deep.bt", deep).find("deeper than OctoMap's 16 levels"), std::string::npos);
  // An .ot root with one child whose child mask says it has children the data lacks.
  const std::string value(4, '\0');
  const std::string ot9 = "# Octomap OcTree file\nid OcTree\nsize 9\nres 0.1\ndata\n";
  EXPECT_NE(error_of("short.ot", ot9 + value + "\x01" + value + "\xff").find("middle of a node"),
            std::string::npos);
  // A header's size that disagrees with the nodes, and a resolution that is not positive.
  EXPECT_NE(error_of("size.ot", ot + value + std::string(1, '\0'))
                .find("size 2 does not match the 1 nodes"),
            std::string::npos);
  EXPECT_NE(
      error_of("res.bt", "# Octomap OcTree binary file\nid OcTree\nsize 0\nres 1e-300\ndata\n")
          .find("res must be in [0.0001, 1000] m, got 1e-300"),
      std::string::npos);
  // The smallest valid files read: a root with one occupied leaf, in both formats.
  EXPECT_EQ(error_of("ok.bt", bt.substr(0, bt.find("size")) + "size 2\nres 0.1\ndata\n" +
                                  std::string("\x02\x00", 2)),
            "no error");
  EXPECT_EQ(error_of("ok.ot", ot + value + "\x01" + value + std::string(1, '\0')), "no error");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace harmex::map
