// OpenCV's block matcher (StereoBM) and semi-global matcher (StereoSGBM) behind harmex's
// StereoMatcher interface, as baselines for SAD5.
//
// StereoBM's defaults are the comparison settings of scripts/middlebury_table.sh: the same
// post-filters as SAD5 at the same thresholds (left-right tolerance 1, uniqueness 10%),
// no texture threshold and no speckle filter (both only remove pixels, which the dense
// error counts as bad), and the block size that gave the lowest mean dense nonocc error
// over the four Middlebury pairs in a sweep of 7..21 (11: 18.0%; 9: 18.5%; 15: 18.3%).
// StereoSGBM keeps OpenCV's sample settings (samples/cpp/stereo_match.cpp).
#pragma once

#include <opencv2/calib3d.hpp>

#include "harmex/sense/stereo_matcher.hpp"

namespace harmex::sense {

/// cv::StereoBM settings. OpenCV needs num_disparities to be a multiple of 16: it is
/// rounded up. StereoBM marks the leftmost num_disparities + block/2 columns invalid.
struct BmParams {
  int num_disparities = 64;
  int block_size_px = 11;  ///< odd, 5..255
  int prefilter_cap = 31;  ///< OpenCV's default
  int texture_threshold = 0;
  int uniqueness_ratio_pct = 10;
  int speckle_window_px = 0;   ///< 0 disables the speckle filter
  int speckle_range_px = 32;   ///< in disparity units x16 (OpenCV's convention for BM)
  int disp12_max_diff_px = 1;  ///< left-right check; negative disables

  void validate() const;
};

/// cv::StereoSGBM settings; P1 and P2 of 0 mean OpenCV's sample choice 8 w^2 and 32 w^2.
struct SgbmParams {
  int num_disparities = 64;  ///< rounded up to a multiple of 16
  int block_size_px = 3;     ///< odd, 1..11
  int p1 = 0;
  int p2 = 0;
  int prefilter_cap = 63;
  int uniqueness_ratio_pct = 10;
  int speckle_window_px = 100;
  int speckle_range_px = 32;  ///< OpenCV multiplies it by 16
  int disp12_max_diff_px = 1;
  int mode = cv::StereoSGBM::MODE_SGBM;

  void validate() const;
};

class BmMatcher final : public StereoMatcher {
 public:
  explicit BmMatcher(const BmParams& params = {});
  cv::Mat compute(const cv::Mat& left, const cv::Mat& right) override;
  int num_disparities() const override { return matcher_->getNumDisparities(); }
  MatcherKind kind() const override { return MatcherKind::kBm; }

 private:
  cv::Ptr<cv::StereoBM> matcher_;
};

class SgbmMatcher final : public StereoMatcher {
 public:
  explicit SgbmMatcher(const SgbmParams& params = {});
  cv::Mat compute(const cv::Mat& left, const cv::Mat& right) override;
  int num_disparities() const override { return matcher_->getNumDisparities(); }
  MatcherKind kind() const override { return MatcherKind::kSgbm; }

 private:
  cv::Ptr<cv::StereoSGBM> matcher_;
};

}  // namespace harmex::sense
