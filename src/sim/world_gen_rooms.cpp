// Rooms: each storey's floor plan split recursively (a binary space partition) by 1-cell
// walls, each with one door, so every room connects; 1-2 storeys joined by a shaft through
// the slab between them that no wall crosses.
#include <algorithm>
#include <numeric>

#include "sim/world_gen_layouts.hpp"

namespace harmex::sim::detail {

namespace {

constexpr double kRoomMin_m = 2.0;     // no room narrower: a split needs two of these
constexpr double kRoomMax_m = 4.4;     // a wider room is always split
constexpr double kKeepBigRoom = 0.35;  // chance a room between the two is left whole
constexpr double kShaftMin_m = 1.2, kShaftMax_m = 2.0;

/// Splits one storey's floor plan, painting walls in layers [z0, z0 + height).
class RoomSplitter {
 public:
  RoomSplitter(CellGrid& grid, const Cells& cells, Rng& rng, int z0, int height, Rect keep_out)
      : grid_(grid),
        rng_(rng),
        z0_(z0),
        height_(height),
        keep_out_(keep_out),
        min_room_(cells.of(kRoomMin_m)),
        max_room_(cells.of(kRoomMax_m)),
        door_width_(cells.of(kDoorWidth_m)),
        door_height_(cells.of(kDoorHeight_m)) {}

  void split(const Rect& r) {
    const int extent[2] = {r.width(), r.depth()};
    int first = extent[0] > extent[1] ? 0 : extent[1] > extent[0] ? 1 : uniform_int(rng_, 0, 1);
    if (std::max(extent[0], extent[1]) <= max_room_ && chance(rng_, kKeepBigRoom)) return;
    for (int normal : {first, 1 - first}) {
      int at = 0;
      if (extent[normal] >= 2 * min_room_ + 1 && choose_wall(r, normal, at)) {
        divide(r, normal, at);
        return;
      }
    }
  }

 private:
  /// A wall position at least min_room_ from both sides that ends clear of the doors in the
  /// walls it meets and does not cross the shaft; a few draws, or none.
  bool choose_wall(const Rect& r, int normal, int& at) {
    const int lo[2] = {r.x0, r.y0}, hi[2] = {r.x1, r.y1};
    const int along = 1 - normal;
    for (int t = 0; t < 8; ++t) {
      at = uniform_int(rng_, lo[normal] + min_room_, hi[normal] - min_room_ - 1);
      const bool blocks_door = std::any_of(doors_.begin(), doors_.end(), [&](const Door& d) {
        return d.normal == along && (d.at == lo[along] - 1 || d.at == hi[along]) &&
               at >= d.lo - 1 && at <= d.hi;
      });
      Rect wall = r;
      (normal == 0 ? wall.x0 : wall.y0) = at;
      (normal == 0 ? wall.x1 : wall.y1) = at + 1;
      if (!blocks_door && !wall.overlaps(keep_out_)) return true;
    }
    return false;
  }

  void divide(const Rect& r, int normal, int at) {
    const int lo = normal == 0 ? r.y0 : r.x0, hi = normal == 0 ? r.y1 : r.x1;
    doors_.push_back(wall_with_door(grid_, normal, at, lo, hi, z0_, z0_ + height_, door_width_,
                                    door_height_, rng_));
    Rect a = r, b = r;
    (normal == 0 ? a.x1 : a.y1) = at;
    (normal == 0 ? b.x0 : b.y0) = at + 1;
    split(a);
    split(b);
  }

  CellGrid& grid_;
  Rng& rng_;
  int z0_, height_;
  Rect keep_out_;
  int min_room_, max_room_, door_width_, door_height_;
  std::vector<Door> doors_;
};

/// Storey heights (each with its floor slab): 1-2 drawn, or as many of at least
/// kStoreyMin_m as fit an asked height (sharing it out, the lower ones taller).
std::vector<int> storeys(double size_z_m, const Cells& cells, Rng& rng) {
  std::vector<int> out;
  if (size_z_m > 0.0) {
    const int nz = cells.of(size_z_m);
    const int n = std::max(1, (nz - 1) / cells.of(kStoreyMin_m));
    for (int s = 0; s < n; ++s) out.push_back((nz - 1) / n + (s < (nz - 1) % n ? 1 : 0));
  } else {
    const int n = uniform_int(rng, 1, 2);
    for (int s = 0; s < n; ++s) out.push_back(cells.draw(rng, kStoreyMin_m, kStoreyMax_m));
  }
  return out;
}

}  // namespace

Layout paint_rooms(const WorldGenParams& params, const Cells& cells, Rng& rng) {
  const int nx = cells.axis(params.size_m.x(), kFootprintMin_m, kFootprintMax_m, rng);
  const int ny = cells.axis(params.size_m.y(), kFootprintMin_m, kFootprintMax_m, rng);
  const std::vector<int> heights = storeys(params.size_m.z(), cells, rng);
  const int nz = 1 + std::accumulate(heights.begin(), heights.end(), 0);
  Layout layout{CellGrid({nx, ny, nz}), true, {}};
  CellGrid& grid = layout.grid;
  grid.fill_envelope(true);

  // The shaft: one square hole through every slab between storeys; no wall may cross it
  // or touch its edge, so on each storey it opens into one room.
  Rect keep_out{-1, -1, -1, -1};
  if (heights.size() > 1) {
    const int side = std::min(cells.draw(rng, kShaftMin_m, kShaftMax_m), std::min(nx, ny) - 4);
    const int x = uniform_int(rng, 1, nx - 1 - side), y = uniform_int(rng, 1, ny - 1 - side);
    keep_out = Rect{x, y, x + side, y + side}.grown(1);
  }
  int z = 0;  // the storey's floor slab
  for (std::size_t s = 0; s < heights.size(); ++s) {
    grid.fill({{0, 0, z}, {nx, ny, z + 1}}, true);
    if (s > 0) grid.fill(column(keep_out.grown(-1), z, z + 1), false);
    const int height = heights[s] - 1;
    RoomSplitter(grid, cells, rng, z + 1, height, keep_out).split({1, 1, nx - 1, ny - 1});
    z += heights[s];
  }
  return layout;
}

}  // namespace harmex::sim::detail
