#include "harmex/map/scan_graph.hpp"

#include <gtest/gtest.h>

#include <octomap/OcTree.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "harmex/core/error.hpp"
#include "harmex/map/dense_grid.hpp"
#include "test_data.hpp"

namespace harmex::map {
namespace {

TEST(ScanGraph, MatchesOctomapGraph2tree) {
  const std::string graph = harmex::testing::shared_data("octomap/spherical_scan.graph");
  HARMEX_REQUIRE_FILE(graph);
  // scripts/install-deps installs octomap-tools.
  ASSERT_EQ(std::system("command -v graph2tree >/dev/null 2>&1"), 0)
      << "graph2tree (octomap-tools) is not installed";
  const auto dir = std::filesystem::temp_directory_path() / "harmex_graph2tree";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "ref.bt").string();
  const std::string cmd =
      "graph2tree -i '" + graph + "' -o '" + out + "' -res 0.1 -m 8 >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // graph2tree writes the full-probability tree to <out>.ot.
  const OccupancyMap reference = OccupancyMap::load(out + ".ot");

  MapParams params;
  params.resolution_m = 0.1;
  OccupancyMap ours(params);
  const ScanGraphStats stats = integrate_scan_graph(ours, graph, 8.0);
  EXPECT_EQ(stats.scans, 1u);
  EXPECT_EQ(stats.points, 10201u);
  EXPECT_GT(ours.integration_ops(), 10201u);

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
  std::filesystem::remove_all(dir);
}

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
