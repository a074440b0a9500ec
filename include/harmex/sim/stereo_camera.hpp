// The simulated stereo camera (issue 8; paper section VII-A: a Point Grey Bumblebee2,
// 65-degree horizontal field of view, 512x384, 12 cm baseline): renders the rectified left
// and right greyscale images of the world's textured solids and the left camera's true
// depth. Rays are cast in Embree packets of 8 per image row (rows split over num_threads
// threads, as the depth camera); each hit is shaded with the surface texture averaged over
// the pixel's footprint (2x2 points where the pixel's sub-rays meet the hit face's plane),
// which is what a camera's pixel integrates and keeps the texture's sharp cells from
// aliasing, at the cost of texture look-ups instead of more rays. Images are plain 8-bit
// buffers: sim does not depend on OpenCV.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <vector>

#include "harmex/core/camera.hpp"
#include "harmex/sim/camera_params.hpp"
#include "harmex/sim/surface_texture.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::sim {

/// An 8-bit greyscale image, row-major, no padding.
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;

  GreyImage() = default;
  GreyImage(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, 0) {}
  std::uint8_t& at(int u, int v) { return pixels[static_cast<std::size_t>(v) * width + u]; }
  std::uint8_t at(int u, int v) const { return pixels[static_cast<std::size_t>(v) * width + u]; }
};

/// One rendered stereo frame.
struct StereoFrame {
  GreyImage left, right;  ///< rectified: identical intrinsics, rows aligned
  DepthImage depth_left;  ///< true z-depth at the left pixel centres (NaN: the ray hit nothing)
};

class StereoCamera {
 public:
  /// Background grey where a ray hits nothing (flat, so nothing matches there).
  static constexpr std::uint8_t kSkyGrey = 200;

  /// Uses the stereo fields of params (stereo_width, stereo_height, hfov_deg, baseline_m,
  /// image_noise_grey). The world must outlive the camera. Noise draws come from
  /// std::mt19937_64(seed), in pixel order (left, then right) after the rays are cast, so
  /// the same seed and sequence of renders give the same images whatever num_threads is.
  /// Throws InvalidArgument for bad params ("camera.baseline_m: ...").
  StereoCamera(const World& world, const CameraParams& params, std::uint64_t seed,
               int num_threads = 2, const SurfaceTextureParams& texture = {});

  /// The pair seen from T_world_left (the left camera's optical frame; the right camera is
  /// baseline_m along its +x).
  StereoFrame render(const Eigen::Isometry3d& T_world_left);
  /// Only the images (no depth kept), e.g. for tracking between scans.
  void render_images(const Eigen::Isometry3d& T_world_left, GreyImage& left, GreyImage& right);

  /// The rectified intrinsics of both images.
  const PinholeIntrinsics& intrinsics() const { return intrinsics_; }
  double baseline_m() const { return params_.baseline_m; }
  const CameraParams& params() const { return params_; }
  const SurfaceTexture& texture() const { return texture_; }
  std::uint64_t rays_cast() const { return rays_cast_; }

 private:
  /// Shades one view; fills depth (z) when it is not null.
  void render_view(const Eigen::Isometry3d& T_world_camera, GreyImage& image, DepthImage* depth);
  void add_noise(GreyImage& image);

  const World* world_;
  CameraParams params_;
  PinholeIntrinsics intrinsics_;
  int num_threads_;
  SurfaceTexture texture_;
  std::vector<Eigen::Vector3d> unit_rays_;  ///< per pixel, camera frame
  std::mt19937_64 rng_;
  std::uint64_t rays_cast_ = 0;
};

}  // namespace harmex::sim
