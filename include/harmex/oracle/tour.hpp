// The offline oracle's tour (design/exploration-planners.md, "An offline oracle for a known
// world"): the shortest open path from the start through every chosen view, over geodesic
// distances in the true free space, by nearest-neighbour construction improved with 2-opt
// and Or-opt moves, with the minimum spanning tree over the start and the views as a lower
// bound (an open path through them is a spanning tree).
//
// Geodesic distances are grid shortest paths between cell centres with the moves the
// explorer's own planners take (plan::can_step: the 26 neighbours, 8 in 2D, at 1, sqrt(2),
// sqrt(3) cells, no corner cut; or the 6 face neighbours), so the explorer's straight
// segments between cells are measured the same way.
#pragma once

#include <cstddef>
#include <vector>

#include "harmex/map/dense_grid.hpp"
#include "harmex/sim/ground_truth.hpp"

namespace harmex::oracle {

struct TourParams {
  /// 26-connected moves (8 in 2D) if true; only the 6 (4) face neighbours if false.
  bool diagonal_moves = true;
  /// Throws InvalidArgument naming the field (nothing can be wrong today).
  void validate() const;
};

/// The truth's grid with its reachable cells free and every other cell occupied.
map::DenseGrid free_space_grid(const sim::GroundTruth& truth);

/// Shortest path lengths (m) between every pair of `cells` (indices of `grid`, each free),
/// one Dijkstra from each; +inf where none connects them.
std::vector<std::vector<double>> geodesic_distances(const map::DenseGrid& grid,
                                                    const std::vector<map::CellIndex>& cells,
                                                    const TourParams& params);

/// An open tour over a symmetric distance matrix, node 0 the start.
struct OpenTour {
  std::vector<std::size_t> order;  ///< 0 first, every node once
  double length = 0.0;
  double nearest_neighbour_length = 0.0;  ///< before the improvement
  double lower_bound = 0.0;               ///< the minimum spanning tree's weight
  int improving_moves = 0;                ///< 2-opt and Or-opt moves applied
};

/// Nearest neighbour from node 0 (ties to the lower index), then 2-opt (reversing a stretch)
/// and Or-opt (moving a run of 1-3 nodes elsewhere, either way round) until no move
/// shortens the tour by more than 1e-9; deterministic. Throws InvalidArgument for a matrix
/// that is not square, has a negative or NaN entry, or an infinite one.
OpenTour solve_open_tour(const std::vector<std::vector<double>>& d);

/// The minimum spanning tree's weight over the matrix (Prim).
double spanning_tree_weight(const std::vector<std::vector<double>>& d);

}  // namespace harmex::oracle
