#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sim/world_gen_layouts.hpp"

namespace harmex::sim::detail {

int Cells::of(double m) const {
  return std::max(1, static_cast<int>(std::lround(m / resolution_m)));
}

int Cells::draw(Rng& rng, double lo_m, double hi_m) const {
  return uniform_int(rng, of(lo_m), std::max(of(lo_m), of(hi_m)));
}

int Cells::axis(double size_m, double lo_m, double hi_m, Rng& rng) const {
  return size_m > 0.0 ? of(size_m) : draw(rng, lo_m, hi_m);
}

Door wall_with_door(CellGrid& grid, int normal, int at, int lo, int hi, int z0, int z1,
                    int door_width, int door_height, Rng& rng) {
  const int along = 1 - normal;
  auto span = [&](int a, int b, int za, int zb) {
    CellBox box;
    box.lo[normal] = at;
    box.hi[normal] = at + 1;
    box.lo[along] = a;
    box.hi[along] = b;
    box.lo.z() = za;
    box.hi.z() = zb;
    return box;
  };
  grid.fill(span(lo, hi, z0, z1), true);
  const int width = std::min(door_width, hi - lo);
  const int first = uniform_int(rng, lo, hi - width);
  grid.fill(span(first, first + width, z0, std::min(z1, z0 + door_height)), false);
  return {normal, at, first, first + width};
}

int one_storey_cells(double size_z_m, const Cells& cells, Rng& rng) {
  return size_z_m > 0.0 ? cells.of(size_z_m) : cells.draw(rng, kStoreyMin_m, kStoreyMax_m) + 1;
}

int scaled_count(Rng& rng, int lo, int hi, int nx, int ny, const Cells& cells) {
  const std::int64_t side = cells.of(0.5 * (kFootprintMin_m + kFootprintMax_m));
  const std::int64_t n = uniform_int(rng, lo, hi);
  return static_cast<int>(std::max<std::int64_t>(1, n * nx * ny / (side * side)));
}

bool FloorPlan::fits(const Rect& r, int gap) const {
  const Rect g = r.grown(gap);
  if (g.x0 < area_.x0 || g.y0 < area_.y0 || g.x1 > area_.x1 || g.y1 > area_.y1) return false;
  return std::none_of(taken_.begin(), taken_.end(), [&](const Rect& t) { return g.overlaps(t); });
}

bool FloorPlan::place(int width, int depth, int gap, int tries, Rng& rng, Rect& out) {
  const int x_hi = area_.x1 - gap - width, y_hi = area_.y1 - gap - depth;
  const int x_lo = area_.x0 + gap, y_lo = area_.y0 + gap;
  if (x_hi < x_lo || y_hi < y_lo) return false;
  for (int t = 0; t < tries; ++t) {
    const int x = uniform_int(rng, x_lo, x_hi), y = uniform_int(rng, y_lo, y_hi);
    const Rect r{x, y, x + width, y + depth};
    if (fits(r, gap)) {
      take(r);
      out = r;
      return true;
    }
  }
  return false;
}

}  // namespace harmex::sim::detail
