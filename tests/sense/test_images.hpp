// Synthetic stereo pairs with known disparities for the sense tests (seeded, so every run
// sees the same images).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

namespace harmex::sense::testing {

/// Random grey texture, lightly blurred so neighbouring pixels correlate as in a photo.
inline cv::Mat random_texture(int width, int height, std::uint64_t seed, double blur_sigma = 0.8) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> grey(0, 255);
  cv::Mat img(height, width, CV_8U);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x)
      img.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(grey(rng));
  }
  if (blur_sigma > 0.0) cv::GaussianBlur(img, img, cv::Size(0, 0), blur_sigma);
  return img;
}

/// The right image of a fronto-parallel plane at integer disparity d: right(x) = left(x + d),
/// so x_right = x_left - d. The d rightmost columns repeat the last one.
inline cv::Mat shift_left_by(const cv::Mat& left, int d) {
  cv::Mat right(left.size(), left.type());
  for (int y = 0; y < left.rows; ++y) {
    for (int x = 0; x < left.cols; ++x) {
      right.at<std::uint8_t>(y, x) = left.at<std::uint8_t>(y, std::min(x + d, left.cols - 1));
    }
  }
  return right;
}

/// A pair at a fractional disparity: a texture drawn `upsample` times larger is shifted by
/// `shift_fine` fine pixels and both views are averaged down (INTER_AREA), so the right
/// view is the left one moved by shift_fine / upsample pixels, band-limited like a camera.
inline void subpixel_pair(int width, int height, int shift_fine, int upsample, std::uint64_t seed,
                          cv::Mat& left, cv::Mat& right) {
  const int big_w = (width + 8) * upsample + shift_fine;
  const cv::Mat big = random_texture(big_w, height * upsample, seed, 1.5 * upsample);
  const cv::Mat l = big(cv::Rect(0, 0, width * upsample, height * upsample));
  const cv::Mat r = big(cv::Rect(shift_fine, 0, width * upsample, height * upsample));
  cv::resize(l, left, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  cv::resize(r, right, cv::Size(width, height), 0, 0, cv::INTER_AREA);
}

}  // namespace harmex::sense::testing
