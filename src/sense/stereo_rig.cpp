#include "harmex/sense/stereo_rig.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/sense/stereo_matcher.hpp"

namespace harmex::sense {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void check_disparity(const cv::Mat& d, const char* who) {
  if (d.empty()) throw InvalidArgument(std::string(who) + ": disparity image is empty");
  if (d.type() != CV_32FC1) {
    throw InvalidArgument(std::string(who) + ": disparity image must be CV_32FC1, got type " +
                          std::to_string(d.type()));
  }
}
}  // namespace

void StereoRig::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(fx) || !positive(fy)) {
    throw InvalidArgument("stereo rig: fx and fy must be positive and finite");
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    throw InvalidArgument("stereo rig: cx and cy must be finite");
  }
  if (!positive(baseline_m)) {
    throw InvalidArgument("stereo rig: baseline_m must be positive and finite, got " +
                          std::to_string(baseline_m));
  }
}

StereoRig StereoRig::from_intrinsics(const PinholeIntrinsics& k, double baseline_m) {
  k.validate();
  StereoRig rig{k.fx, k.fy, k.cx, k.cy, baseline_m};
  rig.validate();
  return rig;
}

PinholeIntrinsics StereoRig::intrinsics(int width, int height) const {
  PinholeIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = fx;
  k.fy = fy;
  k.cx = cx;
  k.cy = cy;
  k.validate();
  return k;
}

double StereoRig::depth_m(double d) const {
  return (std::isfinite(d) && d > 0.0) ? fx * baseline_m / d
                                       : std::numeric_limits<double>::quiet_NaN();
}

double StereoRig::disparity_px(double z) const {
  return (std::isfinite(z) && z > 0.0) ? fx * baseline_m / z
                                       : std::numeric_limits<double>::quiet_NaN();
}

void DepthFromDisparityParams::validate() const {
  if (!(std::isfinite(min_disparity_px) && min_disparity_px >= 0.0)) {
    throw InvalidArgument("depth from disparity: min_disparity_px must be finite and >= 0");
  }
}

DepthImage disparity_to_depth(const cv::Mat& disparity_px, const StereoRig& rig,
                              const DepthFromDisparityParams& params) {
  check_disparity(disparity_px, "disparity_to_depth");
  rig.validate();
  params.validate();
  DepthImage depth(disparity_px.cols, disparity_px.rows);
  const double fb = rig.fx * rig.baseline_m;
  const float dmin = static_cast<float>(params.min_disparity_px);
  for (int v = 0; v < disparity_px.rows; ++v) {
    const float* d = disparity_px.ptr<float>(v);
    for (int u = 0; u < disparity_px.cols; ++u) {
      // NaN fails both comparisons and stays invalid, as do d <= 0 and d <= dmin.
      depth.at(u, v) = (d[u] > 0.0f && d[u] > dmin && std::isfinite(d[u]))
                           ? static_cast<float>(fb / d[u])
                           : kNaN;
    }
  }
  return depth;
}

cv::Mat depth_to_disparity(const DepthImage& depth, const StereoRig& rig) {
  rig.validate();
  if (depth.width <= 0 || depth.height <= 0 ||
      depth.depth_m.size() != static_cast<std::size_t>(depth.width) * depth.height) {
    throw InvalidArgument("depth_to_disparity: depth image is empty or inconsistent");
  }
  cv::Mat out(depth.height, depth.width, CV_32F);
  const double fb = rig.fx * rig.baseline_m;
  for (int v = 0; v < depth.height; ++v) {
    float* o = out.ptr<float>(v);
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      o[u] = DepthImage::is_valid(z) ? static_cast<float>(fb / z) : kNaN;
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> disparity_to_points(const cv::Mat& disparity_px, const StereoRig& rig,
                                                 const DepthFromDisparityParams& params,
                                                 const Eigen::Isometry3d& T_world_camera) {
  const DepthImage depth = disparity_to_depth(disparity_px, rig, params);
  std::vector<Eigen::Vector3d> points;
  points.reserve(depth.depth_m.size());
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const double z = depth.at(u, v);
      if (!DepthImage::is_valid(static_cast<float>(z))) continue;
      const Eigen::Vector3d p((u - rig.cx) * z / rig.fx, (v - rig.cy) * z / rig.fy, z);
      points.push_back(T_world_camera * p);
    }
  }
  return points;
}

DepthImage stereo_depth(StereoMatcher& matcher, const cv::Mat& left, const cv::Mat& right,
                        const StereoRig& rig, const DepthFromDisparityParams& params) {
  return disparity_to_depth(matcher.compute(left, right), rig, params);
}

}  // namespace harmex::sense
