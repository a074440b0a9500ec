// Scoring a disparity image against ground truth in the Middlebury way (Scharstein and
// Szeliski, IJCV 2002): the percentage of bad pixels, |d - d_gt| > 1, over a mask. Two
// readings: dense, where a pixel without a disparity counts as bad, and sparse, among
// the pixels that have one, with the density (the fraction of evaluated pixels that have
// one). Also the loaders for the Middlebury pairs and the disparity image writers.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace harmex::sense {

struct DisparityErrors {
  std::int64_t evaluated = 0;  ///< mask pixels with known ground truth
  std::int64_t valid = 0;      ///< of those, pixels with a (finite) disparity
  std::int64_t bad = 0;        ///< of the valid ones, |d - d_gt| > threshold

  /// Invalid pixels count as bad. 0 when nothing was evaluated.
  double bad_dense_pct() const;
  /// Among valid pixels only. 0 when none is valid.
  double bad_sparse_pct() const;
  /// valid / evaluated, in percent.
  double density_pct() const;
};

/// disparity: CV_32FC1 (NaN or < 0 = invalid); gt_px: CV_32FC1 ground truth in pixels,
/// NaN = unknown; mask: CV_8UC1, 255 = evaluate (empty: every pixel). Throws
/// InvalidArgument for mismatched sizes or types.
DisparityErrors evaluate_disparity(const cv::Mat& disparity, const cv::Mat& gt_px,
                                   const cv::Mat& mask = cv::Mat(), double bad_threshold_px = 1.0);

/// Reads a ground-truth PNG that stores disparity x scale (0 = unknown) as CV_32F pixels
/// with NaN for unknown. Throws IoError if unreadable, InvalidArgument for scale <= 0.
cv::Mat load_ground_truth(const std::string& path, double scale);
/// Reads an evaluation mask (any PNG depth, paletted too) as CV_8UC1 grey. Throws IoError.
cv::Mat load_mask(const std::string& path);
/// Reads an image as 8-bit grey. Throws IoError naming the file.
cv::Mat load_grey(const std::string& path);

/// One Middlebury pair as shipped in shared/data/middlebury/<name>/.
struct MiddleburyPair {
  std::string name;
  cv::Mat left, right;        ///< CV_8UC1
  cv::Mat gt_px;              ///< CV_32F, NaN unknown
  cv::Mat nonocc, all, disc;  ///< CV_8UC1, 255 = evaluated
  double gt_scale = 1.0;
  int max_disparity = 0;  ///< from info.txt (disparities 0 .. max_disparity)
};

/// Loads imL.png, imR.png, groundtruth.png, nonocc/all/disc.png and info.txt (scale, then
/// the largest disparity). Throws IoError or ParseError naming the file.
MiddleburyPair load_middlebury(const std::string& dir);

/// Disparity as 16-bit PNG data: round(d x scale), 0 = invalid (d <= 0 reads as invalid
/// too, as in the Middlebury files); values above 65535 saturate.
cv::Mat encode_disparity_u16(const cv::Mat& disparity, double scale);
/// A colour preview (OpenCV's JET map over 0 .. max_disparity_px, invalid black).
cv::Mat colorize_disparity(const cv::Mat& disparity, double max_disparity_px);

}  // namespace harmex::sense
