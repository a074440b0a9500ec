// What the loop keeps of each scan for replaying the run (harmex view): the cells of the map
// that turned occupied or stopped being occupied, and the frontier cells that appeared or
// went, as changes from the scan before. Replaying the records in order gives the map's
// occupied cells and the planning grid's frontier cells as they were after any scan.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace harmex::explore {

/// A cell of the map's lattice: cell (i, j, k) spans [i, i + 1) x [j, j + 1) x [k, k + 1)
/// times the map resolution, in world coordinates (OctoMap's key minus its centre key).
using LatticeKey = Eigen::Vector3i;

/// One scan: what changed after its Integrate (the map) and Boundaries (the frontier).
/// Each list is in (z, y, x) order and holds each cell once.
struct ScanRecord {
  int scan = 0;                              ///< 1-based, as in the trace
  std::size_t path_index = 0;                ///< the scan's pose in ExplorationResult::path
  std::vector<LatticeKey> occupied_added;    ///< occupied now, not after the scan before
  std::vector<LatticeKey> occupied_removed;  ///< occupied after the scan before, not now
  std::vector<LatticeKey> frontier_added;    ///< frontier cells of this scan's planning grid
                                             ///< that were not at the scan before
  std::vector<LatticeKey> frontier_removed;  ///< frontier cells of the scan before, not now
};

/// The records of a run (ExplorerParams::record_scans) with what it takes to draw them.
struct ScanRecording {
  double resolution_m = 0.0;
  /// The lattice cells recorded: those of the exploration bounds (a map cell outside them
  /// is left out). lattice_min is the first cell, lattice_dims the counts per axis.
  LatticeKey lattice_min = LatticeKey::Zero();
  Eigen::Vector3i lattice_dims = Eigen::Vector3i::Zero();
  /// The camera, for drawing its view: full horizontal and vertical field of view and range.
  double hfov_deg = 0.0;
  double vfov_deg = 0.0;
  double max_range_m = 0.0;
  std::vector<ScanRecord> scans;  ///< one per scan, in order (empty when not recorded)
};

}  // namespace harmex::explore
