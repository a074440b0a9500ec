// Geodesic distances over the free cells, with A*'s moves (astar.hpp: 26 neighbours, 8 in
// 2D, Euclidean step costs, no corner cutting, the seed cells never tested): the costs the
// frontier-tour planner orders its clusters by, and the distances by which the gain field's
// large-kappa limit is checked (Varadhan: -log(phi) / kappa -> the geodesic distance).
//
// - geodesic_field: one multi-source Dijkstra; every reached cell gets its distance to the
//   nearest seed and that seed's label (the labels' Voronoi regions).
// - nearest_in_groups: one Dijkstra from a cell to the nearest cell of every group.
// - region_distances: from a labelled field, the shortest path between each pair of
//   adjacent regions that stays in the two (Mehlhorn's Voronoi graph, Inf. Proc. Letters
//   1988), and the shortest chains over that graph (Floyd-Warshall): exact for a pair whose
//   shortest path stays in their two regions, otherwise the best chain through the regions
//   between, each link a real path (the traversal of an intermediate region's own seeds is
//   not counted). One Dijkstra for all pairs instead of one per seed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "harmex/map/dense_grid.hpp"
#include "harmex/plan/astar.hpp"

namespace harmex::plan {

struct GeodesicSeed {
  map::CellIndex cell = map::CellIndex::Zero();
  int label = 0;  ///< >= 0
};

struct GeodesicField {
  std::vector<double> distance_m;  ///< per cell (grid.linear); +inf where not reached
  std::vector<int> label;          ///< the nearest seed's label; -1 where not reached
  std::uint64_t expansions = 0;    ///< cells settled
};

/// Multi-source Dijkstra from the seeds (distance 0 each; ties to the lower label). Throws
/// InvalidArgument for a seed outside the grid or a negative label.
GeodesicField geodesic_field(const map::DenseGrid& grid, const std::vector<GeodesicSeed>& seeds);

struct GroupDistances {
  std::vector<double> distance_m;       ///< per group; +inf if none of its cells is reached
  std::vector<map::CellIndex> nearest;  ///< the group's nearest cell (where reached)
  std::uint64_t expansions = 0;
};

/// Dijkstra from start, stopping once every group (cells with group[i] = g, 0 <= g <
/// groups) has had a cell settled. Throws InvalidArgument for a start outside the grid or a
/// group array of the wrong size.
GroupDistances nearest_in_groups(const map::DenseGrid& grid, const map::CellIndex& start,
                                 const std::vector<int>& group, int groups);

/// The distances between the labels 0..labels-1 of a geodesic_field (see the header
/// comment); +inf between labels no chain joins, 0 on the diagonal. Symmetric.
Eigen::MatrixXd region_distances(const map::DenseGrid& grid, const GeodesicField& field,
                                 int labels);

/// The shortest path (plan::nearest_path) from start to the nearest of `cells`.
AStarResult path_to_cells(const map::DenseGrid& grid, const map::CellIndex& start,
                          const std::vector<map::CellIndex>& cells);

}  // namespace harmex::plan
