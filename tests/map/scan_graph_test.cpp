#include "harmex/map/scan_graph.hpp"

#include <gtest/gtest.h>

#include <octomap/OcTree.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "harmex/core/error.hpp"
#include "harmex/map/dense_grid.hpp"
#include "test_data.hpp"
#include "test_files.hpp"

namespace harmex::map {
namespace {

// Exact insertion against graph2tree, discretised against graph2tree -discretize.
class ScanGraphMatches : public ::testing::TestWithParam<bool> {};

TEST_P(ScanGraphMatches, OctomapGraph2tree) {
  const bool discretize = GetParam();
  const std::string graph = harmex::testing::shared_data("octomap/spherical_scan.graph");
  HARMEX_REQUIRE_FILE(graph);
  // scripts/install-deps installs octomap-tools.
  ASSERT_EQ(std::system("command -v graph2tree >/dev/null 2>&1"), 0)
      << "graph2tree (octomap-tools) is not installed";
  // This process's own folder: a build and a sanitizer build run side by side do not share it.
  const auto dir = harmex::testing::temp_dir(discretize ? "graph2tree_discrete" : "graph2tree");
  const std::string out = (dir / "ref.bt").string();
  const std::string cmd = "graph2tree -i '" + graph + "' -o '" + out + "' -res 0.1 -m 8" +
                          (discretize ? " -discretize" : "") + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // graph2tree writes the full-probability tree to <out>.ot.
  const OccupancyMap reference = OccupancyMap::load(out + ".ot");

  MapParams params;
  params.resolution_m = 0.1;
  params.discretize = discretize;
  params.min_clear_chord_fraction = 0.0;  // OctoMap's insertion exactly
  OccupancyMap ours(params);
  const ScanGraphStats stats = integrate_scan_graph(ours, graph, 8.0);
  EXPECT_EQ(stats.scans, 1u);
  EXPECT_EQ(stats.points, 10201u);
  EXPECT_EQ(ours.integration_ops(), 10201u);  // one per point (all valid)
  EXPECT_EQ(stats.integration.ops(), 10201u);
  if (discretize) {
    EXPECT_LT(stats.integration.traced_rays, 10201u);
  } else {
    EXPECT_EQ(stats.integration.traced_rays, 10201u);
  }
  EXPECT_GT(stats.integration.ray_steps, stats.integration.traced_rays);

  // Same occupied and free leaves: compare on the common dense grid.
  Eigen::Vector3d lo, hi, lo2, hi2;
  ASSERT_TRUE(ours.known_bounds(lo, hi));
  ASSERT_TRUE(reference.known_bounds(lo2, hi2));
  EXPECT_TRUE(lo.isApprox(lo2, 1e-6));
  EXPECT_TRUE(hi.isApprox(hi2, 1e-6));
  const DenseGrid a = extract_grid(ours);
  const DenseGrid b = extract_grid(reference);
  ASSERT_EQ(a.dims(), b.dims());
  EXPECT_GT(a.count(CellState::kOccupied), 1000u);
  EXPECT_GT(a.count(CellState::kFree), 10000u);
  EXPECT_EQ(a.cells(), b.cells());

  // With the default, a beam does not clear the voxels it only touches at an edge or corner:
  // the same occupied voxels, and the free ones less a few that graph2tree's beams graze.
  params.min_clear_chord_fraction = MapParams{}.min_clear_chord_fraction;
  OccupancyMap strict(params);
  integrate_scan_graph(strict, graph, 8.0);
  const DenseGrid c = extract_grid(strict);
  ASSERT_EQ(c.dims(), b.dims());
  std::size_t grazed = 0;
  for (std::size_t i = 0; i < c.cells().size(); ++i) {
    const CellState ours_state = c.cells()[i];
    const CellState ref_state = b.cells()[i];
    if (ours_state == ref_state) continue;
    EXPECT_EQ(ref_state, CellState::kFree) << "voxel " << i;
    EXPECT_EQ(ours_state, CellState::kUnknown) << "voxel " << i;
    ++grazed;
  }
  std::cout << "voxels graph2tree clears by a graze: " << grazed << " of "
            << b.count(CellState::kFree) << " free\n";
  // Rays to voxel centres (discretised) run through voxel edges far more often.
  EXPECT_LT(grazed, b.count(CellState::kFree) / (discretize ? 200 : 1000));
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(ScanGraph, ScanGraphMatches, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? std::string("Discretized") : std::string("Exact");
                         });

TEST(ScanGraph, MissingOrBadFileIsAnError) {
  OccupancyMap map;
  EXPECT_THROW(integrate_scan_graph(map, "/nonexistent.graph"), IoError);
  const auto path = std::filesystem::temp_directory_path() / "harmex_bad.graph";
  {
    std::ofstream out(path, std::ios::binary);
    out << "garbage";
  }
  EXPECT_THROW(integrate_scan_graph(map, path.string()), Error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace harmex::map
