// The simulated camera's scans integrated into the map clear no voxel of a true solid, at the
// poses where OctoMap's own update did (explore, cave seed 2, 3D, the issue #19 soak bug).
#include <gtest/gtest.h>

#include "harmex/core/camera.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sim/world_generator.hpp"

namespace harmex::sim {
namespace {

struct ScanPose {
  Eigen::Vector3d position;
  double yaw_deg;
};

/// Solid cells (ground truth) that the map holds free after one scan from `pose`.
std::size_t solid_cells_cleared(const World& world, const GroundTruth& truth, const ScanPose& pose,
                                double min_clear_chord_fraction) {
  map::MapParams params;
  params.min_clear_chord_fraction = min_clear_chord_fraction;
  map::OccupancyMap map(params);
  DepthCamera camera(world, world.spec().camera, 0, 1);
  const Eigen::Isometry3d T = camera_pose(pose.position, pose.yaw_deg, 0.0);
  map.integrate_depth(camera.render(T), camera.intrinsics(), T, world.spec().camera.max_range_m);
  return truth.solid_cells_held_free(map);
}

TEST(ScanMapping, BeamsThroughAWallsSeamOrCornerClearNoneOfItsVoxels) {
  WorldGenParams gen;
  gen.kind = WorldKind::kCave;
  gen.seed = 2;
  gen.size_m = {10.2, 10.2, 3.2};
  const World world(generate_world(gen));
  const GroundTruth truth(world);
  // At a cell centre 0.5 m from a seam between two boxes, looking along it: the pixel
  // diagonal's beams run exactly through the seam.
  const ScanPose seam{{7.9, 9.5, 1.3}, 180.0};
  // Beams that hit a wall's corner: the 1 mm push into the surface clips a voxel beside it.
  const ScanPose corner{{2.04545331, 2.84545331, 2.5}, -126.193191};
  EXPECT_EQ(solid_cells_cleared(world, truth, seam, map::MapParams{}.min_clear_chord_fraction), 0u);
  EXPECT_EQ(solid_cells_cleared(world, truth, corner, map::MapParams{}.min_clear_chord_fraction),
            0u);
  // OctoMap's update clears a solid voxel at each; a chord under the 1 mm push, at the corner.
  EXPECT_GT(solid_cells_cleared(world, truth, seam, 0.0), 0u);
  EXPECT_GT(solid_cells_cleared(world, truth, corner, 0.0), 0u);
  EXPECT_GT(solid_cells_cleared(world, truth, corner, 1e-3), 0u);
}

}  // namespace
}  // namespace harmex::sim
