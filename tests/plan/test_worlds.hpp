// Test worlds and exploration helpers shared by the planner tests (defined in
// frontier_planner_test.cpp).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "harmex/explore/explorer.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/plan/planner.hpp"

namespace harmex::plan::testworlds {

struct RandomWorld {
  map::DenseGrid grid;
  Eigen::Vector3d sensor = Eigen::Vector3d::Zero();
};
struct ExploreOutcome {
  bool complete = false;  ///< the planner reported kNoFrontier
  int steps = 0;          ///< plans made
  double path_length_m = 0.0;
  std::size_t unknown_reachable_cells = 0;  ///< free cells of the truth never seen
};
/// 20 x 11 (x 5) cells, x <= 13 known free with a pillar, the rest unknown.
map::DenseGrid half_known_room(bool two_d);
/// A ball of seeded random known cells (15% occupied) around the sensor, unknown around.
RandomWorld random_partial_world(int seed, bool two_d);
/// Plans, moves to the path's end, looks along the view direction, scans; until done.
ExploreOutcome explore(Planner& planner, const PlannerConfig& config, bool two_d, int max_plans);
/// The full loop (Explorer, simulated depth camera) on a 4 x 3 x 2 m room with a
/// partition and a doorway, 0.2 m cells, 4 m range.
explore::ExplorationResult explore_small_room(Planner& planner, bool two_d);
/// The planner config of that room's camera.
PlannerConfig small_room_config(std::uint64_t seed);

}  // namespace harmex::plan::testworlds
