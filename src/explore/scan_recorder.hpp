// Builds the loop's ScanRecords (harmex/explore/scan_record.hpp): the map's occupied cells
// from OctoMap's change detection (each scan costs the cells it changed, not the map), the
// frontier as the difference of two sorted lists.
#pragma once

#include <cstdint>
#include <vector>

#include "harmex/core/camera.hpp"
#include "harmex/explore/scan_record.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/map/occupancy_map.hpp"

namespace harmex::explore {

class ScanRecorder {
 public:
  /// Records over the lattice cells of `bounds` at the map's resolution (the cells the
  /// planning grid holds; written into `recording` with the camera's view) and turns on
  /// change detection in `map`, which must be empty so that every cell it comes to hold is
  /// reported.
  ScanRecorder(map::OccupancyMap& map, const Eigen::AlignedBox3d& bounds,
               const PinholeIntrinsics& intrinsics, double max_range_m, ScanRecording& recording);

  /// Appends the record of a scan to `recording`: the map's changes since the last record
  /// and the change in `frontier` (cells of `grid`). Clears the map's list of changes.
  void record(int scan, std::size_t path_index, map::OccupancyMap& map, const map::DenseGrid& grid,
              const std::vector<map::CellIndex>& frontier, ScanRecording& recording);

 private:
  /// The linear index of a lattice cell in the recorded box; -1 outside it.
  std::int64_t linear(const LatticeKey& k) const;
  std::vector<LatticeKey> keys_of(const std::vector<std::int64_t>& linear) const;

  LatticeKey min_ = LatticeKey::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  double resolution_m_ = 0.0;
  std::vector<std::uint8_t> occupied_;  ///< per recorded cell, after the last record
  std::vector<std::int64_t> frontier_;  ///< the last record's frontier, sorted
};

}  // namespace harmex::explore
