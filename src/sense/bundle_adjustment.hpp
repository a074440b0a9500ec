// Private: stereo bundle adjustment with Ceres Solver, the refinement step of the visual
// odometry (section V-2 uses the relative bundle adjustment of Sibley et al.; here a
// sliding window of keyframes whose oldest poses are held fixed to remove the gauge
// freedom). One observation is a rectified stereo measurement (u_left, v, u_right); its
// residual is the reprojection error in the left and the right image,
//   r = [fx X/Z + cx - u_l,  fy Y/Z + cy - v,  fx (X - b)/Z + cx - u_r] / sigma,
// with (X, Y, Z) the landmark in the camera's optical frame and b the baseline, under a
// Huber loss so that the few wrong matches that pass RANSAC cannot pull the solution.
// Motion-only refinement is the same problem with every landmark held fixed.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "harmex/sense/stereo_rig.hpp"

namespace harmex::sense::detail {

struct BaObservation {
  int pose = 0;      ///< index into BaProblem::T_camera_world
  int landmark = 0;  ///< index into BaProblem::points_world
  double u_left = 0.0, v = 0.0, u_right = 0.0;
  double sigma_px = 1.0;  ///< measurement standard deviation (the feature's scale)
};

struct BaProblem {
  std::vector<Eigen::Isometry3d> T_camera_world;  ///< maps world points into each camera
  std::vector<bool> pose_fixed;
  std::vector<Eigen::Vector3d> points_world;
  std::vector<bool> point_fixed;
  std::vector<BaObservation> observations;
};

struct BaOptions {
  double huber_px = 2.0;  ///< Huber loss scale on the whitened residual norm
  int max_iterations = 20;
  double function_tolerance = 1e-7;
};

struct BaSummary {
  bool usable = false;  ///< the solver returned a finite solution (converged or not)
  int iterations = 0;
  int skipped = 0;  ///< observations left out: behind their camera at the start
  double initial_cost = 0.0;
  double final_cost = 0.0;
  std::string message;
};

/// The whitened stereo residual of one observation (no loss applied).
Eigen::Vector3d stereo_residual(const StereoRig& rig, const Eigen::Isometry3d& T_camera_world,
                                const Eigen::Vector3d& point_world, const BaObservation& obs);

/// Refines the free poses and points in place (single-threaded, so the result is
/// deterministic). Leaves the problem unchanged if the solver fails.
BaSummary bundle_adjust(const StereoRig& rig, const BaOptions& options, BaProblem& problem);

}  // namespace harmex::sense::detail
