#include "harmex/sim/depth_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "harmex/core/error.hpp"

namespace harmex::sim {

DepthCamera::DepthCamera(const World& world, const CameraParams& params, std::uint64_t seed,
                         int num_threads)
    : world_(&world),
      params_(params),
      intrinsics_(params.intrinsics()),
      num_threads_(std::max(1, num_threads)),
      rng_(seed) {
  unit_rays_.reserve(static_cast<std::size_t>(params_.width) * params_.height);
  for (int v = 0; v < params_.height; ++v) {
    for (int u = 0; u < params_.width; ++u) {
      unit_rays_.push_back(intrinsics_.ray(u, v).normalized());
    }
  }
}

DepthImage DepthCamera::render(const Eigen::Isometry3d& T_world_camera) {
  validate_pose(T_world_camera, "DepthCamera::render");
  if (!(std::isfinite(surface_bias_m) && surface_bias_m >= 0.0)) {
    throw InvalidArgument("DepthCamera: surface_bias_m must be >= 0");
  }
  DepthImage image(params_.width, params_.height);
  const Eigen::Matrix3d rotation = T_world_camera.linear();
  const Eigen::Vector3d origin = T_world_camera.translation();
  const int rows = params_.height;
  auto render_rows = [&](int first, int last) {
    const std::size_t w = static_cast<std::size_t>(params_.width);
    std::vector<Eigen::Vector3d> dirs(w);
    std::vector<double> t(w);
    for (int v = first; v < last; ++v) {
      const std::size_t row = static_cast<std::size_t>(v) * w;
      for (std::size_t u = 0; u < w; ++u) dirs[u] = rotation * unit_rays_[row + u];
      world_->raycast_fan(origin, dirs.data(), w, t.data());
      for (std::size_t u = 0; u < w; ++u) {
        // z-depth of the hit pushed along the ray into the surface.
        if (std::isfinite(t[u])) {
          image.depth_m[row + u] =
              static_cast<float>((t[u] + surface_bias_m) * unit_rays_[row + u].z());
        }
      }
    }
  };
  const int threads = std::min(num_threads_, rows);
  if (threads <= 1) {
    render_rows(0, rows);
  } else {
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) {
      pool.emplace_back(render_rows, k * rows / threads, (k + 1) * rows / threads);
    }
    render_rows(0, rows / threads);
    for (auto& t : pool) t.join();
  }
  rays_cast_ += unit_rays_.size();

  // Noise after the (parallel) ray casting, in pixel order, so it is deterministic.
  if (params_.depth_noise > 0.0) {
    std::normal_distribution<double> normal(0.0, 1.0);
    for (float& z : image.depth_m) {
      if (!std::isfinite(z)) continue;
      const double zd = z;
      const double noisy = zd + params_.depth_noise * zd * zd * normal(rng_);
      z = noisy > 0.0 ? static_cast<float>(noisy) : std::numeric_limits<float>::quiet_NaN();
    }
  }
  return image;
}

}  // namespace harmex::sim
