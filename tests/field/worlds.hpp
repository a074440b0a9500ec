// Hand-built grids for the field and plan tests and the solver benchmark: the paper's room,
// a long winding corridor with side rooms, seeded random worlds, and helpers for the real
// map. Header-only so bench/solvers.cpp can use the same worlds.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <string>

#include "harmex/field/solver_params.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/map/occupancy_map.hpp"

namespace harmex::testing {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

inline void fill_box(DenseGrid& g, const CellIndex& lo, const CellIndex& hi, CellState s) {
  for (int z = std::max(lo.z(), 0); z <= std::min(hi.z(), g.nz() - 1); ++z)
    for (int y = std::max(lo.y(), 0); y <= std::min(hi.y(), g.ny() - 1); ++y)
      for (int x = std::max(lo.x(), 0); x <= std::min(hi.x(), g.nx() - 1); ++x)
        g.set(CellIndex(x, y, z), s);
}

/// The paper's simulated test (section VII-A) at its 51^3 size, 0.2 m cells: a box with outer
/// walls, internal vertical walls with doorways and a horizontal floor slab with a stairwell,
/// partially explored: only cells within three view spheres are known (the rest unknown),
/// so the known free space is bounded by frontier cells on the sphere surfaces.
inline DenseGrid paper_room(int n = 51) {
  DenseGrid truth({n, n, n}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  const int m = n - 1;
  const auto s = [n](double f) { return static_cast<int>(std::lround(f * (n - 1))); };
  // Outer walls.
  fill_box(truth, {0, 0, 0}, {m, m, 0}, CellState::kOccupied);
  fill_box(truth, {0, 0, m}, {m, m, m}, CellState::kOccupied);
  fill_box(truth, {0, 0, 0}, {0, m, m}, CellState::kOccupied);
  fill_box(truth, {m, 0, 0}, {m, m, m}, CellState::kOccupied);
  fill_box(truth, {0, 0, 0}, {m, 0, m}, CellState::kOccupied);
  fill_box(truth, {0, m, 0}, {m, m, m}, CellState::kOccupied);
  // A vertical wall x = 0.4 with a doorway; a second one y = 0.6 beyond it with another.
  fill_box(truth, {s(0.4), 0, 0}, {s(0.4), m, m}, CellState::kOccupied);
  fill_box(truth, {s(0.4), s(0.2), 1}, {s(0.4), s(0.28), s(0.16)}, CellState::kFree);
  fill_box(truth, {s(0.4), s(0.6), 0}, {m, s(0.6), m}, CellState::kOccupied);
  fill_box(truth, {s(0.7), s(0.6), 1}, {s(0.76), s(0.6), s(0.16)}, CellState::kFree);
  // A floor slab z = 0.5 with a stairwell hole.
  fill_box(truth, {0, 0, s(0.5)}, {m, m, s(0.5)}, CellState::kOccupied);
  fill_box(truth, {s(0.1), s(0.7), s(0.5)}, {s(0.2), s(0.8), s(0.5)}, CellState::kFree);
  // Furniture: a table-like slab and a pillar.
  fill_box(truth, {s(0.1), s(0.1), s(0.14)}, {s(0.3), s(0.16), s(0.16)}, CellState::kOccupied);
  fill_box(truth, {s(0.2), s(0.4), 0}, {s(0.24), s(0.44), s(0.5)}, CellState::kOccupied);

  DenseGrid g({n, n, n}, Eigen::Vector3d::Zero(), 0.2, CellState::kUnknown);
  const Eigen::Vector3d centres[3] = {{0.25, 0.25, 0.2}, {0.55, 0.25, 0.2}, {0.2, 0.7, 0.25}};
  const double radii[3] = {0.32, 0.2, 0.24};
  for (std::size_t i = 0; i < g.size(); ++i) {
    const CellIndex c = g.unlinear(i);
    const Eigen::Vector3d p = c.cast<double>() / (n - 1);
    for (int k = 0; k < 3; ++k) {
      if ((p - centres[k]).norm() <= radii[k]) {
        g.set(i, truth.state(i));
        break;
      }
    }
  }
  return g;
}

/// The sensor cell of paper_room: inside the first view sphere.
inline CellIndex paper_room_sensor(int n = 51) {
  return CellIndex(static_cast<int>(0.25 * (n - 1)), static_cast<int>(0.3 * (n - 1)),
                   static_cast<int>(0.2 * (n - 1)));
}

/// A long serpentine corridor (2 cells wide, 2 high) in `rows` straight runs of `run` cells
/// joined at alternate ends, with closed side rooms behind 1-cell doorways every `room_every`
/// cells; everything is known except the cells past the corridor's far end, so the only
/// frontier is there. The sensor starts at the near end. Path length > rows * run cells.
struct Corridor {
  DenseGrid grid;
  CellIndex sensor;
  CellIndex far_end;  ///< a frontier cell at the far end
};

inline Corridor winding_corridor(int rows = 10, int run = 100, int room_every = 20,
                                 bool flat = false) {
  const int pitch = 8;  // corridor 2 + wall 6 (rooms 3 deep fit in the wall)
  const int nx = run + 6;
  const int ny = rows * pitch + 2;
  const int nz = flat ? 1 : 4;
  const int z0 = flat ? 0 : 1;
  const int z1 = flat ? 0 : 2;
  DenseGrid g({nx, ny, nz}, Eigen::Vector3d(-1.0, 2.0, 0.0), 0.25, CellState::kOccupied);
  const int x_lo = 2;
  const int x_hi = 2 + run - 1;
  for (int r = 0; r < rows; ++r) {
    const int y = 1 + r * pitch;
    fill_box(g, {x_lo, y, z0}, {x_hi, y + 1, z1}, CellState::kFree);
    // Join to the next run at the alternate end (through the wall, 2 wide).
    if (r + 1 < rows) {
      const int xj = (r % 2 == 0) ? x_hi - 1 : x_lo;
      fill_box(g, {xj, y, z0}, {xj + 1, y + pitch + 1, z1}, CellState::kFree);
    }
    // Side rooms: above the run, 1-cell doorway, 4 x 3 room.
    for (int x = x_lo + 6; x + 4 < x_hi - 4; x += room_every) {
      fill_box(g, {x + 1, y + 2, z0}, {x + 1, y + 2, z0}, CellState::kFree);  // doorway
      fill_box(g, {x, y + 3, z0}, {x + 3, y + 5, z1}, CellState::kFree);
    }
  }
  // The far end: the last run ends at x_hi (rows even: r = rows-1 odd runs right-to-left).
  const int y_last = 1 + (rows - 1) * pitch;
  const bool ends_left = (rows - 1) % 2 == 1;
  const int x_end = ends_left ? x_lo : x_hi;
  const int x_beyond = ends_left ? x_lo - 1 : x_hi + 1;
  fill_box(g, {x_beyond, y_last, z0}, {x_beyond, y_last + 1, z1}, CellState::kUnknown);
  Corridor c{std::move(g), CellIndex(x_lo + 2, 1, z0), CellIndex(x_end, y_last, z0)};
  return c;
}

/// A seeded random world: free space with random walls (some 1 cell thick, with doorways),
/// random blocks, and unknown space outside a few random view spheres, plus scattered unknown
/// specks (so frontier cells are scattered too). 2D when dims.z() == 1.
inline DenseGrid random_world(std::uint64_t seed, const Eigen::Vector3i& dims) {
  std::mt19937_64 rng(seed);
  auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const bool flat = dims.z() == 1;
  DenseGrid truth(dims, Eigen::Vector3d(0.5, -1.0, 0.0), 0.1, CellState::kFree);
  const int walls = uni(2, 4);
  for (int k = 0; k < walls; ++k) {
    const int axis = uni(0, flat ? 1 : 2);
    const int at = uni(2, dims[axis] - 3);
    CellIndex lo(0, 0, 0), hi = dims - CellIndex::Ones();
    lo[axis] = hi[axis] = at;
    fill_box(truth, lo, hi, CellState::kOccupied);
    // Two doorways, 1 to 3 cells wide.
    for (int d = 0; d < 2; ++d) {
      CellIndex dlo, dhi;
      for (int a = 0; a < 3; ++a) {
        if (a == axis) {
          dlo[a] = dhi[a] = at;
        } else if (dims[a] == 1) {
          dlo[a] = dhi[a] = 0;
        } else {
          dlo[a] = uni(0, dims[a] - 2);
          dhi[a] = std::min(dims[a] - 1, dlo[a] + uni(0, 2));
        }
      }
      fill_box(truth, dlo, dhi, CellState::kFree);
    }
  }
  const int blocks = uni(3, 8);
  for (int k = 0; k < blocks; ++k) {
    CellIndex lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = dims[a] == 1 ? 0 : uni(0, dims[a] - 2);
      hi[a] = dims[a] == 1 ? 0 : std::min(dims[a] - 1, lo[a] + uni(0, 3));
    }
    fill_box(truth, lo, hi, CellState::kOccupied);
  }
  DenseGrid g(dims, truth.origin_m(), truth.cell_m(), CellState::kUnknown);
  const int spheres = uni(1, 3);
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> radii;
  for (int k = 0; k < spheres; ++k) {
    centres.emplace_back(uni(0, dims.x() - 1), uni(0, dims.y() - 1), uni(0, dims.z() - 1));
    radii.push_back(0.35 * dims.maxCoeff() + uni(0, 3));
  }
  std::bernoulli_distribution speck(0.004);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d p = g.unlinear(i).cast<double>();
    for (int k = 0; k < spheres; ++k) {
      if ((p - centres[k]).norm() <= radii[k]) {
        g.set(i, truth.state(i));
        break;
      }
    }
    if (g.state(i) == CellState::kFree && speck(rng)) g.set(i, CellState::kUnknown);
  }
  return g;
}

/// The free, non-frontier cell nearest to a world point whose flood reaches at least
/// min_domain cells and a frontier; nullopt if none within max_radius_cells.
inline std::optional<CellIndex> free_cell_near(const DenseGrid& g, const Eigen::Vector3d& p,
                                               int max_radius_cells = 1000) {
  std::optional<CellIndex> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.state(i) != CellState::kFree) continue;
    const CellIndex c = g.unlinear(i);
    const double d = (g.center(c) - p).norm();
    if (d >= best_d || d > max_radius_cells * g.cell_m()) continue;
    if (map::is_frontier(g, c)) continue;
    // Prefer cells with all face neighbours free (not wedged against a wall).
    bool open = true;
    for (int k = 0; k < map::num_face_neighbours(g); ++k) {
      open = open && g.state(c + map::kFaceNeighbours[k]) == CellState::kFree;
    }
    if (!open) continue;
    best_d = d;
    best = c;
  }
  return best;
}

/// A random free, non-frontier cell of a grid (seeded), or nullopt.
inline std::optional<CellIndex> random_free_cell(const DenseGrid& g, std::uint64_t seed) {
  std::vector<CellIndex> cells;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.state(i) != CellState::kFree) continue;
    const CellIndex c = g.unlinear(i);
    if (!map::is_frontier(g, c)) cells.push_back(c);
  }
  if (cells.empty()) return std::nullopt;
  std::mt19937_64 rng(seed);
  return cells[std::uniform_int_distribution<std::size_t>(0, cells.size() - 1)(rng)];
}

/// The solve the tests call converged: a relative residual of 1e-10.
inline field::SolverParams converged_solver() {
  field::SolverParams p;
  p.tolerance = 1e-10;
  return p;
}

/// The planning grid of a real OctoMap file, its cells merged coarsen_levels times.
inline DenseGrid real_map_grid(const std::string& path, int coarsen_levels) {
  const map::OccupancyMap m = map::OccupancyMap::load(path);
  map::GridParams gp;
  gp.coarsen_levels = coarsen_levels;
  return map::extract_grid(m, gp);
}

}  // namespace harmex::testing
