// Maze: a perfect maze by randomised depth-first search (the recursive backtracker) on a
// grid of corridor cells, walls 1 cell thick, then a few extra openings so that it has
// loops (a braid): an explorer then has choices, not only dead ends.
#include <algorithm>
#include <array>

#include "sim/world_gen_layouts.hpp"

namespace harmex::sim::detail {

namespace {

constexpr double kCorridorMin_m = 1.0, kCorridorMax_m = 1.2;
constexpr double kBraid = 0.1;  // chance that each wall the search left standing opens

/// Corridor widths along one axis: the cells between the two outer walls shared out over
/// corridors of at least `width` with 1-cell walls between them.
std::vector<int> widths(int n, int width) {
  const int count = std::max(1, (n - 1) / (width + 1));
  const int spare = n - 1 - count * (width + 1);
  std::vector<int> out;
  for (int i = 0; i < count; ++i) out.push_back(width + spare / count + (i < spare % count));
  return out;
}

/// The first cell of each corridor, after the outer wall at 0 and a wall after each.
std::vector<int> starts(const std::vector<int>& w) {
  std::vector<int> out;
  int at = 1;
  for (int v : w) {
    out.push_back(at);
    at += v + 1;
  }
  return out;
}

}  // namespace

Layout paint_maze(const WorldGenParams& params, const Cells& cells, Rng& rng) {
  const int nx = cells.axis(params.size_m.x(), kFootprintMin_m, kFootprintMax_m, rng);
  const int ny = cells.axis(params.size_m.y(), kFootprintMin_m, kFootprintMax_m, rng);
  const int nz = one_storey_cells(params.size_m.z(), cells, rng);
  const int width = cells.draw(rng, kCorridorMin_m, kCorridorMax_m);
  const std::vector<int> wx = widths(nx, width), wy = widths(ny, width);
  const std::vector<int> x0 = starts(wx), y0 = starts(wy);
  const int mx = static_cast<int>(wx.size()), my = static_cast<int>(wy.size());

  Layout layout{CellGrid({nx, ny, nz}), true, {}};
  CellGrid& grid = layout.grid;
  grid.fill({{0, 0, 0}, {nx, ny, nz}}, true);
  const int z0 = 1, z1 = nz - 1;
  auto room = [&](int i, int j) { return Rect{x0[i], y0[j], x0[i] + wx[i], y0[j] + wy[j]}; };
  // The wall cells between corridor cell (i, j) and its neighbour along +x or +y.
  auto wall = [&](int i, int j, int axis) {
    Rect r = room(i, j);
    if (axis == 0) {
      r.x0 = r.x1;
      ++r.x1;
    } else {
      r.y0 = r.y1;
      ++r.y1;
    }
    return r;
  };
  for (int i = 0; i < mx; ++i) {
    for (int j = 0; j < my; ++j) grid.fill(column(room(i, j), z0, z1), false);
  }

  // Depth-first search from a drawn cell; open[c][axis]: the wall to +axis is gone.
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(mx * my), 0);
  std::vector<std::array<std::uint8_t, 2>> open(seen.size(), {0, 0});
  std::vector<int> stack{uniform_int(rng, 0, mx * my - 1)};
  seen[static_cast<std::size_t>(stack.back())] = 1;
  while (!stack.empty()) {
    const int c = stack.back(), i = c % mx, j = c / mx;
    std::vector<int> next;  // neighbours not yet seen: 0 +x, 1 -x, 2 +y, 3 -y
    if (i + 1 < mx && !seen[static_cast<std::size_t>(c + 1)]) next.push_back(0);
    if (i > 0 && !seen[static_cast<std::size_t>(c - 1)]) next.push_back(1);
    if (j + 1 < my && !seen[static_cast<std::size_t>(c + mx)]) next.push_back(2);
    if (j > 0 && !seen[static_cast<std::size_t>(c - mx)]) next.push_back(3);
    if (next.empty()) {
      stack.pop_back();
      continue;
    }
    const int d =
        next[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(next.size()) - 1))];
    const int n = d == 0 ? c + 1 : d == 1 ? c - 1 : d == 2 ? c + mx : c - mx;
    const int low = std::min(c, n);  // the wall belongs to the cell on its -axis side
    open[static_cast<std::size_t>(low)][d / 2] = 1;
    seen[static_cast<std::size_t>(n)] = 1;
    stack.push_back(n);
  }
  for (int j = 0; j < my; ++j) {
    for (int i = 0; i < mx; ++i) {
      for (int axis = 0; axis < 2; ++axis) {
        if ((axis == 0 ? i + 1 >= mx : j + 1 >= my)) continue;
        auto& o = open[static_cast<std::size_t>(j * mx + i)][static_cast<std::size_t>(axis)];
        if (o || chance(rng, kBraid)) grid.fill(column(wall(i, j, axis), z0, z1), false);
      }
    }
  }
  return layout;
}

}  // namespace harmex::sim::detail
