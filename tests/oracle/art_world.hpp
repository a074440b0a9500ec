// Worlds for the oracle tests drawn as character maps, one per z layer: '#' is a solid cell,
// anything else free; character x of line y of layer z is cell (x, y, z), spanning
// [x, x + 1) * res per axis. Solid runs along x become one box each.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "harmex/sim/world_spec.hpp"

namespace harmex::oracle::testing {

using Layer = std::vector<std::string>;

inline sim::WorldSpec art_world(const std::vector<Layer>& layers, const Eigen::Vector3i& start,
                                double res = 0.2) {
  sim::WorldSpec spec;
  spec.name = "art";
  spec.resolution_m = res;
  const int nz = static_cast<int>(layers.size());
  const int ny = static_cast<int>(layers.front().size());
  const int nx = static_cast<int>(layers.front().front().size());
  spec.bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), res * Eigen::Vector3d(nx, ny, nz));
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      const std::string& row = layers[z][y];
      for (int x = 0; x < nx;) {
        if (row[x] != '#') {
          ++x;
          continue;
        }
        int end = x;
        while (end < nx && row[end] == '#') ++end;
        spec.solids.push_back(sim::BoxSolid{Eigen::AlignedBox3d(
            res * Eigen::Vector3d(x, y, z), res * Eigen::Vector3d(end, y + 1, z + 1))});
        x = end;
      }
    }
  }
  spec.start.position = res * (start.cast<double>() + Eigen::Vector3d::Constant(0.5));
  return spec;
}

/// `n` copies of a layer.
inline std::vector<Layer> repeat(const Layer& layer, int n) {
  return std::vector<Layer>(static_cast<std::size_t>(n), layer);
}

/// A layer of the given size, all solid.
inline Layer solid_layer(int nx, int ny) {
  return Layer(static_cast<std::size_t>(ny), std::string(static_cast<std::size_t>(nx), '#'));
}

/// The straight closed corridor: inside x 1..11, y 1..3, z 1..3 (2.2 x 0.6 x 0.6 m at
/// 0.2 m), so the cells clear of the walls by one cell are x 2..10 on the axis y = z = 2.
inline sim::WorldSpec corridor() {
  const Layer inside = {
      "#############", "#...........#", "#...........#", "#...........#", "#############",
  };
  std::vector<Layer> layers{solid_layer(13, 5)};
  for (const Layer& l : repeat(inside, 3)) layers.push_back(l);
  layers.push_back(solid_layer(13, 5));
  return art_world(layers, {2, 2, 2});
}

/// Two rooms in an L: room A inside x 1..6, y 1..3; room B inside x 5..7, y 5..7; both
/// z 1..3; one door cell (5, 4, 2) between them. Clear of the walls by one cell: A's axis
/// y = z = 2, x 2..5, and B's centre (6, 6, 2) only.
inline sim::WorldSpec l_rooms() {
  const Layer room = {
      "#########",  //
      "#......##",  //
      "#......##",  //
      "#......##",  //
      "#########",  //
      "#####...#",  //
      "#####...#",  //
      "#####...#",  //
      "#########",
  };
  Layer door = room;
  door[4][5] = '.';
  return art_world({solid_layer(9, 9), room, door, room, solid_layer(9, 9)}, {2, 2, 2});
}

}  // namespace harmex::oracle::testing
