// The one interface every stereo matcher of harmex implements: a rectified greyscale pair
// in, a left-reference disparity image out (x_right = x_left - d). The matchers: SAD5, the
// multi-window matcher the paper uses (section V.1, after Hirschmueller, Innocent and
// Garibaldi, IJCV 2002); SAD1, the plain single window of the same area; and OpenCV's
// StereoBM and StereoSGBM as baselines.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>

namespace harmex::sense {

/// Which matcher make_stereo_matcher builds.
enum class MatcherKind { kSad5, kSad1, kBm, kSgbm };

const char* to_string(MatcherKind kind);
/// "sad5", "sad1", "bm", "sgbm"; throws InvalidArgument for anything else.
MatcherKind parse_matcher_kind(std::string_view name);

/// A stereo matcher. compute() returns a CV_32FC1 disparity image of the left image's size
/// in pixels, left image as reference; a pixel without a trustworthy match holds NaN
/// (never 0 or a negative number). Matchers keep scratch buffers between calls, so one
/// object must not be used by two threads at once.
class StereoMatcher {
 public:
  virtual ~StereoMatcher() = default;

  /// left, right: rectified, same size, CV_8UC1 (CV_8UC3 and CV_8UC4 are converted to
  /// grey). Throws InvalidArgument for an empty image, mismatched sizes or another type.
  virtual cv::Mat compute(const cv::Mat& left, const cv::Mat& right) = 0;

  /// Disparities searched are 0 .. num_disparities() - 1.
  virtual int num_disparities() const = 0;
  virtual MatcherKind kind() const = 0;
};

/// Checks a stereo pair at a library boundary and returns both as CV_8UC1 (no copy when
/// they already are). `who` prefixes the message: "sad5: left and right differ in size
/// (640x480 vs 320x240)".
void prepare_stereo_pair(const cv::Mat& left, const cv::Mat& right, const char* who,
                         cv::Mat& left_grey, cv::Mat& right_grey);

/// Turns OpenCV's fixed-point disparity (CV_16S, x16, invalid < min_disparity * 16) into
/// the harmex convention (CV_32F pixels, NaN invalid).
cv::Mat from_opencv_disparity(const cv::Mat& disparity_x16, int min_disparity = 0);

}  // namespace harmex::sense
