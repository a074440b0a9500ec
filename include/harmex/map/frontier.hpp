// Frontier voxels (paper section II): free cells with at least one of their 6 neighbours
// unknown (4 in a 2D grid), and which way a cell looks into the unknown. Cells outside the
// grid are walls, never unknown.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "harmex/map/dense_grid.hpp"

namespace harmex::map {

bool is_frontier(const DenseGrid& grid, const CellIndex& c);

/// Every frontier cell, in linear order.
std::vector<CellIndex> frontier_cells(const DenseGrid& grid);

/// Frontier cells grouped into 6-connected clusters (4-connected in 2D), largest first.
std::vector<std::vector<CellIndex>> frontier_clusters(const DenseGrid& grid);

/// The 6 face-neighbour offsets (the first 4 are the in-plane ones used in 2D).
inline const CellIndex kFaceNeighbours[6] = {CellIndex(1, 0, 0), CellIndex(-1, 0, 0),
                                             CellIndex(0, 1, 0), CellIndex(0, -1, 0),
                                             CellIndex(0, 0, 1), CellIndex(0, 0, -1)};
inline int num_face_neighbours(const GridGeometry& grid) { return grid.is_2d() ? 4 : 6; }

/// Unit direction from a cell's centre toward the centroid of its unknown face neighbours
/// (the in-plane ones in 2D), the way to look from it into the unexplored space; where they
/// cancel out (unknown on both sides of an axis and nowhere else), toward the first of them
/// in kFaceNeighbours order, so that a frontier cell always has a direction. nullopt if the
/// cell has no unknown face neighbour.
std::optional<Eigen::Vector3d> unknown_neighbour_direction(const DenseGrid& grid,
                                                           const CellIndex& c);

}  // namespace harmex::map
