// The ScanGraph reader (map::integrate_scan_graph) on one input: integrated into an occupancy
// map or rejected with a harmex::Error. Beams are cut at 5 m, as a sensor's range, so that a
// scan's cost stays bounded by its number of points.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/map/scan_graph.hpp"

namespace harmex::fuzz {

inline Outcome scan_graph(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch().write("scans.graph", data, size);
  return run_reader([&] {
    map::MapParams params;
    params.resolution_m = 0.5;
    map::OccupancyMap map(params);
    const map::ScanGraphStats stats = map::integrate_scan_graph(map, path, 5.0);
    require(stats.scans > 0, "a graph that reads holds a scan");
  });
}

}  // namespace harmex::fuzz
