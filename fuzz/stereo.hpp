// The stereo matchers (sense::make_stereo_matcher and StereoMatcher::compute) on one input:
// the first bytes pick the matcher, its parameters (in and out of their valid ranges), the
// image sizes (up to 48 x 32, the right one sometimes different, sometimes empty) and the
// pixel type; the rest fills the pixels. Any input either gives a disparity image of the
// left image's size, NaN or in [0, num_disparities), or is rejected with a harmex::Error.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <opencv2/core.hpp>

#include "fuzz_input.hpp"
#include "harmex/sense/matcher_factory.hpp"

namespace harmex::fuzz {

namespace stereo_detail {

inline int pixel_type(int code) {
  switch (code) {
    case 0:
      return CV_8UC3;
    case 1:
      return CV_8UC4;
    case 2:
      return CV_16UC1;
    default:
      return CV_8UC1;
  }
}

inline cv::Mat image(int width, int height, int type, ByteCursor& in) {
  if (width == 0 || height == 0) return {};
  cv::Mat m(height, width, type);
  const std::size_t bytes = m.total() * m.elemSize();
  // m is continuous: fill it from the rest of the input (zeros once that runs out).
  for (std::size_t i = 0; i < bytes; ++i) m.data[i] = in.u8();
  return m;
}

}  // namespace stereo_detail

inline Outcome stereo(const std::uint8_t* data, std::size_t size) {
  using stereo_detail::image;
  using stereo_detail::pixel_type;
  ByteCursor in(data, size);
  sense::StereoMatcherParams p;
  p.kind = static_cast<sense::MatcherKind>(in.u8() % 4);
  p.num_disparities = in.in_range(-1, 80);
  p.sad5.window_width_px = in.in_range(-1, 53);
  p.sad5.window_height_px = in.in_range(-1, 53);
  p.sad5.corner_shift_x_px = in.in_range(-1, 66);
  p.sad5.corner_shift_y_px = in.in_range(-1, 66);
  p.sad5.prefilter = static_cast<sense::Prefilter>(in.u8() % 3);
  p.sad5.prefilter_cap = in.in_range(0, 64);
  p.sad5.lr_tolerance_px = in.in_range(-1, 4);
  p.sad5.uniqueness_ratio_pct = in.in_range(-1, 101);
  p.sad5.min_texture = in.in_range(-1, 40) / 10.0;
  p.sad5.subpixel = (in.u8() & 1) != 0;
  p.bm.block_size_px = in.in_range(3, 33);
  p.bm.prefilter_cap = in.in_range(0, 64);
  p.bm.texture_threshold = in.in_range(-1, 50);
  p.bm.uniqueness_ratio_pct = in.in_range(-1, 50);
  p.bm.speckle_window_px = in.in_range(-1, 50);
  p.bm.speckle_range_px = in.in_range(-1, 64);
  p.bm.disp12_max_diff_px = in.in_range(-1, 4);
  p.sgbm.block_size_px = in.in_range(0, 13);
  p.sgbm.p1 = in.in_range(0, 600);
  p.sgbm.p2 = in.in_range(0, 2400);
  p.sgbm.prefilter_cap = in.in_range(0, 64);
  p.sgbm.uniqueness_ratio_pct = in.in_range(-1, 50);
  p.sgbm.speckle_window_px = in.in_range(-1, 200);
  p.sgbm.speckle_range_px = in.in_range(-1, 64);
  p.sgbm.disp12_max_diff_px = in.in_range(-1, 4);
  p.sgbm.mode = in.in_range(0, 3);
  const int width = in.in_range(0, 48);
  const int height = in.in_range(0, 32);
  const int type = pixel_type(in.u8() % 8);
  const std::uint8_t shape = in.u8();
  const int right_width = (shape & 1) != 0 ? in.in_range(0, 48) : width;
  const int right_height = (shape & 2) != 0 ? in.in_range(0, 32) : height;
  const int right_type = (shape & 4) != 0 ? pixel_type(in.u8() % 8) : type;
  const cv::Mat left = image(width, height, type, in);
  const cv::Mat right = image(right_width, right_height, right_type, in);
  return run_reader([&] {
    const auto matcher = sense::make_stereo_matcher(p);
    const cv::Mat d = matcher->compute(left, right);
    require(d.type() == CV_32FC1 && d.rows == left.rows && d.cols == left.cols,
            "the disparity image is CV_32FC1 of the left image's size");
    const float max_d = static_cast<float>(matcher->num_disparities());
    for (int y = 0; y < d.rows; ++y) {
      for (int x = 0; x < d.cols; ++x) {
        const float v = d.at<float>(y, x);
        require(std::isnan(v) || (v >= 0.0f && v < max_d),
                "a disparity is NaN or in [0, num_disparities)");
      }
    }
  });
}

}  // namespace harmex::fuzz
