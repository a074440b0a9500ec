// Hall: one big room with a regular grid of pillars and furniture-sized boxes (tables,
// shelves, crates) standing apart on the floor, so the free space stays one piece and every
// face can be seen from somewhere.
#include <algorithm>

#include "sim/world_gen_layouts.hpp"

namespace harmex::sim::detail {

namespace {

constexpr double kHallMin_m = 10.0, kHallMax_m = 12.0;
constexpr double kPillarMin_m = 0.4, kPillarMax_m = 0.6;
constexpr double kPillarSpacingMin_m = 2.4, kPillarSpacingMax_m = 3.6;
constexpr double kPillarMargin_m = 1.2;  // from the walls
constexpr double kGap_m = 0.6;           // between pieces of furniture, pillars and walls
constexpr int kFurnitureMin = 6, kFurnitureMax = 12;
constexpr double kHeadroom_m = 0.6;  // at least this above any piece of furniture

/// Pillar positions along one axis of n cells: the grid centred between the walls.
std::vector<int> pillar_row(int n, int side, int spacing, int margin) {
  const int room = n - 2 - 2 * margin - side;
  if (room < 0) return {};
  const int count = room / spacing + 1;
  const int first = 1 + margin + (room - (count - 1) * spacing) / 2;
  std::vector<int> out;
  for (int i = 0; i < count; ++i) out.push_back(first + i * spacing);
  return out;
}

/// A drawn piece of furniture: footprint (w x d, maybe turned) and height, in cells.
struct Piece {
  int w = 1, d = 1, h = 1;
};

Piece draw_piece(const Cells& cells, Rng& rng, int free_height) {
  Piece p;
  switch (uniform_int(rng, 0, 2)) {
    case 0:  // a table
      p = {cells.draw(rng, 1.0, 2.0), cells.draw(rng, 0.6, 1.0), cells.of(0.8)};
      break;
    case 1:  // a shelf
      p = {cells.of(0.4), cells.draw(rng, 1.2, 2.0), cells.draw(rng, 1.6, 2.0)};
      break;
    default: {  // a crate
      const int s = cells.draw(rng, 0.4, 1.0);
      p = {s, s, s};
    }
  }
  if (chance(rng, 0.5)) std::swap(p.w, p.d);
  p.h = std::max(1, std::min(p.h, free_height - cells.of(kHeadroom_m)));
  return p;
}

}  // namespace

Layout paint_hall(const WorldGenParams& params, const Cells& cells, Rng& rng) {
  const int nx = cells.axis(params.size_m.x(), kHallMin_m, kHallMax_m, rng);
  const int ny = cells.axis(params.size_m.y(), kHallMin_m, kHallMax_m, rng);
  const int nz = one_storey_cells(params.size_m.z(), cells, rng);
  Layout layout{CellGrid({nx, ny, nz}), true, {}};
  CellGrid& grid = layout.grid;
  grid.fill_envelope(true);
  const int z0 = 1, z1 = nz - 1;
  FloorPlan plan({1, 1, nx - 1, ny - 1});

  const int side = cells.draw(rng, kPillarMin_m, kPillarMax_m);
  const int spacing = cells.draw(rng, kPillarSpacingMin_m, kPillarSpacingMax_m);
  const int margin = cells.of(kPillarMargin_m);
  for (int x : pillar_row(nx, side, spacing, margin)) {
    for (int y : pillar_row(ny, side, spacing, margin)) {
      const Rect r{x, y, x + side, y + side};
      grid.fill(column(r, z0, z1), true);
      plan.take(r);
    }
  }
  const int gap = cells.of(kGap_m);
  const int pieces = scaled_count(rng, kFurnitureMin, kFurnitureMax, nx, ny, cells);
  for (int i = 0; i < pieces; ++i) {
    const Piece p = draw_piece(cells, rng, z1 - z0);
    Rect r;
    if (plan.place(p.w, p.d, gap, 20, rng, r)) grid.fill(column(r, z0, z0 + p.h), true);
  }
  return layout;
}

}  // namespace harmex::sim::detail
