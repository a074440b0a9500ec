// Shortest paths over the free cells of a DenseGrid: A* to one goal, Dijkstra to the nearest
// of many, and the free-space component reachable from a cell. The frontier baseline of the
// paper (section VII-A) plans "using the A* algorithm over the occupancy grid" to the chosen
// pose; the nearest-frontier planner (Yamauchi) runs the wavefront to the closest frontier.
//
// Moves: the 26 neighbours (8 in a 2D grid) with Euclidean cost 1, sqrt(2) or sqrt(3) cells,
// or only the 6 (4) face neighbours. A move must not cut a corner: every cell of the unit
// cube the move spans (c + e, e_i in {0, d_i}) must be free, so the straight segment between
// the two cell centres, or from any point of the first cell to the second's centre, stays in
// free cells. The start cell is where the robot is: it is never tested, so a robot whose cell
// was inflated shut can still leave it. Everything else must be free (unknown blocks).
#pragma once

#include <cstdint>
#include <vector>

#include "harmex/map/dense_grid.hpp"

namespace harmex::plan {

struct AStarParams {
  /// 26 neighbours (8 in a 2D grid) if true; only the 6 (4) face neighbours if false.
  bool diagonal = true;
  /// Stop with kExpansionLimit after this many expansions; 0: no limit.
  std::uint64_t max_expansions = 0;
  /// Throws InvalidArgument naming the field (nothing can be wrong today; kept for symmetry).
  void validate() const;
};

enum class AStarStatus {
  kFound,           ///< cells holds a shortest path from start to goal
  kNoPath,          ///< the goal is not reachable through free cells
  kBlockedGoal,     ///< the goal cell is not free (or no goal cell is given)
  kOutside,         ///< start or goal lies outside the grid
  kExpansionLimit,  ///< gave up after max_expansions
};

const char* to_string(AStarStatus s);

struct AStarResult {
  AStarStatus status = AStarStatus::kNoPath;
  /// Start to goal inclusive; empty unless kFound.
  std::vector<map::CellIndex> cells;
  /// Length of the path through the cell centres, metres.
  double length_m = 0.0;
  /// Cells popped from the open list and expanded (the "A* expansions" of planning ops).
  std::uint64_t expansions = 0;
  bool found() const { return status == AStarStatus::kFound; }
};

/// A* from start to goal. The heuristic is the distance in an empty grid: the 3D octile
/// distance with diagonal moves (never below the Euclidean distance, so tighter, and still
/// admissible and consistent), the Manhattan distance without. The path found is a shortest
/// one; ties are broken by larger g, then lower linear index, so it is deterministic.
AStarResult astar(const map::DenseGrid& grid, const map::CellIndex& start,
                  const map::CellIndex& goal, const AStarParams& params = {});

/// Dijkstra from start to the nearest cell (by path length) whose goal_mask entry (indexed
/// by grid.linear) is non-zero; the start itself counts if it is marked. goal_mask must have
/// grid.size() entries (InvalidArgument otherwise). Only free goal cells can be reached.
AStarResult nearest_path(const map::DenseGrid& grid, const map::CellIndex& start,
                         const std::vector<std::uint8_t>& goal_mask,
                         const AStarParams& params = {});

/// True if the move from `from` by `step` (components in -1..1, not all 0; z must be 0 in a
/// 2D grid) is allowed: every cell of the cube it spans, except `from`, is free.
bool can_step(const map::DenseGrid& grid, const map::CellIndex& from, const map::CellIndex& step);

/// The free cells connected to start (face-connected; the same set A* reaches with
/// diagonal moves, since a diagonal move needs its face-connected cells free). The start is
/// included whatever its state. Returns one byte per cell (grid.linear), 1 = reachable.
std::vector<std::uint8_t> reachable_mask(const map::DenseGrid& grid, const map::CellIndex& start);

/// Length of a polyline through the centres of the given cells, metres.
double path_length_m(const map::DenseGrid& grid, const std::vector<map::CellIndex>& cells);

}  // namespace harmex::plan
