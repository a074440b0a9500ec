#include "harmex/map/frontier.hpp"

#include <algorithm>
#include <deque>

namespace harmex::map {

bool is_frontier(const DenseGrid& grid, const CellIndex& c) {
  if (grid.state(c) != CellState::kFree) return false;
  const int n = num_face_neighbours(grid);
  for (int i = 0; i < n; ++i) {
    // Outside the grid reads as occupied, so the box edge is never a frontier.
    if (grid.state(c + kFaceNeighbours[i]) == CellState::kUnknown) return true;
  }
  return false;
}

std::optional<Eigen::Vector3d> unknown_neighbour_direction(const DenseGrid& grid,
                                                           const CellIndex& c) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> first;
  const int n = num_face_neighbours(grid);
  for (int i = 0; i < n; ++i) {
    if (grid.state(c + kFaceNeighbours[i]) != CellState::kUnknown) continue;
    const Eigen::Vector3d d = kFaceNeighbours[i].cast<double>();
    if (!first) first = d;
    sum += d;
  }
  if (!first) return std::nullopt;
  // The offsets are unit axis vectors, so the sum is 0 or at least 1 long.
  return sum.norm() > 1e-9 ? Eigen::Vector3d(sum.normalized()) : *first;
}

std::vector<CellIndex> frontier_cells(const DenseGrid& grid) {
  std::vector<CellIndex> out;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid.state(i) != CellState::kFree) continue;
    const CellIndex c = grid.unlinear(i);
    if (is_frontier(grid, c)) out.push_back(c);
  }
  return out;
}

std::vector<std::vector<CellIndex>> frontier_clusters(const DenseGrid& grid) {
  std::vector<std::uint8_t> is_f(grid.size(), 0);
  const std::vector<CellIndex> cells = frontier_cells(grid);
  for (const auto& c : cells) is_f[grid.linear(c)] = 1;
  std::vector<std::vector<CellIndex>> clusters;
  const int n = num_face_neighbours(grid);
  for (const auto& seed : cells) {
    if (is_f[grid.linear(seed)] != 1) continue;
    std::vector<CellIndex> cluster;
    std::deque<CellIndex> queue{seed};
    is_f[grid.linear(seed)] = 2;
    while (!queue.empty()) {
      const CellIndex c = queue.front();
      queue.pop_front();
      cluster.push_back(c);
      for (int i = 0; i < n; ++i) {
        const CellIndex m = c + kFaceNeighbours[i];
        if (!grid.contains(m) || is_f[grid.linear(m)] != 1) continue;
        is_f[grid.linear(m)] = 2;
        queue.push_back(m);
      }
    }
    clusters.push_back(std::move(cluster));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace harmex::map
