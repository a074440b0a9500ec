#include "harmex/plan/frontier_clusters.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/plan/path_utils.hpp"

namespace harmex::plan {

using map::CellIndex;
using map::DenseGrid;

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// Membership marks that need no clearing: a call marks its set with fresh ids.
struct Marks {
  std::vector<int> id;
  int next = 1;
};

// The 26-connected (8 in 2D) components of `cells`, each in linear order.
std::vector<std::vector<CellIndex>> components(const DenseGrid& grid,
                                               const std::vector<CellIndex>& cells, Marks& marks) {
  const int member = marks.next++;
  const int taken = marks.next++;
  for (const CellIndex& c : cells) marks.id[grid.linear(c)] = member;
  std::vector<std::vector<CellIndex>> out;
  std::vector<CellIndex> stack;
  const int zr = grid.is_2d() ? 0 : 1;
  for (const CellIndex& s : cells) {
    if (marks.id[grid.linear(s)] != member) continue;
    out.emplace_back();
    std::vector<CellIndex>& comp = out.back();
    marks.id[grid.linear(s)] = taken;
    stack.push_back(s);
    while (!stack.empty()) {
      const CellIndex c = stack.back();
      stack.pop_back();
      comp.push_back(c);
      for (int dz = -zr; dz <= zr; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const CellIndex m = c + CellIndex(dx, dy, dz);
            if (!grid.contains(m) || marks.id[grid.linear(m)] != member) continue;
            marks.id[grid.linear(m)] = taken;
            stack.push_back(m);
          }
        }
      }
    }
    std::sort(comp.begin(), comp.end(), [&grid](const CellIndex& a, const CellIndex& b) {
      return grid.linear(a) < grid.linear(b);
    });
  }
  return out;
}

Eigen::Vector3d centroid(const DenseGrid& grid, const std::vector<CellIndex>& cells) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const CellIndex& c : cells) sum += grid.center(c);
  return sum / static_cast<double>(cells.size());
}

// Splits a connected set at its centroid across its principal axis until each part fits
// max_extent_m along its own; appends the parts to out.
void split(const DenseGrid& grid, std::vector<CellIndex> cells, double max_extent_m, Marks& marks,
           std::vector<std::vector<CellIndex>>& out) {
  const Eigen::Vector3d mean = centroid(grid, cells);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const CellIndex& c : cells) {
    const Eigen::Vector3d d = grid.center(c) - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d axis = eig.eigenvectors().col(2);  // the largest eigenvalue's
  double lo = 0.0, hi = 0.0;
  for (const CellIndex& c : cells) {
    const double t = (grid.center(c) - mean).dot(axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  if (cells.size() < 2 || hi - lo + grid.cell_m() <= max_extent_m) {
    out.push_back(std::move(cells));
    return;
  }
  std::vector<CellIndex> halves[2];
  for (const CellIndex& c : cells) halves[(grid.center(c) - mean).dot(axis) > 0.0].push_back(c);
  // A half may fall apart (a U-shaped cluster): each of its components is split on its own.
  for (const auto& half : halves) {
    for (auto& part : components(grid, half, marks)) {
      split(grid, std::move(part), max_extent_m, marks, out);
    }
  }
}

}  // namespace

void FrontierClusterParams::validate() const {
  if (!(std::isfinite(max_extent_m) && max_extent_m > 0.0)) {
    throw InvalidArgument("frontier clusters: max_extent_m must be positive, got " +
                          std::to_string(max_extent_m));
  }
}

std::vector<FrontierCluster> cluster_frontier(const DenseGrid& grid,
                                              const std::vector<std::uint8_t>& mask,
                                              const FrontierClusterParams& params) {
  params.validate();
  if (mask.size() != grid.size()) {
    throw InvalidArgument("frontier clusters: the mask has " + std::to_string(mask.size()) +
                          " entries, the grid " + std::to_string(grid.size()) + " cells");
  }
  std::vector<CellIndex> cells;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (mask[i] != 0) cells.push_back(grid.unlinear(i));
  }
  Marks marks;
  marks.id.assign(grid.size(), 0);
  std::vector<std::vector<CellIndex>> parts;
  for (auto& comp : components(grid, cells, marks)) {
    split(grid, std::move(comp), params.max_extent_m, marks, parts);
  }
  std::vector<FrontierCluster> clusters;
  clusters.reserve(parts.size());
  for (auto& p : parts) {
    std::sort(p.begin(), p.end(), [&grid](const CellIndex& a, const CellIndex& b) {
      return grid.linear(a) < grid.linear(b);
    });
    FrontierCluster c;
    c.centroid_m = centroid(grid, p);
    c.cells = std::move(p);
    clusters.push_back(std::move(c));
  }
  std::sort(clusters.begin(), clusters.end(),
            [&grid](const FrontierCluster& a, const FrontierCluster& b) {
              if (a.size() != b.size()) return a.size() > b.size();
              return grid.linear(a.cells.front()) < grid.linear(b.cells.front());
            });
  return clusters;
}

std::vector<int> cluster_labels(const DenseGrid& grid,
                                const std::vector<FrontierCluster>& clusters) {
  std::vector<int> label(grid.size(), -1);
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    for (const CellIndex& c : clusters[k].cells) label[grid.linear(c)] = static_cast<int>(k);
  }
  return label;
}

Eigen::Vector3d cluster_view_direction(const DenseGrid& grid, const FrontierCluster& cluster,
                                       const CellIndex& goal, int look_radius_cells,
                                       double max_offset_deg) {
  const Eigen::Vector3d own = into_unknown(grid, goal);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const CellIndex& c : cluster.cells) {
    if ((c - goal).cast<double>().norm() <= look_radius_cells) sum += into_unknown(grid, c);
  }
  if (grid.is_2d()) sum.z() = 0.0;
  if (own.norm() < 0.5) {
    return sum.norm() > 0.5 ? Eigen::Vector3d(sum.normalized()) : Eigen::Vector3d::UnitX();
  }
  if (sum.norm() > 0.5 && sum.normalized().dot(own) >= std::cos(max_offset_deg * kDegToRad)) {
    return sum.normalized();
  }
  return own;
}

}  // namespace harmex::plan
