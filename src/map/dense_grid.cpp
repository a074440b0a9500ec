#include "harmex/map/dense_grid.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::map {

DenseGrid::DenseGrid(const Eigen::Vector3i& dims, const Eigen::Vector3d& origin_m, double cell_m,
                     CellState fill)
    : GridGeometry(dims, origin_m, cell_m), cells_(size(), fill) {}

std::size_t DenseGrid::count(CellState s) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), s));
}

void GridParams::validate() const {
  if (coarsen_levels < 0 || coarsen_levels > 8) {
    throw InvalidArgument("grid: coarsen_levels must be in 0..8, got " +
                          std::to_string(coarsen_levels));
  }
  if (bounds) {
    if (!bounds->min().allFinite() || !bounds->max().allFinite()) {
      throw InvalidArgument("grid: bounds have a NaN or infinite corner");
    }
    if ((bounds->max().array() <= bounds->min().array()).any()) {
      throw InvalidArgument("grid: bounds are empty or inverted (max must exceed min)");
    }
  }
}

namespace {

// Grid cells follow OctoMap's key lattice: at coarsening k, cell j spans keys
// [j*2^k, (j+1)*2^k), i.e. metres [(j*2^k - kCenter) * res, ...). Working in keys keeps the
// extraction exact (no floating-point snapping of pruned leaves).
constexpr int kTreeDepth = 16;

struct KeyBox {
  Eigen::Vector3i lo;  // coarse key of the first cell
  Eigen::Vector3i hi;  // coarse key of the last cell (inclusive)
};

int coarse_key(const octomap::OcTree& tree, double coord, int levels, bool upper) {
  // For the upper edge of a box, a coordinate exactly on a cell face belongs below it.
  const double res = tree.getResolution();
  const int center = static_cast<int>(tree.coordToKey(0.0));
  double k = std::floor(coord / res);
  if (upper && std::abs(coord / res - std::round(coord / res)) < 1e-6) {
    k = std::round(coord / res) - 1.0;
  }
  k += center;
  k = std::clamp(k, 0.0, 65535.0);
  return static_cast<int>(k) >> levels;
}

DenseGrid extract(const OccupancyMap& map, const Eigen::AlignedBox3d& box, int levels,
                  bool single_slice) {
  const octomap::OcTree& tree = map.tree();
  const double res = tree.getResolution();
  const int center = static_cast<int>(tree.coordToKey(0.0));
  KeyBox kb;
  for (int a = 0; a < 3; ++a) {
    kb.lo[a] = coarse_key(tree, box.min()[a], levels, false);
    kb.hi[a] = coarse_key(tree, box.max()[a], levels, true);
  }
  if (single_slice) kb.hi.z() = kb.lo.z();
  if ((kb.hi.array() < kb.lo.array()).any()) {
    throw InvalidArgument("grid: bounds hold no cell at this resolution");
  }
  const Eigen::Vector3i dims = kb.hi - kb.lo + Eigen::Vector3i::Ones();
  const double cell = res * (1 << levels);
  const Eigen::Vector3d origin = ((kb.lo * (1 << levels)).array() - center).cast<double>() * res;
  DenseGrid grid(dims, origin, cell, CellState::kUnknown);

  // The bbx iterator in keys: the first and last leaf key the grid covers.
  octomap::OcTreeKey kmin, kmax;
  for (int a = 0; a < 3; ++a) {
    kmin[a] = static_cast<octomap::key_type>(kb.lo[a] << levels);
    kmax[a] = static_cast<octomap::key_type>(std::min(((kb.hi[a] + 1) << levels) - 1, 65535));
  }
  const unsigned max_depth = kTreeDepth - levels;

  // Leaves at depth <= max_depth (inner nodes at max_depth hold the max of their children,
  // OctoMap's default, so occupied wins). Occupied is applied last so that it wins over free
  // where a pruned free leaf and an occupied one would both touch a coarse cell.
  for (int pass = 0; pass < 2; ++pass) {
    for (auto it = tree.begin_leafs_bbx(kmin, kmax, static_cast<unsigned char>(max_depth)),
              end = tree.end_leafs_bbx();
         it != end; ++it) {
      const bool occupied = tree.isNodeOccupied(*it);
      if (occupied != (pass == 1)) continue;
      const int span_keys = 1 << (kTreeDepth - static_cast<int>(it.getDepth()));
      const octomap::OcTreeKey key = it.getIndexKey();  // lowest key of the node
      Eigen::Vector3i lo, hi;
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::max(static_cast<int>(key[a]) >> levels, kb.lo[a]);
        hi[a] = std::min((static_cast<int>(key[a]) + span_keys - 1) >> levels, kb.hi[a]);
      }
      const CellState s = occupied ? CellState::kOccupied : CellState::kFree;
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int x = lo.x(); x <= hi.x(); ++x)
            grid.set(CellIndex(x - kb.lo.x(), y - kb.lo.y(), z - kb.lo.z()), s);
    }
  }
  return grid;
}

Eigen::AlignedBox3d choose_box(const OccupancyMap& map, const GridParams& params) {
  Eigen::Vector3d kmin, kmax;
  const bool known = map.known_bounds(kmin, kmax);
  if (!params.bounds) {
    if (!known) throw InvalidArgument("grid: the map is empty and no bounds were given");
    return {kmin, kmax};
  }
  Eigen::AlignedBox3d box = *params.bounds;
  if (params.clamp_to_known && known) {
    box = box.intersection(Eigen::AlignedBox3d(kmin, kmax));
    if (box.isEmpty()) throw InvalidArgument("grid: bounds do not overlap the map");
  }
  return box;
}

}  // namespace

DenseGrid extract_grid(const OccupancyMap& map, const GridParams& params) {
  params.validate();
  return extract(map, choose_box(map, params), params.coarsen_levels, false);
}

DenseGrid extract_slice(const OccupancyMap& map, double z_m, const GridParams& params) {
  params.validate();
  if (!std::isfinite(z_m)) throw InvalidArgument("grid: slice height is NaN");
  Eigen::AlignedBox3d box = choose_box(map, params);
  if (z_m < box.min().z() || z_m > box.max().z()) {
    throw InvalidArgument("grid: slice height " + std::to_string(z_m) + " is outside the box");
  }
  box.min().z() = z_m;
  box.max().z() = z_m;
  return extract(map, box, params.coarsen_levels, true);
}

}  // namespace harmex::map
