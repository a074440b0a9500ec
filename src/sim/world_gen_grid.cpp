#include "sim/world_gen_grid.hpp"

#include <algorithm>
#include <cassert>

namespace harmex::sim::detail {

CellGrid::CellGrid(const Eigen::Vector3i& dims)
    : dims_(dims.cwiseMax(0)),
      solid_(static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z(), 0) {}

Eigen::Vector3i CellGrid::cell(std::size_t i) const {
  const auto nx = static_cast<std::size_t>(dims_.x()), ny = static_cast<std::size_t>(dims_.y());
  return {static_cast<int>(i % nx), static_cast<int>((i / nx) % ny),
          static_cast<int>(i / (nx * ny))};
}

void CellGrid::fill(const CellBox& box, bool solid) {
  const Eigen::Vector3i lo = box.lo.cwiseMax(0);
  const Eigen::Vector3i hi = box.hi.cwiseMin(dims_);
  for (int z = lo.z(); z < hi.z(); ++z) {
    for (int y = lo.y(); y < hi.y(); ++y) {
      for (int x = lo.x(); x < hi.x(); ++x) set({x, y, z}, solid);
    }
  }
}

void CellGrid::fill_envelope(bool with_ceiling) {
  const Eigen::Vector3i& d = dims_;
  fill({{0, 0, 0}, {d.x(), d.y(), 1}}, true);
  if (with_ceiling) fill({{0, 0, d.z() - 1}, d}, true);
  fill({{0, 0, 0}, {1, d.y(), d.z()}}, true);
  fill({{d.x() - 1, 0, 0}, d}, true);
  fill({{0, 0, 0}, {d.x(), 1, d.z()}}, true);
  fill({{0, d.y() - 1, 0}, d}, true);
}

std::size_t CellGrid::count_solid() const {
  return static_cast<std::size_t>(std::count(solid_.begin(), solid_.end(), 1));
}

int FreeComponents::largest() const {
  int best = -1;
  for (std::size_t c = 0; c < size.size(); ++c) {
    // Components are numbered in scan order, so the first of equal size has the lowest cell.
    if (best < 0 || size[c] > size[static_cast<std::size_t>(best)]) best = static_cast<int>(c);
  }
  return best;
}

FreeComponents free_components(const CellGrid& grid) {
  FreeComponents out;
  out.label.assign(grid.size(), -1);
  static const Eigen::Vector3i kSteps[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                            {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  std::vector<std::size_t> queue;
  for (std::size_t seed = 0; seed < grid.size(); ++seed) {
    if (grid.solid(seed) || out.label[seed] >= 0) continue;
    const int id = static_cast<int>(out.size.size());
    queue.assign(1, seed);
    out.label[seed] = id;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Eigen::Vector3i c = grid.cell(queue[head]);
      for (const auto& step : kSteps) {
        const Eigen::Vector3i n = c + step;
        if (grid.solid(n)) continue;  // also outside the grid
        const std::size_t i = grid.linear(n);
        if (out.label[i] >= 0) continue;
        out.label[i] = id;
        queue.push_back(i);
      }
    }
    out.size.push_back(queue.size());
    out.first.push_back(seed);
  }
  return out;
}

std::vector<std::uint8_t> clear_cells(const CellGrid& grid, int r) {
  const Eigen::Vector3i& d = grid.dims();
  std::vector<std::uint8_t> ok(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) ok[i] = grid.solid(i) ? 0 : 1;
  // One axis at a time: a cell stays clear if the 2r + 1 cells centred on it along the
  // axis were clear in the previous pass (outside the grid is not).
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<std::uint8_t> next(grid.size(), 0);
    for (int z = 0; z < d.z(); ++z) {
      for (int y = 0; y < d.y(); ++y) {
        for (int x = 0; x < d.x(); ++x) {
          const Eigen::Vector3i c(x, y, z);
          if (c[axis] < r || c[axis] + r >= d[axis]) continue;
          bool all = true;
          for (int k = -r; k <= r && all; ++k) {
            Eigen::Vector3i n = c;
            n[axis] += k;
            all = ok[grid.linear(n)] != 0;
          }
          next[grid.linear(c)] = all ? 1 : 0;
        }
      }
    }
    ok.swap(next);
  }
  return ok;
}

std::vector<CellBox> merge_solid_boxes(const CellGrid& grid) {
  const Eigen::Vector3i& d = grid.dims();
  std::vector<std::uint8_t> covered(grid.size(), 0);
  auto open = [&](int x, int y, int z) {
    const std::size_t i = grid.linear({x, y, z});
    return grid.solid(i) && covered[i] == 0;
  };
  std::vector<CellBox> boxes;
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        if (!open(x, y, z)) continue;
        int x1 = x + 1;
        while (x1 < d.x() && open(x1, y, z)) ++x1;
        auto row_open = [&](int yy, int zz) {
          for (int xx = x; xx < x1; ++xx) {
            if (!open(xx, yy, zz)) return false;
          }
          return true;
        };
        int y1 = y + 1;
        while (y1 < d.y() && row_open(y1, z)) ++y1;
        auto layer_open = [&](int zz) {
          for (int yy = y; yy < y1; ++yy) {
            if (!row_open(yy, zz)) return false;
          }
          return true;
        };
        int z1 = z + 1;
        while (z1 < d.z() && layer_open(z1)) ++z1;
        const CellBox box{{x, y, z}, {x1, y1, z1}};
        for (int zz = z; zz < z1; ++zz) {
          for (int yy = y; yy < y1; ++yy) {
            for (int xx = x; xx < x1; ++xx) covered[grid.linear({xx, yy, zz})] = 1;
          }
        }
        boxes.push_back(box);
      }
    }
  }
  return boxes;
}

}  // namespace harmex::sim::detail
