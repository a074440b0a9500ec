#include "scan_recorder.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <iterator>

namespace harmex::explore {

namespace {

// The lattice cell of a box edge, by the planning grid's rule (map::extract_grid): a
// coordinate on a cell face belongs to the cell above it, except at the box's upper edge.
int edge_cell(double coord, double res, bool upper) {
  double k = std::floor(coord / res);
  if (upper && std::abs(coord / res - std::round(coord / res)) < 1e-6) {
    k = std::round(coord / res) - 1.0;
  }
  return static_cast<int>(k);
}

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

}  // namespace

ScanRecorder::ScanRecorder(map::OccupancyMap& map, const Eigen::AlignedBox3d& bounds,
                           const PinholeIntrinsics& intrinsics, double max_range_m,
                           ScanRecording& recording)
    : resolution_m_(map.resolution_m()) {
  for (int a = 0; a < 3; ++a) {
    min_[a] = edge_cell(bounds.min()[a], resolution_m_, false);
    dims_[a] = std::max(0, edge_cell(bounds.max()[a], resolution_m_, true) - min_[a] + 1);
  }
  occupied_.assign(static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z(), 0);
  recording.resolution_m = resolution_m_;
  recording.lattice_min = min_;
  recording.lattice_dims = dims_;
  recording.hfov_deg = 2.0 * std::atan(0.5 * intrinsics.width / intrinsics.fx) * kRadToDeg;
  recording.vfov_deg = 2.0 * std::atan(0.5 * intrinsics.height / intrinsics.fy) * kRadToDeg;
  recording.max_range_m = max_range_m;
  recording.scans.clear();
  map.tree().enableChangeDetection(true);
  map.tree().resetChangeDetection();
}

std::int64_t ScanRecorder::linear(const LatticeKey& k) const {
  const LatticeKey c = k - min_;
  if ((c.array() < 0).any() || (c.array() >= dims_.array()).any()) return -1;
  return (static_cast<std::int64_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
}

std::vector<LatticeKey> ScanRecorder::keys_of(const std::vector<std::int64_t>& linear) const {
  const std::int64_t nx = dims_.x(), ny = dims_.y();
  std::vector<LatticeKey> out;
  out.reserve(linear.size());
  for (const std::int64_t i : linear) {
    out.push_back(min_ + LatticeKey(static_cast<int>(i % nx), static_cast<int>((i / nx) % ny),
                                    static_cast<int>(i / (nx * ny))));
  }
  return out;
}

void ScanRecorder::record(int scan, std::size_t path_index, map::OccupancyMap& map,
                          const map::DenseGrid& grid, const std::vector<map::CellIndex>& frontier,
                          ScanRecording& recording) {
  // The map: every leaf OctoMap created or whose occupancy flipped since the last record,
  // checked against what the last record left (a cell may flip and flip back).
  octomap::OcTree& tree = map.tree();
  const int center = static_cast<int>(tree.coordToKey(0.0));
  std::vector<std::int64_t> occupied_added, occupied_removed;
  for (auto it = tree.changedKeysBegin(), end = tree.changedKeysEnd(); it != end; ++it) {
    const octomap::OcTreeKey& key = it->first;
    const std::int64_t i = linear(LatticeKey(key[0] - center, key[1] - center, key[2] - center));
    if (i < 0) continue;
    const octomap::OcTreeNode* node = tree.search(key);
    const std::uint8_t occupied = node != nullptr && tree.isNodeOccupied(node) ? 1 : 0;
    if (occupied == occupied_[static_cast<std::size_t>(i)]) continue;
    occupied_[static_cast<std::size_t>(i)] = occupied;
    (occupied ? occupied_added : occupied_removed).push_back(i);
  }
  tree.resetChangeDetection();
  std::sort(occupied_added.begin(), occupied_added.end());
  std::sort(occupied_removed.begin(), occupied_removed.end());

  // The frontier: this grid's against the last one's.
  std::vector<std::int64_t> now;
  now.reserve(frontier.size());
  for (const map::CellIndex& c : frontier) {
    const Eigen::Vector3d u = grid.center(c) / resolution_m_;
    const std::int64_t i =
        linear(LatticeKey(static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y())),
                          static_cast<int>(std::floor(u.z()))));
    if (i >= 0) now.push_back(i);
  }
  std::sort(now.begin(), now.end());
  now.erase(std::unique(now.begin(), now.end()), now.end());
  std::vector<std::int64_t> frontier_added, frontier_removed;
  std::set_difference(now.begin(), now.end(), frontier_.begin(), frontier_.end(),
                      std::back_inserter(frontier_added));
  std::set_difference(frontier_.begin(), frontier_.end(), now.begin(), now.end(),
                      std::back_inserter(frontier_removed));
  frontier_ = std::move(now);

  ScanRecord r;
  r.scan = scan;
  r.path_index = path_index;
  r.occupied_added = keys_of(occupied_added);
  r.occupied_removed = keys_of(occupied_removed);
  r.frontier_added = keys_of(frontier_added);
  r.frontier_removed = keys_of(frontier_removed);
  recording.scans.push_back(std::move(r));
}

}  // namespace harmex::explore
