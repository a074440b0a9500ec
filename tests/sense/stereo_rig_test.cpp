// The rectified pinhole stereo model: disparity <-> depth, point clouds, and depth from a
// synthetic pair through a matcher.
#include "harmex/sense/stereo_rig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "harmex/core/error.hpp"
#include "harmex/sense/sad5_matcher.hpp"
#include "sense/test_images.hpp"

namespace harmex::sense {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

StereoRig bumblebee() {
  // The paper's camera: 512x384, 65 degree horizontal field of view; Bumblebee2 baseline.
  return StereoRig::from_intrinsics(PinholeIntrinsics::from_hfov(512, 384, 65.0), 0.12);
}

TEST(StereoRig, DisparityDepthRoundTrip) {
  const StereoRig rig = bumblebee();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> z(0.3, 40.0);
  DepthImage depth(64, 48);
  for (float& v : depth.depth_m) v = static_cast<float>(z(rng));
  const cv::Mat d = depth_to_disparity(depth, rig);
  const DepthImage back = disparity_to_depth(d, rig);
  for (std::size_t i = 0; i < depth.depth_m.size(); ++i) {
    EXPECT_NEAR(back.depth_m[i], depth.depth_m[i], 1e-5 * depth.depth_m[i]);
  }
  // z = f b / d on one value, by hand.
  EXPECT_DOUBLE_EQ(rig.depth_m(10.0), rig.fx * 0.12 / 10.0);
  EXPECT_DOUBLE_EQ(rig.disparity_px(rig.depth_m(10.0)), 10.0);
}

TEST(StereoRig, InvalidDisparitiesStayInvalid) {
  const StereoRig rig = bumblebee();
  cv::Mat d(1, 6, CV_32F);
  d.at<float>(0, 0) = kNaN;
  d.at<float>(0, 1) = 0.0f;
  d.at<float>(0, 2) = -16.0f;  // OpenCV's invalid marker, had it leaked through
  d.at<float>(0, 3) = std::numeric_limits<float>::infinity();
  d.at<float>(0, 4) = 0.4f;  // below min_disparity_px below
  d.at<float>(0, 5) = 8.0f;
  DepthFromDisparityParams p;
  p.min_disparity_px = 0.5;
  const DepthImage z = disparity_to_depth(d, rig, p);
  for (int u = 0; u < 5; ++u) {
    EXPECT_TRUE(std::isnan(z.at(u, 0))) << "column " << u << " became " << z.at(u, 0);
  }
  EXPECT_NEAR(z.at(5, 0), rig.fx * rig.baseline_m / 8.0, 1e-4);
  EXPECT_TRUE(std::isnan(rig.depth_m(0.0)));
  EXPECT_TRUE(std::isnan(rig.depth_m(-1.0)));
  // Invalid depths give invalid disparities back.
  DepthImage zi(2, 1);
  zi.at(0, 0) = 0.0f;
  zi.at(1, 0) = kNaN;
  const cv::Mat di = depth_to_disparity(zi, rig);
  EXPECT_TRUE(std::isnan(di.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(di.at<float>(0, 1)));
}

TEST(StereoRig, PointsBackProjectThePixels) {
  const StereoRig rig{400.0, 410.0, 20.0, 10.0, 0.1};
  cv::Mat d(21, 41, CV_32F, cv::Scalar(kNaN));
  d.at<float>(10, 20) = 8.0f;  // the principal point
  d.at<float>(0, 40) = 20.0f;  // a corner
  const auto pts = disparity_to_points(d, rig);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_NEAR(pts[0].x(), 20.0 * 2.0 / 400.0, 1e-9);  // (u - cx) z / fx, z = 400*0.1/20 = 2
  EXPECT_NEAR(pts[0].y(), -10.0 * 2.0 / 410.0, 1e-9);
  EXPECT_NEAR(pts[0].z(), 2.0, 1e-9);
  EXPECT_NEAR(pts[1].norm(), 5.0, 1e-9);  // principal point, z = 400*0.1/8
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
  const auto moved = disparity_to_points(d, rig, {}, t);
  EXPECT_NEAR((moved[1] - pts[1] - t.translation()).norm(), 0.0, 1e-12);
}

TEST(StereoRig, DepthOfAPlaneThroughTheMatcher) {
  const StereoRig rig = bumblebee();
  const cv::Mat left = testing::random_texture(200, 120, 3);
  const int d0 = 12;
  const cv::Mat right = testing::shift_left_by(left, d0);
  Sad5Params p;
  p.num_disparities = 32;
  Sad5Matcher m(p);
  const DepthImage z = stereo_depth(m, left, right, rig);
  const double expected = rig.fx * rig.baseline_m / d0;
  int valid = 0;
  for (int v = 12; v < 108; ++v) {
    for (int u = d0 + 12; u < 188; ++u) {
      ASSERT_TRUE(DepthImage::is_valid(z.at(u, v)));
      EXPECT_NEAR(z.at(u, v), expected, 0.02 * expected);
      ++valid;
    }
  }
  EXPECT_GT(valid, 10000);
  EXPECT_NO_THROW(rig.intrinsics(200, 120));
}

TEST(StereoRig, BadInputIsRejected) {
  StereoRig rig = bumblebee();
  rig.baseline_m = 0.0;
  EXPECT_THROW(rig.validate(), InvalidArgument);
  EXPECT_THROW(disparity_to_depth(cv::Mat(2, 2, CV_32F, cv::Scalar(1)), rig), InvalidArgument);
  EXPECT_THROW(disparity_to_depth(cv::Mat(), bumblebee()), InvalidArgument);
  EXPECT_THROW(disparity_to_depth(cv::Mat(2, 2, CV_16S, cv::Scalar(1)), bumblebee()),
               InvalidArgument);
  DepthFromDisparityParams p;
  p.min_disparity_px = -1.0;
  EXPECT_THROW(disparity_to_depth(cv::Mat(2, 2, CV_32F, cv::Scalar(1)), bumblebee(), p),
               InvalidArgument);
}

}  // namespace
}  // namespace harmex::sense
