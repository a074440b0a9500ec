// The simulator's depth camera as the exploration loop's DepthSource.
#pragma once

#include "harmex/explore/depth_source.hpp"
#include "harmex/sim/depth_camera.hpp"

namespace harmex::sources {

class SimDepthSource : public explore::DepthSource {
 public:
  explicit SimDepthSource(sim::DepthCamera& camera) : camera_(camera) {}
  PinholeIntrinsics intrinsics() const override { return camera_.intrinsics(); }
  double max_range_m() const override { return camera_.params().max_range_m; }
  explore::Scan capture(const Eigen::Isometry3d& T_world_camera) override {
    return {camera_.render(T_world_camera), T_world_camera, true};
  }

 private:
  sim::DepthCamera& camera_;
};

}  // namespace harmex::sources
