// Frontier clusters for the planners that choose among places rather than cells (gain-field,
// frontier-tour): the reachable frontier cells (paper section II: free cells with an unknown
// face neighbour) grouped into 26-connected components (8 in 2D, as FUEL grows them, Zhou et
// al. RA-L 2021; face connectivity would break a diagonal frontier edge into single cells),
// each split at its centroid across its principal axis until its extent along that axis fits
// max_extent_m, so that one cluster is a place a view or two can clear.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "harmex/map/dense_grid.hpp"

namespace harmex::plan {

struct FrontierClusterParams {
  /// A cluster longer than this along its principal axis (centre to centre plus a cell) is
  /// split; FUEL's ~2 m. > 0.
  double max_extent_m = 2.0;
  /// Throws InvalidArgument naming the field.
  void validate() const;
};

struct FrontierCluster {
  std::vector<map::CellIndex> cells;  ///< in linear order
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
  std::size_t size() const { return cells.size(); }
};

/// The clusters of the cells whose mask entry (grid.linear) is non-zero, largest first, ties
/// by their first cell's linear index (deterministic). Throws InvalidArgument for bad params
/// or a mask of the wrong size.
std::vector<FrontierCluster> cluster_frontier(const map::DenseGrid& grid,
                                              const std::vector<std::uint8_t>& mask,
                                              const FrontierClusterParams& params = {});

/// The cluster of each cell (grid.linear): its index in `clusters`, -1 elsewhere.
std::vector<int> cluster_labels(const map::DenseGrid& grid,
                                const std::vector<FrontierCluster>& clusters);

/// The view at a goal cell of a cluster: the mean of plan::into_unknown over the cluster's
/// cells within look_radius_cells of the goal, if that stays within max_offset_deg of the
/// goal's own unknown side (so the goal stays in view and is cleared), else the goal's own
/// (NearestFrontierPlanner::view_direction's rule, on this cluster). Unit.
Eigen::Vector3d cluster_view_direction(const map::DenseGrid& grid, const FrontierCluster& cluster,
                                       const map::CellIndex& goal, int look_radius_cells = 5,
                                       double max_offset_deg = 20.0);

}  // namespace harmex::plan
