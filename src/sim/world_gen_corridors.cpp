// Corridors: a building wing, a corridor along its length with a row of rooms on each side
// (one side if the wing is too narrow for two), each room entered through a door from the
// corridor and some joined to the next room by another.
#include <algorithm>

#include "sim/world_gen_layouts.hpp"

namespace harmex::sim::detail {

namespace {

constexpr double kWingLengthMin_m = 11.0, kWingLengthMax_m = 13.0;
constexpr double kWingWidthMin_m = 8.0, kWingWidthMax_m = 10.0;
constexpr double kCorridorMin_m = 1.4, kCorridorMax_m = 2.0;
constexpr double kRoomDepthMin_m = 2.0;
constexpr double kRoomWidthMin_m = 2.4, kRoomWidthMax_m = 4.0;
constexpr double kConnectingDoor = 0.3;  // chance of a door between neighbouring rooms

/// A row of rooms in y range [y0, y1) along x in [1, nx - 1), 1-cell walls between them, the
/// corridor wall at corridor_wall. Each room gets a door in that wall.
void paint_row(CellGrid& grid, const Cells& cells, Rng& rng, int y0, int y1, int corridor_wall,
               int z0, int z1) {
  const int nx = grid.dims().x();
  const int min_w = cells.of(kRoomWidthMin_m), max_w = cells.of(kRoomWidthMax_m);
  const int door_w = cells.of(kDoorWidth_m), door_h = cells.of(kDoorHeight_m);
  grid.fill({{1, corridor_wall, z0}, {nx - 1, corridor_wall + 1, z1}}, true);
  int x = 1;
  while (true) {
    const int left = nx - 1 - x;
    const int w =
        left < 2 * min_w + 1 ? left : uniform_int(rng, min_w, std::min(max_w, left - 1 - min_w));
    // The room's door to the corridor.
    const int q = uniform_int(rng, x, x + w - std::min(door_w, w));
    grid.fill({{q, corridor_wall, z0},
               {q + std::min(door_w, w), corridor_wall + 1, std::min(z1, z0 + door_h)}},
              false);
    if (w == left) break;
    if (chance(rng, kConnectingDoor)) {
      wall_with_door(grid, 0, x + w, y0, y1, z0, z1, door_w, door_h, rng);
    } else {
      grid.fill({{x + w, y0, z0}, {x + w + 1, y1, z1}}, true);
    }
    x += w + 1;
  }
}

}  // namespace

Layout paint_corridors(const WorldGenParams& params, const Cells& cells, Rng& rng) {
  const int nx = cells.axis(params.size_m.x(), kWingLengthMin_m, kWingLengthMax_m, rng);
  const int ny = cells.axis(params.size_m.y(), kWingWidthMin_m, kWingWidthMax_m, rng);
  const int nz = one_storey_cells(params.size_m.z(), cells, rng);
  const int corridor = cells.draw(rng, kCorridorMin_m, kCorridorMax_m);
  const int depth = cells.of(kRoomDepthMin_m);
  Layout layout{CellGrid({nx, ny, nz}), true, {}};
  CellGrid& grid = layout.grid;
  grid.fill_envelope(true);
  const int z0 = 1, z1 = nz - 1;
  const int inside = ny - 2;  // y in [1, ny - 1)
  if (inside >= corridor + 2 + 2 * depth) {
    // Rooms, wall, corridor, wall, rooms; the corridor's place drawn.
    const int south = uniform_int(rng, depth, inside - corridor - 2 - depth);
    const int wall_s = 1 + south, wall_n = wall_s + 1 + corridor;
    paint_row(grid, cells, rng, 1, wall_s, wall_s, z0, z1);
    paint_row(grid, cells, rng, wall_n + 1, ny - 1, wall_n, z0, z1);
  } else if (inside >= corridor + 1 + depth) {
    const int wall = 1 + corridor;
    paint_row(grid, cells, rng, wall + 1, ny - 1, wall, z0, z1);
  }  // else: the corridor alone
  return layout;
}

}  // namespace harmex::sim::detail
