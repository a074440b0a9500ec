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

PinholeIntrinsics scale_intrinsics(const PinholeIntrinsics& k, int width, int height) {
  const double sx = static_cast<double>(width) / k.width;
  const double sy = static_cast<double>(height) / k.height;
  PinholeIntrinsics out = k;
  out.width = width;
  out.height = height;
  out.fx = k.fx * sx;
  out.fy = k.fy * sy;
  // Pixel centres: u_out + 0.5 = (u_in + 0.5) * sx.
  out.cx = (k.cx + 0.5) * sx - 0.5;
  out.cy = (k.cy + 0.5) * sy - 0.5;
  return out;
}

DepthImage downsample_depth(const DepthImage& depth, int out_width, int out_height,
                            double min_valid_fraction, double max_spread) {
  if (out_width <= 0 || out_height <= 0 || out_width > depth.width || out_height > depth.height) {
    throw InvalidArgument("downsample_depth: cannot bring a " + std::to_string(depth.width) + "x" +
                          std::to_string(depth.height) + " image to " + std::to_string(out_width) +
                          "x" + std::to_string(out_height));
  }
  DepthImage out(out_width, out_height);
  struct Sample {
    double du, dv, w;  // offset from the block's centre (input pixels), inverse depth
  };
  std::vector<Sample> block;
  const double sx = static_cast<double>(depth.width) / out_width;
  const double sy = static_cast<double>(depth.height) / out_height;
  for (int V = 0; V < out_height; ++V) {
    const int v0 = V * depth.height / out_height, v1 = (V + 1) * depth.height / out_height;
    const double vc = (V + 0.5) * sy - 0.5;  // the output pixel centre, input coordinates
    for (int U = 0; U < out_width; ++U) {
      const int u0 = U * depth.width / out_width, u1 = (U + 1) * depth.width / out_width;
      const double uc = (U + 0.5) * sx - 0.5;
      block.clear();
      for (int v = v0; v < v1; ++v) {
        for (int u = u0; u < u1; ++u) {
          const float z = depth.at(u, v);
          if (DepthImage::is_valid(z) && z > 0.0f) block.push_back({u - uc, v - vc, 1.0 / z});
        }
      }
      const double size = static_cast<double>((v1 - v0) * (u1 - u0));
      if (block.size() < 3 || static_cast<double>(block.size()) < min_valid_fraction * size) {
        continue;
      }
      // Inverse depth is linear in the pixel coordinates on a plane (it is disparity / f b):
      // fit w = a + b du + c dv and take a, the plane's depth on the centre ray.
      Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
      Eigen::Vector3d atb = Eigen::Vector3d::Zero();
      for (const Sample& s : block) {
        const Eigen::Vector3d row(1.0, s.du, s.dv);
        ata += row * row.transpose();
        atb += row * s.w;
      }
      const Eigen::Vector3d x = ata.ldlt().solve(atb);
      if (!x.allFinite() || !(x[0] > 0.0)) continue;
      // Not a plane (a silhouette, a corner, a wrong match): no depth.
      double worst = 0.0;
      for (const Sample& s : block) {
        worst = std::max(worst, std::abs(x[0] + x[1] * s.du + x[2] * s.dv - s.w));
      }
      if (worst > max_spread * x[0]) continue;
      out.at(U, V) = static_cast<float>(1.0 / x[0]);
    }
  }
  return out;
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
    intrinsics_ = scale_intrinsics(k, depth_width, depth_height);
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
    depth = downsample_depth(depth, intrinsics_.width, intrinsics_.height,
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
