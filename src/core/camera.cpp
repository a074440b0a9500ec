#include "harmex/core/camera.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}

PinholeIntrinsics PinholeIntrinsics::from_hfov(int width, int height, double hfov_deg) {
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) {
    throw InvalidArgument("camera: hfov_deg must be in (0, 180), got " + std::to_string(hfov_deg));
  }
  if (width <= 0 || height <= 0) {
    throw InvalidArgument("camera: width and height must be positive, got " +
                          std::to_string(width) + "x" + std::to_string(height));
  }
  PinholeIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * hfov_deg * kDegToRad);
  k.fy = k.fx;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

void PinholeIntrinsics::validate() const {
  if (width <= 0 || height <= 0) {
    throw InvalidArgument("camera: width and height must be positive");
  }
  if (!(std::isfinite(fx) && fx > 0.0 && std::isfinite(fy) && fy > 0.0)) {
    throw InvalidArgument("camera: focal lengths fx, fy must be positive and finite");
  }
  if (!(std::isfinite(cx) && std::isfinite(cy))) {
    throw InvalidArgument("camera: principal point cx, cy must be finite");
  }
}

DepthImage::DepthImage(int w, int h)
    : width(w),
      height(h),
      depth_m(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::quiet_NaN()) {}

bool DepthImage::is_valid(float d) { return std::isfinite(d) && d > 0.0f; }

Eigen::Isometry3d camera_pose(const Eigen::Vector3d& position, double yaw_deg, double pitch_deg) {
  const double yaw = yaw_deg * kDegToRad;
  const double pitch = pitch_deg * kDegToRad;
  const Eigen::Vector3d forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                                std::sin(pitch));
  const Eigen::Vector3d right(std::sin(yaw), -std::cos(yaw), 0.0);
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d r;
  r.col(0) = right;
  r.col(1) = down;
  r.col(2) = forward;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = position;
  return t;
}

void view_angles(const Eigen::Vector3d& direction, double& yaw_deg, double& pitch_deg) {
  const double horizontal = std::hypot(direction.x(), direction.y());
  yaw_deg = horizontal > 1e-12 ? std::atan2(direction.y(), direction.x()) / kDegToRad : 0.0;
  pitch_deg = std::atan2(direction.z(), horizontal) / kDegToRad;
}

void validate_pose(const Eigen::Isometry3d& t, const char* what) {
  if (!t.matrix().allFinite()) {
    throw InvalidArgument(std::string(what) + ": pose has a NaN or infinite entry");
  }
  const Eigen::Matrix3d r = t.linear();
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
      std::abs(r.determinant() - 1.0) > 1e-6) {
    throw InvalidArgument(std::string(what) + ": pose rotation is not a proper rotation");
  }
}

}  // namespace harmex
