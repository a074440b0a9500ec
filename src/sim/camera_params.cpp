#include "harmex/sim/camera_params.hpp"

#include <cmath>
#include <string>

#include "harmex/core/error.hpp"
#include "sim/format.hpp"

namespace harmex::sim {

using detail::fmt;

namespace {
constexpr int kMaxPixels = 8192;  // per side; a typo like 128000 should not allocate GBs
}

PinholeIntrinsics CameraParams::intrinsics() const {
  validate();
  return PinholeIntrinsics::from_hfov(width, height, hfov_deg);
}

PinholeIntrinsics CameraParams::stereo_intrinsics() const {
  validate();
  return PinholeIntrinsics::from_hfov(stereo_width, stereo_height, hfov_deg);
}

void CameraParams::validate() const {
  if (width <= 0 || width > kMaxPixels) {
    throw InvalidArgument("camera.width: expected an integer in [1, " + std::to_string(kMaxPixels) +
                          "], got " + std::to_string(width));
  }
  if (height <= 0 || height > kMaxPixels) {
    throw InvalidArgument("camera.height: expected an integer in [1, " +
                          std::to_string(kMaxPixels) + "], got " + std::to_string(height));
  }
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) {
    throw InvalidArgument("camera.hfov_deg: expected a number in (0, 180), got " + fmt(hfov_deg));
  }
  if (!(std::isfinite(max_range_m) && max_range_m > 0.0)) {
    throw InvalidArgument("camera.max_range_m: expected a positive number, got " +
                          fmt(max_range_m));
  }
  if (!(std::isfinite(depth_noise) && depth_noise >= 0.0)) {
    throw InvalidArgument("camera.depth_noise: expected a number >= 0, got " + fmt(depth_noise));
  }
  if (!(std::isfinite(baseline_m) && baseline_m > 0.0 && baseline_m <= 10.0)) {
    throw InvalidArgument("camera.baseline_m: expected a number in (0, 10], got " +
                          fmt(baseline_m));
  }
  if (stereo_width < 16 || stereo_width > kMaxPixels) {
    throw InvalidArgument("camera.stereo_width: expected an integer in [16, " +
                          std::to_string(kMaxPixels) + "], got " + std::to_string(stereo_width));
  }
  if (stereo_height < 16 || stereo_height > kMaxPixels) {
    throw InvalidArgument("camera.stereo_height: expected an integer in [16, " +
                          std::to_string(kMaxPixels) + "], got " + std::to_string(stereo_height));
  }
  if (!(std::isfinite(image_noise_grey) && image_noise_grey >= 0.0 && image_noise_grey <= 100.0)) {
    throw InvalidArgument("camera.image_noise_grey: expected a number in [0, 100], got " +
                          fmt(image_noise_grey));
  }
}

}  // namespace harmex::sim
