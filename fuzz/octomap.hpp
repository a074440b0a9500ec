// The OctoMap reader (map::OccupancyMap::load, .bt and .ot) and what `harmex field` does next
// with a map (map::extract_grid over its known bounds) on one input: accepted or rejected
// with a harmex::Error. Inputs that start like an .ot file ("# Octomap OcTree file") are read
// from a .ot path, all others from a .bt path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_input.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/map/occupancy_map.hpp"

namespace harmex::fuzz {

inline Outcome octomap(const std::uint8_t* data, std::size_t size) {
  static constexpr char kOtHeader[] = "# Octomap OcTree file";
  const bool ot =
      size >= sizeof(kOtHeader) - 1 && std::memcmp(data, kOtHeader, sizeof(kOtHeader) - 1) == 0;
  const std::string path = scratch().write(ot ? "map.ot" : "map.bt", data, size);
  return run_reader([&] {
    const map::OccupancyMap map = map::OccupancyMap::load(path);
    require(map.resolution_m() > 0.0, "a map that reads has a positive resolution");
    const map::DenseGrid grid = map::extract_grid(map);
    require(grid.cells().size() == grid.count(map::CellState::kUnknown) +
                                       grid.count(map::CellState::kFree) +
                                       grid.count(map::CellState::kOccupied),
            "every cell of the grid is unknown, free or occupied");
  });
}

}  // namespace harmex::fuzz
