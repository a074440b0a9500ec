// Pinhole camera model and depth images, shared by the simulator, the stereo pipeline and
// the map. Frames: the camera's optical frame has x right, y down, z forward; a pose
// T_world_camera maps optical-frame points into the world (z up).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace harmex {

/// Intrinsics of an undistorted pinhole camera, in pixels.
struct PinholeIntrinsics {
  int width = 128;
  int height = 96;
  double fx = 100.0;
  double fy = 100.0;
  double cx = 63.5;
  double cy = 47.5;

  /// Square pixels, principal point at the image centre, given a horizontal field of view.
  static PinholeIntrinsics from_hfov(int width, int height, double hfov_deg);

  /// Unit-z ray (x/z, y/z, 1) through the centre of pixel (u, v).
  Eigen::Vector3d ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }

  /// Throws InvalidArgument naming the field if a value is out of range.
  void validate() const;
};

/// A depth image: z-depth along the optical axis in metres, row-major. A pixel with no
/// measurement holds NaN (0 and inf are treated as invalid too when integrating).
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;

  DepthImage() = default;
  DepthImage(int w, int h);
  float& at(int u, int v) { return depth_m[static_cast<std::size_t>(v) * width + u]; }
  float at(int u, int v) const { return depth_m[static_cast<std::size_t>(v) * width + u]; }
  static bool is_valid(float d);
};

/// Camera pose from a position and a view direction: yaw about world +z from +x, pitch up
/// from the horizontal, roll 0. Returns T_world_camera for the optical frame.
Eigen::Isometry3d camera_pose(const Eigen::Vector3d& position, double yaw_deg, double pitch_deg);

/// The yaw and pitch (degrees) that look along a world direction (need not be unit).
void view_angles(const Eigen::Vector3d& direction, double& yaw_deg, double& pitch_deg);

/// Throws InvalidArgument if the pose has a NaN or a non-orthonormal rotation.
void validate_pose(const Eigen::Isometry3d& T_world_camera, const char* what);

}  // namespace harmex
