// The cells a segment or ray passes through, in order (Amanatides & Woo, "A fast voxel
// traversal algorithm for ray tracing", 1987): the one grid walk that the streamline's
// steps, the path checks and the frontier planner's visibility rays share. It walks the
// unbounded lattice of unit cells in grid units (GridGeometry: cell (i, j, k) spans
// [i, i + 1) x ...), so the caller decides what leaving the grid means. Where the walk
// passes exactly through an edge or a corner of cells, the corner rule says which of the
// cells meeting there it visits.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <limits>

#include "harmex/map/grid_geometry.hpp"

namespace harmex::map {

/// Which cells a walk visits where it crosses two or three faces at once.
enum class CornerRule {
  /// Every cell meeting at the edge or corner, those that the walk only touches there
  /// included (in the order x, y, xy, z, xz, yz, xyz of the faces crossed): a gap of zero
  /// width is no gap. Crossings within GridRay::tie_t of each other count as one.
  kAllCellsAtCorner,
  /// One face at a time, the tie broken by the axis order x, then y, then z: at a corner of
  /// the xy plane the walk steps to the x neighbour, then on to the diagonal cell.
  kOneCell,
};

/// A segment or ray in grid units. The point at parameter t is
/// start + t * direction / cell_length; the walk covers t in [0, t_end).
struct GridRay {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< grid units
  /// Per unit of t, in units of which cell_length make a cell edge.
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  /// A cell edge in direction's units: 1 for a direction in grid units (t from 0 at the
  /// start to 1 at the end of a segment), the cell size for one in metres (t in metres).
  double cell_length = 1.0;
  /// The walk enters no cell at t >= t_end - tie_t: a segment ending on a face stays on its
  /// near side. +infinity: the visitor ends the walk (a ray out to a range).
  double t_end = 1.0;
  /// The walk moves along an axis only where |direction| is at least this (the smallest
  /// positive double by default: along every axis it has a component on).
  double min_direction = std::numeric_limits<double>::denorm_min();
  /// Crossings this close in t are one crossing of an edge or corner (kAllCellsAtCorner),
  /// and a crossing this close to t_end is the end.
  double tie_t = 0.0;
};

/// One cell of a walk.
struct CellVisit {
  CellIndex cell = CellIndex::Zero();
  double t_enter = 0.0;  ///< 0 for the start cell
  /// Where the walk leaves the cell (at most t_end); t_enter for a cell it only touches at
  /// an edge or corner.
  double t_exit = 0.0;
  /// Bit a set: the cell lies across a face normal to axis a from the cell the walk was in
  /// (one bit for kOneCell; several at an edge or corner); 0 for the start cell.
  std::uint8_t crossed = 0;
  /// The lowest axis crossed (-1 for the start cell).
  int axis() const {
    for (int a = 0; a < 3; ++a)
      if (crossed & (1 << a)) return a;
    return -1;
  }
};

namespace detail {

// Per-axis walk state: the next face's t, the t between faces, the step direction.
struct Walk {
  CellIndex cell;
  CellIndex step;
  Eigen::Vector3d t_max;
  Eigen::Vector3d t_delta;
  // The axis of the nearest face, ties to the lowest axis.
  int next_axis() const {
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    return a;
  }
};

Walk start_walk(const GridRay& ray);

template <typename Visitor>
bool walk_one_cell(const GridRay& ray, Walk& w, Visitor& visit) {
  const double end = ray.t_end - ray.tie_t;
  int a = w.next_axis();
  if (!visit(CellVisit{w.cell, 0.0, std::min(ray.t_end, w.t_max[a]), 0})) return false;
  for (;;) {
    const double t = w.t_max[a];
    if (t >= end) return true;
    w.cell[a] += w.step[a];
    w.t_max[a] += w.t_delta[a];
    const auto crossed = static_cast<std::uint8_t>(1 << a);
    a = w.next_axis();
    if (!visit(CellVisit{w.cell, t, std::min(ray.t_end, w.t_max[a]), crossed})) return false;
  }
}

template <typename Visitor>
bool walk_all_cells(const GridRay& ray, Walk& w, Visitor& visit) {
  const double end = ray.t_end - ray.tie_t;
  if (!visit(CellVisit{w.cell, 0.0, std::min(ray.t_end, w.t_max.minCoeff()), 0})) return false;
  for (;;) {
    const double t = w.t_max.minCoeff();
    if (t >= end) return true;
    int axes = 0;
    for (int k = 0; k < 3; ++k)
      if (w.t_max[k] <= t + ray.tie_t) axes |= 1 << k;
    const CellIndex from = w.cell;
    for (int k = 0; k < 3; ++k) {
      if (axes & (1 << k)) {
        w.cell[k] += w.step[k];
        w.t_max[k] += w.t_delta[k];
      }
    }
    const double t_exit = std::min(ray.t_end, w.t_max.minCoeff());
    // Every cell of the little cube between `from` and the next cell, the next cell last.
    for (int sub = 1; sub < 8; ++sub) {
      if ((sub & axes) != sub) continue;
      CellIndex c = from;
      for (int k = 0; k < 3; ++k)
        if (sub & (1 << k)) c[k] += w.step[k];
      const auto crossed = static_cast<std::uint8_t>(sub);
      if (!visit(CellVisit{c, t, sub == axes ? t_exit : t, crossed})) return false;
    }
  }
}

}  // namespace detail

/// Walks the cells the ray passes through, in order of t, from the cell holding its start:
/// visit(const CellVisit&) returns false to stop the walk. Returns true if the walk reached
/// t_end, false if the visitor stopped it. A zero direction visits the start cell alone.
template <typename Visitor>
bool traverse(const GridRay& ray, CornerRule rule, Visitor&& visit) {
  detail::Walk w = detail::start_walk(ray);
  return rule == CornerRule::kOneCell ? detail::walk_one_cell(ray, w, visit)
                                      : detail::walk_all_cells(ray, w, visit);
}

/// The segment a -> b (world points) as a ray in the plane units of `grid` (a 2D grid's
/// walk stays in its one layer whatever the points' heights), t from 0 at a to 1 at b.
GridRay segment_ray(const GridGeometry& grid, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace harmex::map
