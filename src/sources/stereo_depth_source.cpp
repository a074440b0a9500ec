#include "harmex/sources/stereo_depth_source.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::sources {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// A cv::Mat header over a GreyImage (no copy; the matchers only read it).
cv::Mat as_mat(const sim::GreyImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC1,
                 const_cast<std::uint8_t*>(image.pixels.data()));
}

}  // namespace

void StereoDepthParams::validate() const {
  matcher.validate();
  discontinuities.validate();
  if (!(std::isfinite(min_disparity_px) && min_disparity_px >= 0.0)) {
    throw InvalidArgument("stereo.min_disparity_px: expected a number >= 0, got " +
                          num(min_disparity_px));
  }
  if (!(std::isfinite(noise_texture_factor) && noise_texture_factor >= 0.0)) {
    throw InvalidArgument("stereo.noise_texture_factor: expected a number >= 0, got " +
                          num(noise_texture_factor));
  }
  if (!(min_valid_fraction > 0.0 && min_valid_fraction <= 1.0)) {
    throw InvalidArgument("stereo.min_valid_fraction: expected a number in (0, 1], got " +
                          num(min_valid_fraction));
  }
  if (!(std::isfinite(max_block_spread) && max_block_spread >= 0.0)) {
    throw InvalidArgument("stereo.max_block_spread: expected a number >= 0, got " +
                          num(max_block_spread));
  }
  if (!(std::isfinite(surface_bias_m) && surface_bias_m >= 0.0)) {
    throw InvalidArgument("stereo.surface_bias_m: expected a number >= 0, got " +
                          num(surface_bias_m));
  }
}

StereoDepthSource::StereoDepthSource(sim::StereoCamera& camera, int depth_width, int depth_height,
                                     double max_range_m, const StereoDepthParams& params)
    : camera_(camera), params_(params), max_range_m_(max_range_m) {
  params_.validate();
  if (!(std::isfinite(max_range_m) && max_range_m > 0.0)) {
    throw InvalidArgument("StereoDepthSource: max_range_m must be positive, got " +
                          num(max_range_m));
  }
  rig_ = sense::StereoRig::from_intrinsics(camera_.intrinsics(), camera_.baseline_m());
  sense::StereoMatcherParams mp = params_.matcher;
  mp.sad5.min_texture = std::max(mp.sad5.min_texture,
                                 params_.noise_texture_factor * camera_.params().image_noise_grey);
  matcher_ = sense::make_stereo_matcher(mp);
  const PinholeIntrinsics& k = camera_.intrinsics();
  if (params_.downsample) {
    if (depth_width <= 0 || depth_height <= 0 || depth_width > k.width || depth_height > k.height) {
      throw InvalidArgument(
          "StereoDepthSource: the depth size " + std::to_string(depth_width) + "x" +
          std::to_string(depth_height) + " must be positive and at most the stereo size " +
          std::to_string(k.width) + "x" + std::to_string(k.height) +
          " (camera.width, camera.height vs camera.stereo_width, " + "camera.stereo_height)");
    }
    intrinsics_ = sense::scale_intrinsics(k, depth_width, depth_height);
  } else {
    intrinsics_ = k;
  }
  inverse_ray_norm_.resize(static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height);
  for (int v = 0; v < intrinsics_.height; ++v) {
    for (int u = 0; u < intrinsics_.width; ++u) {
      inverse_ray_norm_[static_cast<std::size_t>(v) * intrinsics_.width + u] =
          1.0 / intrinsics_.ray(u, v).norm();
    }
  }
}

StereoDepthSource::~StereoDepthSource() = default;

DepthImage StereoDepthSource::stereo_depth(const sim::GreyImage& left,
                                           const sim::GreyImage& right) {
  sense::DepthFromDisparityParams dp;
  dp.min_disparity_px = params_.min_disparity_px;
  cv::Mat disparity = matcher_->compute(as_mat(left), as_mat(right));
  sense::invalidate_near_discontinuities(disparity, params_.discontinuities);
  return sense::disparity_to_depth(disparity, rig_, dp);
}

DepthImage StereoDepthSource::measure(const sim::GreyImage& left, const sim::GreyImage& right) {
  DepthImage depth = stereo_depth(left, right);
  if (params_.downsample) {
    depth = sense::downsample_depth(depth, intrinsics_.width, intrinsics_.height,
                                    params_.min_valid_fraction, params_.max_block_spread);
  }
  if (params_.surface_bias_m > 0.0) {
    for (std::size_t i = 0; i < depth.depth_m.size(); ++i) {
      float& z = depth.depth_m[i];
      // Along the ray: z grows by bias * (z / range).
      if (DepthImage::is_valid(z)) {
        z = static_cast<float>(z + params_.surface_bias_m * inverse_ray_norm_[i]);
      }
    }
  }
  return depth;
}

explore::Scan StereoDepthSource::capture(const Eigen::Isometry3d& T_world_camera) {
  last_frame_ = camera_.render(T_world_camera);
  return {measure(last_frame_.left, last_frame_.right), T_world_camera, true};
}

}  // namespace harmex::sources
