#include "harmex/sim/stereo_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "harmex/core/error.hpp"

namespace harmex::sim {

namespace {

/// Sub-pixel offsets of the footprint samples: a 2x2 grid over the pixel.
constexpr double kSub[4][2] = {{-0.25, -0.25}, {0.25, -0.25}, {-0.25, 0.25}, {0.25, 0.25}};

}  // namespace

StereoCamera::StereoCamera(const World& world, const CameraParams& params, std::uint64_t seed,
                           int num_threads, const SurfaceTextureParams& texture)
    : world_(&world),
      params_(params),
      intrinsics_(params.stereo_intrinsics()),
      num_threads_(std::max(1, num_threads)),
      texture_(texture),
      rng_(seed) {
  unit_rays_.reserve(static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height);
  for (int v = 0; v < intrinsics_.height; ++v) {
    for (int u = 0; u < intrinsics_.width; ++u) {
      unit_rays_.push_back(intrinsics_.ray(u, v).normalized());
    }
  }
}

StereoFrame StereoCamera::render(const Eigen::Isometry3d& T_world_left) {
  validate_pose(T_world_left, "StereoCamera::render");
  StereoFrame frame;
  frame.depth_left = DepthImage(intrinsics_.width, intrinsics_.height);
  render_view(T_world_left, frame.left, &frame.depth_left);
  Eigen::Isometry3d T_world_right = T_world_left;
  T_world_right.translation() += T_world_left.linear() * Eigen::Vector3d(baseline_m(), 0, 0);
  render_view(T_world_right, frame.right, nullptr);
  add_noise(frame.left);
  add_noise(frame.right);
  return frame;
}

void StereoCamera::render_images(const Eigen::Isometry3d& T_world_left, GreyImage& left,
                                 GreyImage& right) {
  validate_pose(T_world_left, "StereoCamera::render_images");
  render_view(T_world_left, left, nullptr);
  Eigen::Isometry3d T_world_right = T_world_left;
  T_world_right.translation() += T_world_left.linear() * Eigen::Vector3d(baseline_m(), 0, 0);
  render_view(T_world_right, right, nullptr);
  add_noise(left);
  add_noise(right);
}

void StereoCamera::render_view(const Eigen::Isometry3d& T_world_camera, GreyImage& image,
                               DepthImage* depth) {
  const int w = intrinsics_.width, h = intrinsics_.height;
  if (image.width != w || image.height != h) image = GreyImage(w, h);
  const Eigen::Matrix3d rotation = T_world_camera.linear();
  const Eigen::Vector3d origin = T_world_camera.translation();
  auto render_rows = [&](int first, int last) {
    const std::size_t wu = static_cast<std::size_t>(w);
    std::vector<Eigen::Vector3d> dirs(wu);
    std::vector<SurfaceHit> hits(wu);
    for (int v = first; v < last; ++v) {
      const std::size_t row = static_cast<std::size_t>(v) * wu;
      for (std::size_t u = 0; u < wu; ++u) dirs[u] = rotation * unit_rays_[row + u];
      world_->raycast_fan(origin, dirs.data(), wu, hits.data());
      std::uint8_t* out = &image.pixels[row];
      for (std::size_t u = 0; u < wu; ++u) {
        const SurfaceHit& hit = hits[u];
        if (!std::isfinite(hit.distance)) {
          out[u] = kSkyGrey;
          continue;
        }
        if (depth != nullptr) {
          depth->depth_m[row + u] = static_cast<float>(hit.distance * unit_rays_[row + u].z());
        }
        if (hit.texture == Texture::kNone) {
          out[u] = static_cast<std::uint8_t>(SurfaceTexture::kBlankGrey);
          continue;
        }
        // The pixel's footprint on the hit face's plane: where four sub-pixel rays meet it
        // (the plane through the hit point with the face normal; exact for planar faces).
        const Eigen::Vector3d p = origin + hit.distance * dirs[u];
        const double np = hit.normal.dot(p - origin);
        double sum = 0.0;
        for (const auto& s : kSub) {
          const Eigen::Vector3d d = rotation * intrinsics_.ray(static_cast<double>(u) + s[0],
                                                               static_cast<double>(v) + s[1]);
          const double nd = hit.normal.dot(d);
          const double t = nd != 0.0 ? np / nd : -1.0;
          // A grazing sub-ray (behind, or far beyond the hit) falls back to the hit point.
          const bool ok = t > 0.0 && t * d.norm() < 4.0 * hit.distance + 1.0;
          sum += texture_.grey(ok ? Eigen::Vector3d(origin + t * d) : p);
        }
        out[u] = static_cast<std::uint8_t>(std::clamp(0.25 * sum + 0.5, 0.0, 255.0));
      }
    }
  };
  const int threads = std::min(num_threads_, h);
  if (threads <= 1) {
    render_rows(0, h);
  } else {
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) {
      pool.emplace_back(render_rows, k * h / threads, (k + 1) * h / threads);
    }
    render_rows(0, h / threads);
    for (auto& t : pool) t.join();
  }
  rays_cast_ += unit_rays_.size();
}

void StereoCamera::add_noise(GreyImage& image) {
  if (params_.image_noise_grey <= 0.0) return;
  std::normal_distribution<double> normal(0.0, params_.image_noise_grey);
  for (std::uint8_t& g : image.pixels) {
    g = static_cast<std::uint8_t>(std::clamp(std::round(g + normal(rng_)), 0.0, 255.0));
  }
}

}  // namespace harmex::sim
