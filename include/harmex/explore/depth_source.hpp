// Where the exploration loop's depth comes from (paper section II, "Scan"): an interface the
// loop calls at every scan pose, implemented by the simulator's depth camera, the rendered
// stereo pipeline and stereo with visual odometry (harmex::sources). The loop knows nothing
// of which one it runs.
#pragma once

#include <Eigen/Geometry>

#include "harmex/core/camera.hpp"

namespace harmex::explore {

/// One scan from a DepthSource: the depth image and the pose it is integrated at and
/// planned from. That is the true pose for a source that knows it (the simulator), or the
/// source's own estimate (visual odometry, paper section V-2).
struct Scan {
  DepthImage depth;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  /// False if the source lost its pose (e.g. tracking failed on a blank view): the depth is
  /// not integrated and the loop keeps its last pose.
  bool pose_valid = true;
};

/// Where depth comes from. The loop moves the true camera; capture() is called at every scan
/// pose and pass_through() at the poses in between (every pass_spacing_m() and
/// pass_spacing_deg() of motion), so a source that tracks its own pose sees the motion in
/// small steps. Both take the true pose T_world_camera (the simulator renders from it).
class DepthSource {
 public:
  virtual ~DepthSource() = default;
  virtual PinholeIntrinsics intrinsics() const = 0;
  virtual double max_range_m() const = 0;
  virtual Scan capture(const Eigen::Isometry3d& T_world_camera) = 0;
  /// A pose the camera passes between scans; sources that do not track ignore it.
  virtual void pass_through(const Eigen::Isometry3d& /*T_world_camera*/) {}
  /// Spacing of pass_through() calls along the motion; 0: none (the default).
  virtual double pass_spacing_m() const { return 0.0; }
  virtual double pass_spacing_deg() const { return 0.0; }
};

}  // namespace harmex::explore
