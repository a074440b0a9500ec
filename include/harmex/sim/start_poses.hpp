// Start poses drawn at random over a world's reachable free space, so that an exploration
// figure is a distribution over starts rather than one sample from the world's own start
// (`harmex bench --starts K`). Every planner gets the same draws, so runs pair by start.
#pragma once

#include <cstdint>
#include <vector>

#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world_spec.hpp"

namespace harmex::sim {

struct StartDrawParams {
  int count = 1;             ///< poses to draw, >= 1
  std::uint64_t seed = 0;    ///< with the same seed and world, the same poses
  double clearance_m = 0.4;  ///< no solid cell within this of the start's cell centre
  /// Throws InvalidArgument naming the field.
  void validate() const;
};

/// The reachable free cells of `truth` (its start's component, its start's layer in 2D)
/// whose centre is at least clearance_m from every solid cell and from the bounds' edge,
/// as lattice indices in the grid's order.
std::vector<Eigen::Vector3i> start_candidates(const GroundTruth& truth, double clearance_m);

/// `count` poses at distinct candidate cells' centres, drawn uniformly without replacement
/// (with replacement once every candidate is used), yaw uniform in [0, 360) degrees, pitch
/// 0. Throws InvalidArgument if no cell is clear enough (naming clearance_m). The same on
/// every machine (harmex/core/seeded_random.hpp).
std::vector<StartPose> draw_start_poses(const GroundTruth& truth, const StartDrawParams& params);

}  // namespace harmex::sim
