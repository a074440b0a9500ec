// The simulated depth camera (paper section VII-A): a pinhole that casts one ray per pixel
// against the world's Embree scene (in packets of 8 per image row, rows split over
// num_threads threads) and reports z-depth, with optional stereo-like noise
// whose standard deviation grows with range squared (sigma_z = depth_noise * z^2, the
// behaviour of triangulated stereo depth z = f b / d with a constant disparity error).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <vector>

#include "harmex/core/camera.hpp"
#include "harmex/sim/camera_params.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::sim {

class DepthCamera {
 public:
  /// The world must outlive the camera and stay where it is (not be moved from). Noise
  /// draws come from std::mt19937_64(seed), in pixel order after the rays are cast, so the
  /// same seed and the same sequence of render calls give the same images whatever
  /// num_threads is. Throws InvalidArgument for bad params ("camera.hfov_deg: ...").
  DepthCamera(const World& world, const CameraParams& params, std::uint64_t seed,
              int num_threads = 2);

  /// Z-depth per pixel of the view from T_world_camera (optical frame: x right, y down,
  /// z forward). Rays go to infinity: depths beyond max_range_m are reported as they are;
  /// NaN only where a ray hits nothing. Each hit is pushed surface_bias_m into the surface.
  DepthImage render(const Eigen::Isometry3d& T_world_camera);

  const PinholeIntrinsics& intrinsics() const { return intrinsics_; }
  const CameraParams& params() const { return params_; }
  std::uint64_t rays_cast() const { return rays_cast_; }
  /// How far each hit is pushed into the surface along its ray (see kSurfaceBias_m).
  double surface_bias_m = kSurfaceBias_m;

 private:
  const World* world_;
  CameraParams params_;
  PinholeIntrinsics intrinsics_;
  int num_threads_;
  std::vector<Eigen::Vector3d> unit_rays_;  ///< per pixel, camera frame
  std::mt19937_64 rng_;
  std::uint64_t rays_cast_ = 0;
};

}  // namespace harmex::sim
