// The StereoMatcher interface over every matcher, and disparity scoring.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "harmex/core/error.hpp"
#include "harmex/sense/disparity_eval.hpp"
#include "harmex/sense/matcher_factory.hpp"
#include "sense/test_images.hpp"

namespace harmex::sense {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(StereoMatchers, EveryMatcherFindsAShiftAndMarksInvalidAsNaN) {
  const cv::Mat left = testing::random_texture(200, 120, 4);
  const cv::Mat right = testing::shift_left_by(left, 7);
  for (MatcherKind k :
       {MatcherKind::kSad5, MatcherKind::kSad1, MatcherKind::kBm, MatcherKind::kSgbm}) {
    StereoMatcherParams p;
    p.kind = k;
    p.num_disparities = 32;
    auto m = make_stereo_matcher(p);
    EXPECT_EQ(m->kind(), k);
    EXPECT_EQ(m->num_disparities(), 32);
    const cv::Mat d = m->compute(left, right);
    ASSERT_EQ(d.type(), CV_32FC1);
    ASSERT_EQ(d.size(), left.size());
    int good = 0, valid = 0;
    for (int y = 0; y < d.rows; ++y) {
      for (int x = 0; x < d.cols; ++x) {
        const float v = d.at<float>(y, x);
        ASSERT_TRUE(std::isnan(v) || v >= 0.0f) << to_string(k) << " gave " << v;
        if (std::isnan(v)) continue;
        ++valid;
        good += std::abs(v - 7.0f) <= 0.5f;
      }
    }
    EXPECT_GT(good, valid * 95 / 100) << to_string(k);
    EXPECT_GT(valid, 12000) << to_string(k);
  }
}

TEST(StereoMatchers, TinyImagesGiveAnImageOfTheirSizeOrAClearError) {
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(5, 3), cv::Size(2, 40), cv::Size(40, 2)}) {
    const cv::Mat img = testing::random_texture(size.width, size.height, 6, 0.0);
    for (MatcherKind k :
         {MatcherKind::kSad5, MatcherKind::kSad1, MatcherKind::kBm, MatcherKind::kSgbm}) {
      StereoMatcherParams p;
      p.kind = k;
      auto m = make_stereo_matcher(p);
      if (k == MatcherKind::kBm && (size.width < 11 || size.height < 11)) {
        // StereoBM cannot match an image smaller than its block: a clear error.
        EXPECT_THROW(m->compute(img, img), InvalidArgument);
        continue;
      }
      const cv::Mat d = m->compute(img, img);
      EXPECT_EQ(d.size(), size) << to_string(k);
      EXPECT_EQ(d.type(), CV_32FC1);
    }
    // StereoSGBM's other modes too (the 3-way one once handed OpenCV's allocator a negative
    // size for a pair narrower than the disparity range: fuzz/fuzz_stereo).
    for (int mode :
         {cv::StereoSGBM::MODE_SGBM_3WAY, cv::StereoSGBM::MODE_HH, cv::StereoSGBM::MODE_HH4}) {
      StereoMatcherParams p;
      p.kind = MatcherKind::kSgbm;
      p.sgbm.mode = mode;
      const cv::Mat d = make_stereo_matcher(p)->compute(img, img);
      EXPECT_EQ(d.size(), size) << "mode " << mode;
      EXPECT_EQ(d.type(), CV_32FC1);
    }
  }
}

TEST(StereoMatchers, OpenCvNeedsMultiplesOfSixteen) {
  StereoMatcherParams p;
  p.kind = MatcherKind::kBm;
  p.num_disparities = 20;
  EXPECT_EQ(make_stereo_matcher(p)->num_disparities(), 32);
  p.kind = MatcherKind::kSad5;
  EXPECT_EQ(make_stereo_matcher(p)->num_disparities(), 20);
}

TEST(StereoMatchers, NamesAndErrors) {
  EXPECT_EQ(parse_matcher_kind("sad5"), MatcherKind::kSad5);
  EXPECT_EQ(parse_matcher_kind("sgbm"), MatcherKind::kSgbm);
  EXPECT_STREQ(to_string(MatcherKind::kSad1), "sad1");
  EXPECT_THROW(parse_matcher_kind("census"), InvalidArgument);
  StereoMatcherParams p;
  p.kind = MatcherKind::kBm;
  auto bm = make_stereo_matcher(p);
  const cv::Mat a = testing::random_texture(64, 48, 1);
  EXPECT_THROW(bm->compute(a, a(cv::Rect(0, 0, 32, 48)).clone()), InvalidArgument);
  EXPECT_THROW(bm->compute(cv::Mat(), a), InvalidArgument);
  p.bm.block_size_px = 4;
  EXPECT_THROW(make_stereo_matcher(p), InvalidArgument);
  p = StereoMatcherParams{};
  p.num_disparities = 0;
  EXPECT_THROW(make_stereo_matcher(p), InvalidArgument);
}

TEST(DisparityEval, DenseAndSparseErrors) {
  // 4 evaluated pixels: one right, one 2 px off, one invalid, one outside the mask; one
  // with unknown ground truth.
  cv::Mat d = (cv::Mat_<float>(1, 6) << 5.0f, 7.0f, kNaN, 1.0f, 3.0f, 2.0f);
  cv::Mat gt = (cv::Mat_<float>(1, 6) << 5.4f, 5.0f, 4.0f, 9.0f, kNaN, 2.0f);
  cv::Mat mask = (cv::Mat_<std::uint8_t>(1, 6) << 255, 255, 255, 0, 255, 255);
  const DisparityErrors e = evaluate_disparity(d, gt, mask);
  EXPECT_EQ(e.evaluated, 4);
  EXPECT_EQ(e.valid, 3);
  EXPECT_EQ(e.bad, 1);
  EXPECT_DOUBLE_EQ(e.bad_dense_pct(), 50.0);  // the bad one and the invalid one
  EXPECT_NEAR(e.bad_sparse_pct(), 100.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(e.density_pct(), 75.0);
  EXPECT_THROW(evaluate_disparity(d, gt.colRange(0, 5)), InvalidArgument);
}

TEST(DisparityEval, EncodingAndPreview) {
  cv::Mat d = (cv::Mat_<float>(1, 3) << 2.5f, kNaN, 0.0f);
  const cv::Mat u16 = encode_disparity_u16(d, 16.0);
  ASSERT_EQ(u16.type(), CV_16UC1);
  EXPECT_EQ(u16.at<std::uint16_t>(0, 0), 40);
  EXPECT_EQ(u16.at<std::uint16_t>(0, 1), 0);
  const cv::Mat c = colorize_disparity(d, 16.0);
  ASSERT_EQ(c.type(), CV_8UC3);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 0));
  EXPECT_NE(c.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_THROW(load_ground_truth("/nonexistent.png", 4.0), IoError);
}

}  // namespace
}  // namespace harmex::sense
