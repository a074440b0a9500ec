// Outdoor: buildings and objects on flat solid ground under an open sky. Some buildings are
// hollow with an open door and an interior to explore; the objects are crates, low walls,
// cars and trees (a crown over a trunk: a face seen only from below). Nothing closes the
// sides or the top: the bounds end the world there.
#include <algorithm>

#include "sim/world_gen_layouts.hpp"

namespace harmex::sim::detail {

namespace {

constexpr double kSky_m = 5.0;        // the default height: ground and the air above it
constexpr double kBackdrop_m = 10.0;  // twice the camera's default range
constexpr double kBuildingMin_m = 2.4, kBuildingMax_m = 4.0;
constexpr double kBuildingHeightMin_m = 2.4, kBuildingHeightMax_m = 3.0;
constexpr int kBuildingsMin = 2, kBuildingsMax = 4;
constexpr double kHollow = 0.6;         // chance a building has a door and an interior
constexpr double kInteriorMin_m = 1.6;  // free height inside a hollow building
constexpr double kBuildingGap_m = 1.2;  // between buildings, and to the bounds' sides
constexpr int kObjectsMin = 4, kObjectsMax = 10;
constexpr double kObjectGap_m = 0.6;
constexpr double kAirAbove_m = 1.6;  // free above every roof and object, to see its top

/// Paints a building standing on the ground (layer 0) with its footprint r, h layers high;
/// hollow ones get 1-cell walls and roof and a door in a drawn side.
void paint_building(CellGrid& grid, const Cells& cells, Rng& rng, const Rect& r, int h,
                    bool hollow) {
  grid.fill(column(r, 1, 1 + h), true);
  if (!hollow) return;
  grid.fill(column(r.grown(-1), 1, h), false);
  const int side = uniform_int(rng, 0, 3);  // -x, +x, -y, +y
  const int normal = side / 2;
  const int at = normal == 0 ? (side == 0 ? r.x0 : r.x1 - 1) : (side == 2 ? r.y0 : r.y1 - 1);
  const int lo = (normal == 0 ? r.y0 : r.x0) + 1, hi = (normal == 0 ? r.y1 : r.x1) - 1;
  const int width = std::min(cells.of(kDoorWidth_m), hi - lo);
  const int first = uniform_int(rng, lo, hi - width);
  CellBox door;
  door.lo[normal] = at;
  door.hi[normal] = at + 1;
  door.lo[1 - normal] = first;
  door.hi[1 - normal] = first + width;
  door.lo.z() = 1;
  door.hi.z() = std::min(h, 1 + cells.of(kDoorHeight_m));
  grid.fill(door, false);
}

/// One object on the ground at a drawn place, if one fits; `top` caps its height (layers).
void place_object(CellGrid& grid, const Cells& cells, Rng& rng, FloorPlan& plan, int top) {
  const int gap = cells.of(kObjectGap_m);
  Rect r;
  switch (uniform_int(rng, 0, 3)) {
    case 0: {  // a crate
      const int s = cells.draw(rng, 0.4, 1.0);
      if (plan.place(s, s, gap, 20, rng, r)) grid.fill(column(r, 1, std::min(top, 1 + s)), true);
      break;
    }
    case 1: {  // a low wall
      int w = cells.of(0.2), d = cells.draw(rng, 1.6, 3.0);
      const int h = cells.draw(rng, 0.8, 1.2);
      if (chance(rng, 0.5)) std::swap(w, d);
      if (plan.place(w, d, gap, 20, rng, r)) grid.fill(column(r, 1, std::min(top, 1 + h)), true);
      break;
    }
    case 2: {  // a car
      int w = cells.of(1.6), d = cells.draw(rng, 3.0, 3.6);
      if (chance(rng, 0.5)) std::swap(w, d);
      if (plan.place(w, d, gap, 20, rng, r)) {
        grid.fill(column(r, 1, std::min(top, 1 + cells.of(1.4))), true);
      }
      break;
    }
    default: {  // a tree: the crown's footprint is the one kept apart
      const int crown = cells.draw(rng, 1.0, 1.6), trunk = cells.draw(rng, 0.2, 0.4);
      const int trunk_h = cells.draw(rng, 1.6, 2.0), crown_h = cells.draw(rng, 0.6, 1.0);
      // A tree too tall for the air is left out: a crown squeezed lower would leave a slot
      // under it that the camera cannot enter.
      if (1 + trunk_h + crown_h > top || !plan.place(crown, crown, gap, 20, rng, r)) break;
      const int t0 = (crown - trunk) / 2;
      const Rect t{r.x0 + t0, r.y0 + t0, r.x0 + t0 + trunk, r.y0 + t0 + trunk};
      const int crown_z0 = 1 + trunk_h;
      grid.fill(column(t, 1, crown_z0), true);
      grid.fill(column(r, crown_z0, crown_z0 + crown_h), true);
    }
  }
}

/// The ground beyond the bounds out to `m` cells, and a shell (walls and a sky) there. The
/// simulated camera reports no depth for a ray that hits nothing, and such a ray clears no
/// free space; ending every ray on something (beyond the camera's range, so it is never
/// seen as a surface, only clears the free space up to the range) lets open sky be seen
/// free, as a depth sensor's out-of-range return does.
std::vector<CellBox> backdrop(const Eigen::Vector3i& d, int m) {
  const int x0 = -m, y0 = -m, x1 = d.x() + m, y1 = d.y() + m, top = d.z() + m;
  return {
      {{x0, y0, 0}, {x1, 0, 1}},                           // the ground south of the bounds
      {{x0, d.y(), 0}, {x1, y1, 1}},                       // north
      {{x0, 0, 0}, {0, d.y(), 1}},                         // west
      {{d.x(), 0, 0}, {x1, d.y(), 1}},                     // east
      {{x0 - 1, y0 - 1, 0}, {x0, y1 + 1, top}},            // the shell's west wall
      {{x1, y0 - 1, 0}, {x1 + 1, y1 + 1, top}},            // east
      {{x0, y0 - 1, 0}, {x1, y0, top}},                    // south
      {{x0, y1, 0}, {x1, y1 + 1, top}},                    // north
      {{x0 - 1, y0 - 1, top}, {x1 + 1, y1 + 1, top + 1}},  // the sky
  };
}

}  // namespace

Layout paint_outdoor(const WorldGenParams& params, const Cells& cells, Rng& rng) {
  const int nx = cells.axis(params.size_m.x(), kFootprintMin_m, kFootprintMax_m, rng);
  const int ny = cells.axis(params.size_m.y(), kFootprintMin_m, kFootprintMax_m, rng);
  const int nz = params.size_m.z() > 0.0 ? cells.of(params.size_m.z()) : cells.of(kSky_m);
  Layout layout{CellGrid({nx, ny, nz}), false, backdrop({nx, ny, nz}, cells.of(kBackdrop_m))};
  CellGrid& grid = layout.grid;
  grid.fill({{0, 0, 0}, {nx, ny, 1}}, true);                // the ground
  const int top = std::max(2, nz - cells.of(kAirAbove_m));  // objects end below this layer
  FloorPlan plan({0, 0, nx, ny});

  const int buildings = scaled_count(rng, kBuildingsMin, kBuildingsMax, nx, ny, cells);
  for (int i = 0; i < buildings; ++i) {
    const int w = cells.draw(rng, kBuildingMin_m, kBuildingMax_m);
    const int d = cells.draw(rng, kBuildingMin_m, kBuildingMax_m);
    const int h = std::min(cells.draw(rng, kBuildingHeightMin_m, kBuildingHeightMax_m), top - 1);
    const bool hollow = chance(rng, kHollow) && h - 1 >= cells.of(kInteriorMin_m);
    Rect r;
    if (plan.place(w, d, cells.of(kBuildingGap_m), 30, rng, r)) {
      paint_building(grid, cells, rng, r, h, hollow);
    }
  }
  const int objects = scaled_count(rng, kObjectsMin, kObjectsMax, nx, ny, cells);
  for (int i = 0; i < objects; ++i) place_object(grid, cells, rng, plan, top);
  return layout;
}

}  // namespace harmex::sim::detail
