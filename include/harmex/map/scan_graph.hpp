// Reads OctoMap's ScanGraph files (a sequence of point clouds with their 6-DOF poses, as
// recorded by a laser scanner) and integrates every scan into an OccupancyMap, the same
// way OctoMap's own graph2tree does (graph2tree -discretize where the map's
// MapParams::discretize is set).
#pragma once

#include <string>

#include "harmex/map/occupancy_map.hpp"

namespace harmex::map {

struct ScanGraphStats {
  std::size_t scans = 0;
  std::size_t points = 0;
  IntegrationStats integration;
};

/// Integrates each scan of a binary ScanGraph file (points transformed by the scan's pose,
/// sensor at the pose's translation). Throws IoError / ParseError on a bad file.
ScanGraphStats integrate_scan_graph(OccupancyMap& map, const std::string& path,
                                    double max_range_m = -1.0);

}  // namespace harmex::map
