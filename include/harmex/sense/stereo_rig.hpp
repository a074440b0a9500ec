// The rectified pinhole stereo model: two identical cameras, the right one displaced by
// baseline_m along the left camera's +x axis, rows aligned. A left pixel (u, v) with
// disparity d (pixels, x_right = x_left - d) sees the point at z = fx * baseline_m / d,
// x = (u - cx) z / fx, y = (v - cy) z / fy in the left camera's optical frame (x right,
// y down, z forward; harmex/core/camera.hpp). Invalid disparities (NaN, <= 0, or below
// min_disparity_px) stay invalid: they become NaN depth, never depth 0 or a wall at a
// maximum range.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "harmex/core/camera.hpp"

namespace harmex::sense {

class StereoMatcher;

/// A rectified stereo rig: the shared intrinsics of the rectified left and right images
/// and the baseline between them.
struct StereoRig {
  double fx = 0.0;  ///< focal length along x, pixels
  double fy = 0.0;  ///< focal length along y, pixels
  double cx = 0.0;  ///< principal point, pixels
  double cy = 0.0;
  double baseline_m = 0.0;  ///< distance between the optical centres, metres (> 0)

  /// Throws InvalidArgument naming the field.
  void validate() const;

  /// The rig of two cameras with intrinsics k, baseline_m apart.
  static StereoRig from_intrinsics(const PinholeIntrinsics& k, double baseline_m);
  /// The left camera's intrinsics for an image of the given size (for map integration).
  PinholeIntrinsics intrinsics(int width, int height) const;

  /// z = fx b / d; NaN for an invalid disparity (NaN, inf, <= 0).
  double depth_m(double disparity_px) const;
  /// d = fx b / z; NaN for an invalid depth.
  double disparity_px(double depth_m) const;
};

/// How disparities become depths.
struct DepthFromDisparityParams {
  /// Disparities at or below this (pixels) are invalid: the depth would be beyond any
  /// useful range, and d <= 0 has no depth at all. Must be >= 0.
  double min_disparity_px = 0.0;

  void validate() const;
};

/// Z-depth of every pixel of a CV_32F disparity image (NaN or negative = invalid).
/// Throws InvalidArgument for an empty or non-CV_32FC1 image or an invalid rig.
DepthImage disparity_to_depth(const cv::Mat& disparity_px, const StereoRig& rig,
                              const DepthFromDisparityParams& params = {});

/// The disparity image (CV_32FC1, NaN = invalid) that a depth image implies: the inverse
/// of disparity_to_depth, for tests and for rendering a stereo pair's ground truth.
cv::Mat depth_to_disparity(const DepthImage& depth, const StereoRig& rig);

/// The 3D points (left optical frame, metres) of the valid pixels, row by row, optionally
/// mapped by T_world_camera. Invalid pixels yield no point.
std::vector<Eigen::Vector3d> disparity_to_points(
    const cv::Mat& disparity_px, const StereoRig& rig, const DepthFromDisparityParams& params = {},
    const Eigen::Isometry3d& T_world_camera = Eigen::Isometry3d::Identity());

/// Matches a rectified pair with `matcher` and converts the disparities to depth: the one
/// call a depth sensor needs (left and right: 8-bit greyscale, same size).
DepthImage stereo_depth(StereoMatcher& matcher, const cv::Mat& left, const cv::Mat& right,
                        const StereoRig& rig, const DepthFromDisparityParams& params = {});

}  // namespace harmex::sense
