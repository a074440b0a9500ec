// Private: the pose of a frame from its matches with the local map, step 3 of the visual
// odometry (section V-2): RANSAC on the 3D-2D correspondences (cv::solvePnPRansac with
// EPnP: the iterative solver's planar start can put a wall-filled view behind the camera),
// then a motion-only refinement of the stereo reprojection error, Huber loss (Ceres), and
// last the plausibility of the pose against the prediction.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "bundle_adjustment.hpp"
#include "harmex/sense/stereo_rig.hpp"
#include "harmex/sense/visual_odometry.hpp"

namespace harmex::sense::detail {

/// The frame's matches with the local map: observations[m] (pose 0, landmark m) is the
/// frame's stereo measurement of the landmark at points_world[m].
struct Correspondences {
  std::vector<Eigen::Vector3d> points_world;
  std::vector<BaObservation> observations;
};

/// How far a pose lies from another: the translation and the rotation angle of
/// from^-1 * to.
struct PoseStep {
  double m = 0.0;
  double deg = 0.0;
};
PoseStep pose_step(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to);

/// The largest step from the predicted pose that a tracked frame may take.
struct StepLimits {
  double m = 0.0;
  double deg = 0.0;
};

struct PoseSolution {
  /// kOk, or why there is no pose: kRansacFailed (RANSAC, or too few inliers after the
  /// refinement), kImplausibleJump (too far from the prediction).
  VoStatus status = VoStatus::kOk;
  std::string message;  ///< why, when not kOk
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  int inliers = 0;           ///< correspondences consistent with the pose
  std::vector<char> inlier;  ///< per correspondence
};

class PoseSolver {
 public:
  PoseSolver(const StereoRig& rig, const VoParams& params);

  /// The plausibility limits: with odometry the prediction misses by its noise only.
  StepLimits limits(bool odometry) const;

  /// The pose of the frame. RANSAC runs in the frame of the keyframe at T_world_keyframe;
  /// the pose must lie within limits(odometry) of the predicted one.
  PoseSolution solve(const Correspondences& matches, const Eigen::Isometry3d& T_world_keyframe,
                     const Eigen::Isometry3d& predicted, bool odometry) const;

 private:
  bool ransac(const Correspondences& matches, const Eigen::Isometry3d& T_world_keyframe,
              Eigen::Isometry3d& T_camera_world, PoseSolution& out) const;
  bool refine(const Correspondences& matches, Eigen::Isometry3d& T_camera_world,
              PoseSolution& out) const;
  bool plausible(const Eigen::Isometry3d& predicted, bool odometry, PoseSolution& out) const;

  StereoRig rig_;
  VoParams params_;
};

}  // namespace harmex::sense::detail
