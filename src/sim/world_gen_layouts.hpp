// The world generator's layouts, one file each (world_gen_<kind>.cpp), and what they share:
// lengths in metres rounded to cells, sizes drawn from the seed, walls with doors, and a
// floor plan that keeps placed objects apart. A layout only paints solid and free cells;
// the generator (world_generator.cpp) keeps the free component, picks the start, merges
// the cells into boxes and checks the result.
#pragma once

#include <vector>

#include "harmex/sim/world_generator.hpp"
#include "sim/world_gen_grid.hpp"
#include "sim/world_gen_random.hpp"

namespace harmex::sim::detail {

/// A storey, its one-cell floor slab included (the free height is 1 cell less).
inline constexpr double kStoreyMin_m = 2.4;
inline constexpr double kStoreyMax_m = 3.0;
/// The default footprint's sides.
inline constexpr double kFootprintMin_m = 8.0;
inline constexpr double kFootprintMax_m = 12.0;
/// Doors: wide and high enough that a camera flies through without grazing the frame.
inline constexpr double kDoorWidth_m = 1.0;
inline constexpr double kDoorHeight_m = 2.0;

/// Lengths in metres as whole cells at one resolution.
struct Cells {
  double resolution_m = 0.2;
  /// The nearest whole number of cells, at least 1.
  int of(double m) const;
  /// A length drawn uniformly from the whole numbers of cells in [of(lo_m), of(hi_m)].
  int draw(Rng& rng, double lo_m, double hi_m) const;
  /// One axis of the grid: the asked size (size_m > 0), else one drawn from [lo_m, hi_m].
  int axis(double size_m, double lo_m, double hi_m, Rng& rng) const;
};

/// The grid height of a one-storey world: the asked one (size_z_m > 0), else a storey
/// drawn from [kStoreyMin_m, kStoreyMax_m] plus its ceiling.
int one_storey_cells(double size_z_m, const Cells& cells, Rng& rng);

/// A count drawn for a 10 m square floor (the middle of the default footprint), scaled to a
/// floor of nx x ny cells, so a larger world is as full, not emptier.
int scaled_count(Rng& rng, int lo, int hi, int nx, int ny, const Cells& cells);

/// What a layout hands the generator.
struct Layout {
  CellGrid grid;
  /// True: floor, walls and ceiling close the bounds' outermost cell layer. False
  /// (outdoor): only the ground layer is solid; the sky and the sides are open.
  bool enclosed = true;
  /// Solids beyond the bounds (cells outside the grid), written after the grid's boxes.
  std::vector<CellBox> outside;
};

Layout paint_rooms(const WorldGenParams& params, const Cells& cells, Rng& rng);
Layout paint_maze(const WorldGenParams& params, const Cells& cells, Rng& rng);
Layout paint_cave(const WorldGenParams& params, const Cells& cells, Rng& rng);
Layout paint_hall(const WorldGenParams& params, const Cells& cells, Rng& rng);
Layout paint_corridors(const WorldGenParams& params, const Cells& cells, Rng& rng);
Layout paint_outdoor(const WorldGenParams& params, const Cells& cells, Rng& rng);

/// A rectangle of cells [x0, x1) x [y0, y1) in a horizontal layer.
struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int depth() const { return y1 - y0; }
  Rect grown(int d) const { return {x0 - d, y0 - d, x1 + d, y1 + d}; }
  bool overlaps(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

/// The rectangle's cells in layers [z0, z1).
inline CellBox column(const Rect& r, int z0, int z1) {
  return {{r.x0, r.y0, z0}, {r.x1, r.y1, z1}};
}

/// An opening in a 1-cell wall: the wall lies at `at` along axis `normal` (0 = x, 1 = y)
/// and the opening spans [lo, hi) along the other horizontal axis.
struct Door {
  int normal = 0;
  int at = 0;
  int lo = 0, hi = 0;
};

/// Paints a 1-cell wall at `at` along `normal`, spanning [lo, hi) along the other axis and
/// layers [z0, z1), with a door of door_width cells (less if the wall is shorter) whose
/// first cell is drawn, door_height layers high from z0. Returns the door.
Door wall_with_door(CellGrid& grid, int normal, int at, int lo, int hi, int z0, int z1,
                    int door_width, int door_height, Rng& rng);

/// The footprints taken on a floor, to place objects apart from each other and the walls.
class FloorPlan {
 public:
  /// Free inside `area`; everything outside it counts as taken.
  explicit FloorPlan(const Rect& area) : area_(area) {}
  /// True if r grown by gap lies inside the area and clear of every taken footprint.
  bool fits(const Rect& r, int gap) const;
  void take(const Rect& r) { taken_.push_back(r); }
  /// Draws up to `tries` positions for a width x depth footprint; the first that fits with
  /// `gap` is taken and returned (false if none did).
  bool place(int width, int depth, int gap, int tries, Rng& rng, Rect& out);

 private:
  Rect area_;
  std::vector<Rect> taken_;
};

}  // namespace harmex::sim::detail
