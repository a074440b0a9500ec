#include "harmex/sim/ground_truth.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "harmex/core/error.hpp"
#include "sim/format.hpp"
#include "sim/lattice.hpp"

namespace harmex::sim {

using detail::fmt;

namespace {

constexpr int kKeyOffset = 32768;  // octomap::OcTree's tree_max_val at depth 16
constexpr int kTreeDepth = 16;

/// Triangle / box overlap by the separating axis theorem (Akenine-Moeller, "Fast 3D
/// triangle-box overlap testing", 2001): the 3 box normals, the triangle normal and the 9
/// edge-cross-axis directions. Touching counts as overlap.
bool triangle_box_overlap(const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
                          const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) {
  const Eigen::Vector3d v[3] = {a - centre, b - centre, c - centre};
  auto separated = [&](const Eigen::Vector3d& axis) {
    const double p0 = axis.dot(v[0]), p1 = axis.dot(v[1]), p2 = axis.dot(v[2]);
    const double r = half.dot(axis.cwiseAbs());
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };
  for (int i = 0; i < 3; ++i) {
    if (std::min({v[0][i], v[1][i], v[2][i]}) > half[i] ||
        std::max({v[0][i], v[1][i], v[2][i]}) < -half[i]) {
      return false;
    }
  }
  const Eigen::Vector3d e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  if (separated(e[0].cross(e[1]))) return false;
  for (const auto& edge : e) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d axis = edge.cross(Eigen::Vector3d::Unit(j));
      if (axis.squaredNorm() > 1e-30 && separated(axis)) return false;
    }
  }
  return true;
}

}  // namespace

GroundTruth::GroundTruth(const World& world) {
  const WorldSpec& spec = world.spec();
  const std::string at = detail::prefix(spec.source_path);
  resolution_m_ = spec.resolution_m;
  const double res = resolution_m_;
  is_2d_ = spec.mode_2d;
  start_index_ = index_of(spec.start.position);
  Eigen::Vector3i last;
  for (int a = 0; a < 3; ++a) {
    detail::centre_range(spec.bounds.min()[a], spec.bounds.max()[a], res, min_index_[a], last[a]);
  }
  if (is_2d_) min_index_.z() = last.z() = start_index_.z();
  dims_ = (last - min_index_ + Eigen::Vector3i::Ones()).cwiseMax(0);
  if ((dims_.array() <= 0).any()) {
    throw InvalidArgument(at + "bounds: no cell centre lies inside them at resolution_m " +
                          fmt(res));
  }
  const double total = static_cast<double>(dims_.x()) * dims_.y() * dims_.z();
  if (total > static_cast<double>(kMaxCells)) {
    throw InvalidArgument(at + "bounds: " + fmt(dims_) + " cells at resolution_m " + fmt(res) +
                          " is more than the " + std::to_string(kMaxCells) +
                          " cells the ground truth holds; use a coarser resolution");
  }
  if ((min_index_.array() < -kKeyOffset).any() || (last.array() >= kKeyOffset).any()) {
    throw InvalidArgument(at + "bounds: beyond the OctoMap key range at resolution_m " + fmt(res) +
                          " (" + fmt(kKeyOffset * res) + " m from the origin)");
  }
  flags_.assign(static_cast<std::size_t>(total), 0);

  // Marks the grid cells in lattice range [lo, hi] (inclusive, clipped) solid.
  auto mark_range = [&](Eigen::Vector3i lo, Eigen::Vector3i hi) {
    lo = (lo - min_index_).cwiseMax(0);
    hi = (hi - min_index_).cwiseMin(dims_ - Eigen::Vector3i::Ones());
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) flags_[linear({x, y, z})] |= kSolid;
      }
    }
  };
  auto overlap_cells = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                           Eigen::Vector3i& first, Eigen::Vector3i& lastc) {
    for (int a = 0; a < 3; ++a) detail::overlap_range(lo[a], hi[a], res, first[a], lastc[a]);
  };

  for (const auto& box : world.boxes()) {
    Eigen::Vector3i first, lastc;
    overlap_cells(box.min(), box.max(), first, lastc);
    mark_range(first, lastc);
  }
  const Eigen::AlignedBox3d grid = grid_box();
  for (const VoxelSet& set : world.voxel_sets()) {
    const double r = set.resolution_m;
    const bool same_lattice = std::abs(r - res) <= 1e-9 * res;
    for (int z = 0; z < set.dims.z(); ++z) {
      for (int y = 0; y < set.dims.y(); ++y) {
        for (int x = 0; x < set.dims.x(); ++x) {
          const Eigen::Vector3i k = set.min_index + Eigen::Vector3i(x, y, z);
          if (!set.occupied[(static_cast<std::size_t>(z) * set.dims.y() + y) * set.dims.x() + x]) {
            continue;
          }
          if (same_lattice) {
            mark_range(k, k);
            continue;
          }
          const Eigen::Vector3d lo = k.cast<double>() * r;
          const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(r);
          if ((hi.array() < grid.min().array()).any() || (lo.array() > grid.max().array()).any()) {
            continue;
          }
          Eigen::Vector3i first, lastc;
          overlap_cells(lo, hi, first, lastc);
          mark_range(first, lastc);
        }
      }
    }
  }
  // Mesh triangles: the cells they pass through. A triangle lying exactly on a cell face
  // (a grid-aligned model) marks the cell behind it: it is moved a hair against its normal
  // (counter-clockwise = outward), where camera hits pushed into the surface also land,
  // and cells are shrunk a hair so touching an edge does not count.
  const double inward_m = 0.1 * kSurfaceBias_m;
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * res * (1.0 - 2e-6));
  for (const TriangleMesh& mesh : world.meshes()) {
    for (const auto& tri : mesh.triangles) {
      Eigen::Vector3d p[3] = {mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]};
      const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
      if (n.squaredNorm() < 1e-24) continue;  // degenerate: no area, never hit
      const Eigen::Vector3d shift = -inward_m * n.normalized();
      Eigen::AlignedBox3d tb;
      for (auto& q : p) {
        q += shift;
        tb.extend(q);
      }
      if (!tb.intersects(grid)) continue;
      const Eigen::Vector3i lo = detail::lattice_index(tb.min(), 1.0 / res).cwiseMax(min_index_);
      const Eigen::Vector3i hi = detail::lattice_index(tb.max(), 1.0 / res)
                                     .cwiseMin(min_index_ + dims_ - Eigen::Vector3i::Ones());
      for (int z = lo.z(); z <= hi.z(); ++z) {
        for (int y = lo.y(); y <= hi.y(); ++y) {
          for (int x = lo.x(); x <= hi.x(); ++x) {
            const Eigen::Vector3i k(x, y, z);
            const std::size_t i = linear(k - min_index_);
            if ((flags_[i] & kSolid) == 0 &&
                triangle_box_overlap(center(k), half, p[0], p[1], p[2])) {
              flags_[i] |= kSolid;
            }
          }
        }
      }
    }
  }

  // Flood fill from the start cell through non-solid cells inside the grid.
  const Eigen::Vector3i start = start_index_ - min_index_;
  if (!in_grid(start)) {
    throw InvalidArgument(at + "start.position: " + fmt(spec.start.position) +
                          " lies in a cell whose centre is outside the bounds");
  }
  if (flags_[linear(start)] & kSolid) {
    throw InvalidArgument(at + "start.position: " + fmt(spec.start.position) +
                          " is inside a solid: its cell " + fmt(start_index_) +
                          " overlaps a solid; move it into free space");
  }
  const int num_neighbours = is_2d_ ? 4 : 6;
  static const Eigen::Vector3i kSteps[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                            {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  std::vector<Eigen::Vector3i> queue{start};
  flags_[linear(start)] |= kReachable;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Eigen::Vector3i c = queue[head];
    for (int s = 0; s < num_neighbours; ++s) {
      const Eigen::Vector3i n = c + kSteps[s];
      if (!in_grid(n)) continue;
      std::uint8_t& f = flags_[linear(n)];
      if (f & (kSolid | kReachable)) continue;
      f |= kReachable;
      queue.push_back(n);
    }
  }
  reachable_cells_ = queue.size();

  // Observable surface: solid cells next to a reachable cell.
  for (int z = 0; z < dims_.z(); ++z) {
    for (int y = 0; y < dims_.y(); ++y) {
      for (int x = 0; x < dims_.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        std::uint8_t& f = flags_[linear(c)];
        if (!(f & kSolid)) continue;
        ++solid_cells_;
        for (int s = 0; s < num_neighbours; ++s) {
          const Eigen::Vector3i n = c + kSteps[s];
          if (in_grid(n) && (flags_[linear(n)] & kReachable)) {
            f |= kSurface;
            ++surface_cells_;
            break;
          }
        }
      }
    }
  }
}

bool GroundTruth::in_grid(const Eigen::Vector3i& ijk) const {
  return (ijk.array() >= 0).all() && (ijk.array() < dims_.array()).all();
}

Eigen::AlignedBox3d GroundTruth::grid_box() const {
  return {min_index_.cast<double>() * resolution_m_,
          (min_index_ + dims_).cast<double>() * resolution_m_};
}

double GroundTruth::reachable_volume_m3() const {
  return static_cast<double>(reachable_cells_) * resolution_m_ * resolution_m_ * resolution_m_;
}

std::uint8_t GroundTruth::flags(const Eigen::Vector3i& lattice_index) const {
  const Eigen::Vector3i ijk = lattice_index - min_index_;
  return in_grid(ijk) ? flags_[linear(ijk)] : std::uint8_t{0};
}

Eigen::Vector3i GroundTruth::index_of(const Eigen::Vector3d& p) const {
  return detail::lattice_index(p, 1.0 / resolution_m_);
}

Eigen::Vector3d GroundTruth::center(const Eigen::Vector3i& lattice_index) const {
  return (lattice_index.cast<double>() + Eigen::Vector3d::Constant(0.5)) * resolution_m_;
}

template <typename Visit>
void GroundTruth::visit_known(const map::OccupancyMap& map, Visit&& visit) const {
  const octomap::OcTree& tree = map.tree();
  if (std::abs(tree.getResolution() - resolution_m_) > 1e-9 * resolution_m_) {
    throw InvalidArgument("coverage: the map's resolution " + fmt(tree.getResolution()) +
                          " m differs from the world's resolution_m " + fmt(resolution_m_));
  }
  auto key = [](int index) { return static_cast<octomap::key_type>(index + kKeyOffset); };
  const Eigen::Vector3i hi = min_index_ + dims_ - Eigen::Vector3i::Ones();
  const octomap::OcTreeKey kmin(key(min_index_.x()), key(min_index_.y()), key(min_index_.z()));
  const octomap::OcTreeKey kmax(key(hi.x()), key(hi.y()), key(hi.z()));
  // Each leaf, pruned ones included, covers a cube of cells: one walk over the known
  // leaves in the box instead of a tree search per ground-truth cell.
  for (auto it = tree.begin_leafs_bbx(kmin, kmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    const bool occupied = tree.isNodeOccupied(*it);
    const octomap::OcTreeKey k = it.getIndexKey();
    const int size = 1 << (kTreeDepth - static_cast<int>(it.getDepth()));
    const Eigen::Vector3i leaf(k[0] - kKeyOffset, k[1] - kKeyOffset, k[2] - kKeyOffset);
    const Eigen::Vector3i lo = (leaf - min_index_).cwiseMax(0);
    const Eigen::Vector3i up = (leaf + Eigen::Vector3i::Constant(size - 1) - min_index_)
                                   .cwiseMin(dims_ - Eigen::Vector3i::Ones());
    for (int z = lo.z(); z <= up.z(); ++z) {
      for (int y = lo.y(); y <= up.y(); ++y) {
        const std::size_t row = linear({0, y, z});
        for (int x = lo.x(); x <= up.x(); ++x) visit(row + x, occupied);
      }
    }
  }
}

Coverage GroundTruth::coverage(const map::OccupancyMap& map) const {
  Coverage c;
  c.surface_cells = surface_cells_;
  c.free_cells = reachable_cells_;
  visit_known(map, [&](std::size_t i, bool occupied) {
    const std::uint8_t f = flags_[i];
    if (occupied) {
      c.surface_seen += (f & kSurface) ? 1 : 0;
    } else {
      c.free_seen += (f & kReachable) ? 1 : 0;
    }
  });
  c.surface_fraction =
      c.surface_cells == 0 ? 1.0 : static_cast<double>(c.surface_seen) / c.surface_cells;
  c.volume_fraction = c.free_cells == 0 ? 1.0 : static_cast<double>(c.free_seen) / c.free_cells;
  return c;
}

std::size_t GroundTruth::solid_cells_held_free(const map::OccupancyMap& map) const {
  std::size_t n = 0;
  visit_known(map, [&](std::size_t i, bool occupied) {
    if (!occupied && (flags_[i] & kSolid)) ++n;
  });
  return n;
}

std::vector<Eigen::Vector3d> GroundTruth::unseen_surface(const map::OccupancyMap& map) const {
  std::vector<std::uint8_t> seen(flags_.size(), 0);
  visit_known(map, [&](std::size_t i, bool occupied) {
    if (occupied) seen[i] = 1;
  });
  std::vector<Eigen::Vector3d> out;
  for (int z = 0; z < dims_.z(); ++z) {
    for (int y = 0; y < dims_.y(); ++y) {
      for (int x = 0; x < dims_.x(); ++x) {
        const std::size_t i = linear({x, y, z});
        if ((flags_[i] & kSurface) && !seen[i]) {
          out.push_back(center(min_index_ + Eigen::Vector3i(x, y, z)));
        }
      }
    }
  }
  return out;
}

}  // namespace harmex::sim
