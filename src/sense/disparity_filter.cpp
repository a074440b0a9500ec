#include "harmex/sense/disparity_filter.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::sense {

void DiscontinuityFilterParams::validate() const {
  if (radius_px < 0 || radius_px > 64) {
    throw InvalidArgument("discontinuity filter: radius_px must be in [0, 64], got " +
                          std::to_string(radius_px));
  }
  if (!(std::isfinite(jump_px) && jump_px > 0.0)) {
    throw InvalidArgument("discontinuity filter: jump_px must be positive, got " +
                          std::to_string(jump_px));
  }
}

int invalidate_near_discontinuities(cv::Mat& disparity_px, const DiscontinuityFilterParams& p) {
  p.validate();
  if (disparity_px.empty() || disparity_px.type() != CV_32FC1) {
    throw InvalidArgument("invalidate_near_discontinuities: expected a non-empty CV_32FC1 image");
  }
  if (p.radius_px == 0) return 0;
  // Invalid pixels must not look like jumps: below every disparity for the maximum, above
  // every disparity for the minimum.
  cv::Mat for_max = disparity_px.clone(), for_min = disparity_px.clone();
  const cv::Mat invalid = disparity_px != disparity_px;  // NaN
  for_max.setTo(-1e9f, invalid);
  for_min.setTo(1e9f, invalid);
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * p.radius_px + 1, 2 * p.radius_px + 1));
  cv::Mat local_max, local_min;
  cv::dilate(for_max, local_max, kernel, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::erode(for_min, local_min, kernel, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  int removed = 0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < disparity_px.rows; ++v) {
    float* d = disparity_px.ptr<float>(v);
    const float* hi = local_max.ptr<float>(v);
    const float* lo = local_min.ptr<float>(v);
    for (int u = 0; u < disparity_px.cols; ++u) {
      if (std::isnan(d[u])) continue;
      if (hi[u] - lo[u] > p.jump_px) {
        d[u] = nan;
        ++removed;
      }
    }
  }
  return removed;
}

}  // namespace harmex::sense
