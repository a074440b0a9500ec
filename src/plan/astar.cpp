#include "harmex/plan/astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>
#include <queue>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/map/frontier.hpp"

namespace harmex::plan {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

const char* to_string(AStarStatus s) {
  switch (s) {
    case AStarStatus::kFound:
      return "found";
    case AStarStatus::kNoPath:
      return "no_path";
    case AStarStatus::kBlockedGoal:
      return "blocked_goal";
    case AStarStatus::kOutside:
      return "outside";
    case AStarStatus::kExpansionLimit:
      return "expansion_limit";
  }
  return "unknown";
}

void AStarParams::validate() const {}

namespace {

struct Move {
  CellIndex d;
  double cost;  // cells
};

std::vector<Move> moves(const DenseGrid& grid, bool diagonal) {
  std::vector<Move> out;
  const int zr = grid.is_2d() ? 0 : 1;
  for (int dz = -zr; dz <= zr; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int n = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (n == 0 || (!diagonal && n > 1)) continue;
        out.push_back({CellIndex(dx, dy, dz), std::sqrt(static_cast<double>(n))});
      }
    }
  }
  return out;
}

// Distance in an empty grid, in cells, a lower bound on any path: the octile form takes
// sqrt(3) per 3-axis step, sqrt(2) per 2-axis step and 1 per face step.
double empty_grid_distance(const CellIndex& a, const CellIndex& b, bool diagonal) {
  int d[3] = {std::abs(a.x() - b.x()), std::abs(a.y() - b.y()), std::abs(a.z() - b.z())};
  if (!diagonal) return d[0] + d[1] + d[2];
  std::sort(d, d + 3);  // d[2] >= d[1] >= d[0]
  static const double kS2 = std::sqrt(2.0), kS3 = std::sqrt(3.0);
  return d[2] + (kS2 - 1.0) * d[1] + (kS3 - kS2) * d[0];
}

struct Node {
  double f;
  double g;
  std::size_t index;
};

// Lowest f first; among equal f the deeper node (larger g) first, then the lower index.
struct Worse {
  bool operator()(const Node& a, const Node& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.index > b.index;
  }
};

template <class Heuristic, class IsGoal>
AStarResult search(const DenseGrid& grid, const CellIndex& start, const AStarParams& params,
                   Heuristic heuristic, IsGoal is_goal) {
  params.validate();
  AStarResult result;
  const std::size_t n = grid.size();
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> parent(n, kNone);
  std::vector<std::uint8_t> closed(n, 0);
  const std::vector<Move> mv = moves(grid, params.diagonal);

  std::priority_queue<Node, std::vector<Node>, Worse> open;
  const std::size_t s = grid.linear(start);
  g[s] = 0.0;
  open.push({heuristic(start), 0.0, s});
  while (!open.empty()) {
    const Node node = open.top();
    open.pop();
    if (closed[node.index] || node.g > g[node.index]) continue;  // stale entry
    closed[node.index] = 1;
    ++result.expansions;
    const CellIndex c = grid.unlinear(node.index);
    if (is_goal(node.index)) {
      for (std::size_t i = node.index; i != kNone; i = parent[i]) {
        result.cells.push_back(grid.unlinear(i));
      }
      std::reverse(result.cells.begin(), result.cells.end());
      result.length_m = node.g * grid.cell_m();
      result.status = AStarStatus::kFound;
      return result;
    }
    if (params.max_expansions != 0 && result.expansions >= params.max_expansions) {
      result.status = AStarStatus::kExpansionLimit;
      return result;
    }
    for (const Move& m : mv) {
      const CellIndex nb = c + m.d;
      if (!grid.contains(nb)) continue;
      const std::size_t j = grid.linear(nb);
      if (closed[j] || !can_step(grid, c, m.d)) continue;
      const double ng = node.g + m.cost;
      if (ng < g[j]) {
        g[j] = ng;
        parent[j] = node.index;
        open.push({ng + heuristic(nb), ng, j});
      }
    }
  }
  result.status = AStarStatus::kNoPath;
  return result;
}

}  // namespace

bool can_step(const DenseGrid& grid, const CellIndex& from, const CellIndex& step) {
  // Every corner of the cube {from + e : e_i in {0, step_i}} but `from` itself must be free:
  // the segment between the centres crosses (or touches) exactly those cells.
  for (int mask = 1; mask < 8; ++mask) {
    CellIndex e = CellIndex::Zero();
    bool skip = false;
    for (int a = 0; a < 3; ++a) {
      if (mask & (1 << a)) {
        if (step[a] == 0) {
          skip = true;
          break;
        }
        e[a] = step[a];
      }
    }
    if (skip) continue;
    if (grid.state(from + e) != CellState::kFree) return false;
  }
  return true;
}

AStarResult astar(const DenseGrid& grid, const CellIndex& start, const CellIndex& goal,
                  const AStarParams& params) {
  params.validate();
  AStarResult result;
  if (!grid.contains(start) || !grid.contains(goal)) {
    result.status = AStarStatus::kOutside;
    return result;
  }
  if (start == goal) {
    result.status = AStarStatus::kFound;
    result.cells = {start};
    return result;
  }
  if (grid.state(goal) != CellState::kFree) {
    result.status = AStarStatus::kBlockedGoal;
    return result;
  }
  const std::size_t goal_index = grid.linear(goal);
  return search(
      grid, start, params,
      [&](const CellIndex& c) { return empty_grid_distance(c, goal, params.diagonal); },
      [&](std::size_t i) { return i == goal_index; });
}

AStarResult nearest_path(const DenseGrid& grid, const CellIndex& start,
                         const std::vector<std::uint8_t>& goal_mask, const AStarParams& params) {
  params.validate();
  if (goal_mask.size() != grid.size()) {
    throw InvalidArgument("nearest_path: goal_mask has " + std::to_string(goal_mask.size()) +
                          " entries, the grid " + std::to_string(grid.size()) + " cells");
  }
  AStarResult result;
  if (!grid.contains(start)) {
    result.status = AStarStatus::kOutside;
    return result;
  }
  if (std::none_of(goal_mask.begin(), goal_mask.end(), [](std::uint8_t v) { return v != 0; })) {
    result.status = AStarStatus::kBlockedGoal;
    return result;
  }
  // Dijkstra: A* with a zero heuristic, stopping at the first marked cell popped.
  return search(
      grid, start, params, [](const CellIndex&) { return 0.0; },
      [&](std::size_t i) { return goal_mask[i] != 0; });
}

std::vector<std::uint8_t> reachable_mask(const DenseGrid& grid, const CellIndex& start) {
  std::vector<std::uint8_t> mask(grid.size(), 0);
  if (!grid.contains(start)) return mask;
  const int n = map::num_face_neighbours(grid);
  std::deque<CellIndex> queue{start};
  mask[grid.linear(start)] = 1;
  while (!queue.empty()) {
    const CellIndex c = queue.front();
    queue.pop_front();
    for (int i = 0; i < n; ++i) {
      const CellIndex m = c + map::kFaceNeighbours[i];
      if (grid.state(m) != CellState::kFree) continue;  // outside reads as occupied
      const std::size_t j = grid.linear(m);
      if (mask[j]) continue;
      mask[j] = 1;
      queue.push_back(m);
    }
  }
  return mask;
}

double path_length_m(const DenseGrid& grid, const std::vector<CellIndex>& cells) {
  double length = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    length += (grid.center(cells[i]) - grid.center(cells[i - 1])).norm();
  }
  return length;
}

}  // namespace harmex::plan
