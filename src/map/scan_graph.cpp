#include "harmex/map/scan_graph.hpp"

#include <octomap/OcTree.h>
#include <octomap/ScanGraph.h>

#include <filesystem>
#include <fstream>

#include "harmex/core/error.hpp"

namespace harmex::map {

namespace {

// OctoMap's ScanGraph reader asserts (aborts) on a truncated or corrupt file, so the layout
// is checked first: u32 node count; per node a point cloud (u32 count, then points of
// int + 3 doubles = 28 bytes), a pose6d (translation 28 bytes, quaternion 36) and a u32 id;
// then a u32 edge count and 80 bytes per edge.
void check_layout(const std::string& path, std::istream& in) {
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  auto fail = [&](const std::string& what) {
    throw ParseError(path + ": not a valid OctoMap ScanGraph file (" + what + ")");
  };
  auto read_u32 = [&](std::uint64_t& pos) {
    if (pos + 4 > size) fail("truncated at byte " + std::to_string(pos));
    std::uint32_t v = 0;
    in.seekg(static_cast<std::streamoff>(pos));
    in.read(reinterpret_cast<char*>(&v), 4);
    pos += 4;
    return v;
  };
  constexpr std::uint64_t kPointBytes = 28, kPoseBytes = 64, kEdgeBytes = 80;
  std::uint64_t pos = 0;
  const std::uint32_t nodes = read_u32(pos);
  if (nodes == 0) fail("no scans");
  if (nodes > size / (4 + kPoseBytes + 4)) fail("node count " + std::to_string(nodes));
  for (std::uint32_t i = 0; i < nodes; ++i) {
    const std::uint64_t points = read_u32(pos);
    pos += points * kPointBytes + kPoseBytes;
    if (pos > size) fail("scan " + std::to_string(i) + " is truncated");
    read_u32(pos);  // id
  }
  const std::uint64_t edges = read_u32(pos);
  if (pos + edges * kEdgeBytes != size) fail("edge list does not match the file size");
  in.seekg(0);
}

}  // namespace

ScanGraphStats integrate_scan_graph(OccupancyMap& map, const std::string& path,
                                    double max_range_m) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path + ": no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open for reading");
  check_layout(path, in);
  octomap::ScanGraph graph;
  graph.readBinary(in);
  if (in.bad() || graph.size() == 0) {
    throw ParseError(path + ": not a valid OctoMap ScanGraph file (no scans read)");
  }
  ScanGraphStats stats;
  for (auto it = graph.begin(); it != graph.end(); ++it) {
    const octomap::ScanNode* node = *it;
    if (node->scan == nullptr) continue;
    // As graph2tree: points are in the scan's frame; the sensor sits at the pose's origin.
    const octomap::pose6d& pose = node->pose;
    std::vector<Eigen::Vector3d> points;
    points.reserve(node->scan->size());
    for (const auto& p : *node->scan) {
      const octomap::point3d w = pose.transform(p);
      points.emplace_back(w.x(), w.y(), w.z());
    }
    const octomap::point3d o = pose.trans();
    IntegrationStats s;
    try {
      s = map.integrate_cloud(points, {o.x(), o.y(), o.z()}, max_range_m);
    } catch (const InvalidArgument& e) {  // a pose outside the map: name the file and the scan
      throw ParseError(path + ": scan " + std::to_string(stats.scans) + ": " + e.what());
    }
    ++stats.scans;
    stats.points += points.size();
    stats.integration += s;
  }
  return stats;
}

}  // namespace harmex::map
