#include "harmex/plan/geodesic.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <queue>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::plan {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The 3 x 3 x 3 block around a cell as bits (bit (dx+1) + 3 (dy+1) + 9 (dz+1), 1 = free),
// read once per settled cell; a move is allowed (plan::can_step: every cell of the cube it
// spans but the start free) when its cube's bits are all set. About four times fewer reads
// than testing each move's cube on its own.
struct Move {
  CellIndex d;
  double cost_cells;
  std::ptrdiff_t offset;
  std::uint32_t cube;  ///< the bits of the cells the move's cube spans, the start excluded
};

int bit_of(int dx, int dy, int dz) { return (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1); }

std::vector<Move> moves(const DenseGrid& grid) {
  const std::ptrdiff_t sy = grid.nx(), sz = static_cast<std::ptrdiff_t>(grid.nx()) * grid.ny();
  std::vector<Move> out;
  const int zr = grid.is_2d() ? 0 : 1;
  for (int dz = -zr; dz <= zr; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int n = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (n == 0) continue;
        Move m{CellIndex(dx, dy, dz), std::sqrt(static_cast<double>(n)), dx + dy * sy + dz * sz, 0};
        for (int mask = 1; mask < 8; ++mask) {
          if (((mask & 1) && dx == 0) || ((mask & 2) && dy == 0) || ((mask & 4) && dz == 0)) {
            continue;
          }
          m.cube |= 1u << bit_of((mask & 1) ? dx : 0, (mask & 2) ? dy : 0, (mask & 4) ? dz : 0);
        }
        out.push_back(m);
      }
    }
  }
  return out;
}

// The free bits of the block around c (outside the grid is not free).
std::uint32_t block_bits(const DenseGrid& grid, const CellIndex& c, std::size_t i) {
  const std::vector<CellState>& cells = grid.cells();
  const std::ptrdiff_t sy = grid.nx(), sz = static_cast<std::ptrdiff_t>(grid.nx()) * grid.ny();
  std::uint32_t bits = 0;
  const int zr = grid.is_2d() ? 0 : 1;
  for (int dz = -zr; dz <= zr; ++dz) {
    if (c.z() + dz < 0 || c.z() + dz >= grid.nz()) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      if (c.y() + dy < 0 || c.y() + dy >= grid.ny()) continue;
      const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(i) + dy * sy + dz * sz;
      for (int dx = -1; dx <= 1; ++dx) {
        if (c.x() + dx < 0 || c.x() + dx >= grid.nx()) continue;
        if (cells[row + dx] == CellState::kFree) bits |= 1u << bit_of(dx, dy, dz);
      }
    }
  }
  return bits;
}

struct Entry {
  double d;
  std::size_t index;
  int label;
};
struct Later {
  bool operator()(const Entry& a, const Entry& b) const {
    if (a.d != b.d) return a.d > b.d;
    if (a.label != b.label) return a.label > b.label;
    return a.index > b.index;
  }
};

// The Dijkstra both searches share: pops cells in distance order, calling settle(index,
// distance, label) on each; stops early when settle returns false.
template <class Settle>
std::uint64_t dijkstra(const DenseGrid& grid, const std::vector<GeodesicSeed>& seeds,
                       std::vector<double>& dist, std::vector<int>& label, Settle settle) {
  const std::vector<Move> mv = moves(grid);
  dist.assign(grid.size(), kInf);
  label.assign(grid.size(), -1);
  std::vector<std::uint8_t> done(grid.size(), 0);
  std::priority_queue<Entry, std::vector<Entry>, Later> open;
  for (const GeodesicSeed& s : seeds) {
    if (!grid.contains(s.cell) || s.label < 0) {
      throw InvalidArgument("geodesic: a seed is outside the grid or has a negative label");
    }
    const std::size_t i = grid.linear(s.cell);
    if (dist[i] > 0.0 || s.label < label[i]) {
      dist[i] = 0.0;
      label[i] = s.label;
      open.push({0.0, i, s.label});
    }
  }
  const double h = grid.cell_m();
  std::uint64_t expansions = 0;
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    if (done[e.index] || e.d > dist[e.index] || e.label != label[e.index]) continue;
    done[e.index] = 1;
    ++expansions;
    if (!settle(e.index, e.d, e.label)) break;
    const std::uint32_t bits = block_bits(grid, grid.unlinear(e.index), e.index);
    for (const Move& m : mv) {
      if ((bits & m.cube) != m.cube) continue;  // blocked, or leaving the grid
      const std::size_t j = e.index + m.offset;
      if (done[j]) continue;
      const double nd = e.d + m.cost_cells * h;
      if (nd < dist[j] || (nd == dist[j] && e.label < label[j])) {
        dist[j] = nd;
        label[j] = e.label;
        open.push({nd, j, e.label});
      }
    }
  }
  return expansions;
}

}  // namespace

GeodesicField geodesic_field(const DenseGrid& grid, const std::vector<GeodesicSeed>& seeds) {
  GeodesicField f;
  f.expansions =
      dijkstra(grid, seeds, f.distance_m, f.label, [](std::size_t, double, int) { return true; });
  return f;
}

GroupDistances nearest_in_groups(const DenseGrid& grid, const CellIndex& start,
                                 const std::vector<int>& group, int groups) {
  if (!grid.contains(start)) throw InvalidArgument("geodesic: the start is outside the grid");
  if (group.size() != grid.size()) {
    throw InvalidArgument("geodesic: the group array has " + std::to_string(group.size()) +
                          " entries, the grid " + std::to_string(grid.size()) + " cells");
  }
  GroupDistances g;
  g.distance_m.assign(static_cast<std::size_t>(groups), kInf);
  g.nearest.assign(static_cast<std::size_t>(groups), CellIndex::Constant(-1));
  int left = groups;
  std::vector<double> dist;
  std::vector<int> label;
  g.expansions = dijkstra(grid, {{start, 0}}, dist, label, [&](std::size_t i, double d, int) {
    const int k = group[i];
    if (k >= 0 && k < groups && g.distance_m[k] == kInf) {
      g.distance_m[k] = d;
      g.nearest[k] = grid.unlinear(i);
      --left;
    }
    return left > 0;
  });
  return g;
}

Eigen::MatrixXd region_distances(const DenseGrid& grid, const GeodesicField& field, int labels) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(labels, labels, kInf);
  for (int k = 0; k < labels; ++k) d(k, k) = 0.0;
  const std::vector<CellState>& cells = grid.cells();
  const std::vector<Move> mv = moves(grid);
  const double h = grid.cell_m();
  // Each pair of cells one move apart in two regions closes a path seed - cell - cell - seed.
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const int a = field.label[i];
    if (a < 0 || a >= labels) continue;
    // The move must be allowed both ways: i's own cell must be free too unless it is the
    // seed the path starts from (a seed at distance 0 is where the robot or cluster is).
    if (cells[i] != CellState::kFree && field.distance_m[i] > 0.0) continue;
    const std::uint32_t bits = block_bits(grid, grid.unlinear(i), i);
    for (const Move& m : mv) {
      if ((bits & m.cube) != m.cube) continue;
      const std::size_t j = i + m.offset;
      const int b = field.label[j];
      if (b <= a || b >= labels) continue;  // each unordered pair once, from the lower label
      const double len = field.distance_m[i] + m.cost_cells * h + field.distance_m[j];
      if (len < d(a, b)) d(a, b) = d(b, a) = len;
    }
  }
  // Shortest chains (Floyd-Warshall; labels are clusters, tens to a few hundred).
  for (int k = 0; k < labels; ++k) {
    for (int a = 0; a < labels; ++a) {
      if (d(a, k) == kInf) continue;
      for (int b = 0; b < labels; ++b) {
        const double via = d(a, k) + d(k, b);
        if (via < d(a, b)) d(a, b) = via;
      }
    }
  }
  return d;
}

AStarResult path_to_cells(const DenseGrid& grid, const CellIndex& start,
                          const std::vector<CellIndex>& cells) {
  std::vector<std::uint8_t> goal(grid.size(), 0);
  for (const CellIndex& c : cells) {
    if (grid.contains(c)) goal[grid.linear(c)] = 1;
  }
  return nearest_path(grid, start, goal);
}

}  // namespace harmex::plan
