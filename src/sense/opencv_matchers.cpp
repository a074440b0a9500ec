#include "harmex/sense/opencv_matchers.hpp"

#include <limits>

#include <string>

#include "harmex/core/error.hpp"

namespace harmex::sense {

namespace {
int round_up_16(int n) { return (n + 15) / 16 * 16; }

void check(bool ok, const char* who, const std::string& what) {
  if (!ok) throw InvalidArgument(std::string(who) + ": " + what);
}
}  // namespace

void BmParams::validate() const {
  check(num_disparities >= 1 && num_disparities <= 512, "bm",
        "num_disparities must be in [1, 512], got " + std::to_string(num_disparities));
  check(block_size_px >= 5 && block_size_px <= 255 && block_size_px % 2 == 1, "bm",
        "block_size_px must be odd in [5, 255], got " + std::to_string(block_size_px));
  check(prefilter_cap >= 1 && prefilter_cap <= 63, "bm",
        "prefilter_cap must be in [1, 63], got " + std::to_string(prefilter_cap));
  check(texture_threshold >= 0, "bm", "texture_threshold must be >= 0");
  check(uniqueness_ratio_pct >= 0, "bm", "uniqueness_ratio_pct must be >= 0");
  check(speckle_window_px >= 0 && speckle_range_px >= 0, "bm",
        "speckle_window_px and speckle_range_px must be >= 0");
}

void SgbmParams::validate() const {
  check(num_disparities >= 1 && num_disparities <= 512, "sgbm",
        "num_disparities must be in [1, 512], got " + std::to_string(num_disparities));
  check(block_size_px >= 1 && block_size_px <= 11 && block_size_px % 2 == 1, "sgbm",
        "block_size_px must be odd in [1, 11], got " + std::to_string(block_size_px));
  check(p1 >= 0 && p2 >= 0 && (p1 == 0 || p2 == 0 || p2 > p1), "sgbm",
        "p1 and p2 must be >= 0 with p2 > p1");
  check(prefilter_cap >= 1, "sgbm", "prefilter_cap must be >= 1");
  check(uniqueness_ratio_pct >= 0, "sgbm", "uniqueness_ratio_pct must be >= 0");
  check(speckle_window_px >= 0 && speckle_range_px >= 0, "sgbm",
        "speckle_window_px and speckle_range_px must be >= 0");
}

BmMatcher::BmMatcher(const BmParams& p) {
  p.validate();
  matcher_ = cv::StereoBM::create(round_up_16(p.num_disparities), p.block_size_px);
  matcher_->setPreFilterCap(p.prefilter_cap);
  matcher_->setTextureThreshold(p.texture_threshold);
  matcher_->setUniquenessRatio(p.uniqueness_ratio_pct);
  matcher_->setSpeckleWindowSize(p.speckle_window_px);
  matcher_->setSpeckleRange(p.speckle_range_px);
  matcher_->setDisp12MaxDiff(p.disp12_max_diff_px);
  matcher_->setMinDisparity(0);
}

cv::Mat BmMatcher::compute(const cv::Mat& left, const cv::Mat& right) {
  cv::Mat l, r, d;
  prepare_stereo_pair(left, right, "bm", l, r);
  const int block = matcher_->getBlockSize();
  if (l.cols < block || l.rows < block) {
    throw InvalidArgument("bm: image " + std::to_string(l.cols) + "x" + std::to_string(l.rows) +
                          " is smaller than the " + std::to_string(block) + "-pixel block");
  }
  try {
    matcher_->compute(l, r, d);
  } catch (const cv::Exception& e) {
    throw InvalidArgument(std::string("bm: OpenCV refused the pair: ") + e.err);
  }
  return from_opencv_disparity(d, 0);
}

SgbmMatcher::SgbmMatcher(const SgbmParams& p) {
  p.validate();
  const int area = p.block_size_px * p.block_size_px;
  matcher_ = cv::StereoSGBM::create(0, round_up_16(p.num_disparities), p.block_size_px,
                                    p.p1 > 0 ? p.p1 : 8 * area, p.p2 > 0 ? p.p2 : 32 * area,
                                    p.disp12_max_diff_px, p.prefilter_cap, p.uniqueness_ratio_pct,
                                    p.speckle_window_px, p.speckle_range_px, p.mode);
}

cv::Mat SgbmMatcher::compute(const cv::Mat& left, const cv::Mat& right) {
  cv::Mat l, r, d;
  prepare_stereo_pair(left, right, "sgbm", l, r);
  // A pair no wider than the disparity range has no pixel with a full range to search:
  // OpenCV's MODE_SGBM returns it all invalid, but its 3-way mode sizes a buffer by width -
  // num_disparities and hands the negative size to its allocator (found by fuzz/fuzz_stereo:
  // an 11-pixel-wide pair at 16 disparities). Every mode answers as MODE_SGBM does.
  if (l.cols <= matcher_->getNumDisparities()) {
    return cv::Mat(l.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  }
  try {
    matcher_->compute(l, r, d);
  } catch (const cv::Exception& e) {
    throw InvalidArgument(std::string("sgbm: OpenCV refused the pair: ") + e.err);
  }
  return from_opencv_disparity(d, 0);
}

}  // namespace harmex::sense
