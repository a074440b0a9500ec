// Small worlds for the stereo and visual-odometry source tests: a closed textured room
// (tiny_room's size, 4.4 x 3.4 x 2.4 m at 0.2 m) with a partition, and a variant whose
// walls are blank (texture: none).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "harmex/sim/world_spec.hpp"

namespace harmex::testing {

/// The room; `blank_x_max_wall` makes the +x end wall blank, `all_blank` every solid.
inline sim::WorldSpec stereo_room(bool blank_x_max_wall = false, bool all_blank = false) {
  using B = Eigen::AlignedBox3d;
  using V = Eigen::Vector3d;
  sim::WorldSpec spec;
  spec.name = "stereo_room";
  spec.resolution_m = 0.2;
  spec.bounds = B(V(0, 0, 0), V(4.4, 3.4, 2.4));
  const double t = 0.2;
  const sim::Texture noise = all_blank ? sim::Texture::kNone : sim::Texture::kNoise;
  const sim::Texture end = blank_x_max_wall || all_blank ? sim::Texture::kNone : noise;
  spec.solids = {
      sim::BoxSolid{B(V(0, 0, 0), V(4.4, 3.4, t)), noise},      // floor
      sim::BoxSolid{B(V(0, 0, 2.2), V(4.4, 3.4, 2.4)), noise},  // ceiling
      sim::BoxSolid{B(V(0, 0, 0), V(t, 3.4, 2.4)), noise},      // x min wall
      sim::BoxSolid{B(V(4.2, 0, 0), V(4.4, 3.4, 2.4)), end},    // x max wall
      sim::BoxSolid{B(V(0, 0, 0), V(4.4, t, 2.4)), noise},      // y min wall
      sim::BoxSolid{B(V(0, 3.2, 0), V(4.4, 3.4, 2.4)), noise},  // y max wall
      sim::BoxSolid{B(V(2.0, 0, 0), V(2.2, 1.8, 2.4)), noise},  // partition with a doorway
      sim::BoxSolid{B(V(2.0, 2.6, 0), V(2.2, 3.4, 2.4)), noise},
  };
  spec.start.position = V(1.0, 1.0, 1.1);
  spec.camera.max_range_m = 4.0;
  return spec;
}

}  // namespace harmex::testing
