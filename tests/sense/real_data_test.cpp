// Real images with ground truth (Middlebury) and a real calibrated rig (EuRoC MAV), from
// data/ (they ship with the repository; a missing folder fails the test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/features2d.hpp>
#include <string>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/sense/disparity_eval.hpp"
#include "harmex/sense/matcher_factory.hpp"
#include "harmex/sense/stereo_rectifier.hpp"

namespace harmex::sense {
namespace {

namespace fs = std::filesystem;

std::string data_dir(const std::string& sub) {
  const fs::path p = fs::path(HARMEX_SHARED_DATA_DIR) / sub;
  std::error_code ec;
  return fs::is_directory(p, ec) ? p.string() : std::string();
}

#define HARMEX_NEED_DATA(dir)                                                     \
  do {                                                                            \
    if ((dir).empty()) FAIL() << "real data missing: " << HARMEX_SHARED_DATA_DIR; \
  } while (0)

DisparityErrors run_on(const MiddleburyPair& p, MatcherKind kind, const cv::Mat& mask) {
  StereoMatcherParams mp;
  mp.kind = kind;
  mp.num_disparities = p.max_disparity + 1;
  const cv::Mat d = make_stereo_matcher(mp)->compute(p.left, p.right);
  return evaluate_disparity(d, p.gt_px, mask);
}

TEST(Middlebury, PairsLoadWithTheirScales) {
  const std::string dir = data_dir("middlebury");
  HARMEX_NEED_DATA(dir);
  const MiddleburyPair t = load_middlebury(dir + "/tsukuba");
  EXPECT_EQ(t.left.size(), cv::Size(384, 288));
  EXPECT_EQ(t.gt_scale, 16.0);
  EXPECT_EQ(t.max_disparity, 15);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(t.gt_px, &lo, &hi, nullptr, nullptr, t.gt_px == t.gt_px);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 15.0);
  // The paletted (1-bit) mask reads as 0 / 255 only.
  EXPECT_EQ(cv::countNonZero(t.nonocc == 255) + cv::countNonZero(t.nonocc == 0),
            static_cast<int>(t.nonocc.total()));
  EXPECT_GT(cv::countNonZero(t.nonocc == 255), 80000);
  const MiddleburyPair c = load_middlebury(dir + "/cones");
  EXPECT_EQ(c.gt_scale, 4.0);
  EXPECT_EQ(c.max_disparity, 59);
  EXPECT_THROW(load_middlebury(dir + "/no_such_pair"), IoError);
}

TEST(Middlebury, TsukubaSad5BelowMeasuredBoundAndStereoBm) {
  const std::string dir = data_dir("middlebury");
  HARMEX_NEED_DATA(dir);
  const MiddleburyPair p = load_middlebury(dir + "/tsukuba");
  const DisparityErrors sad5 = run_on(p, MatcherKind::kSad5, p.nonocc);
  const DisparityErrors bm = run_on(p, MatcherKind::kBm, p.nonocc);
  // Measured: SAD5 10.1% bad dense, 3.1% sparse at 92.8% density; StereoBM 11.8%.
  EXPECT_LT(sad5.bad_dense_pct(), 10.6);
  EXPECT_LT(sad5.bad_sparse_pct(), 3.5);
  EXPECT_GT(sad5.density_pct(), 91.0);
  EXPECT_LT(sad5.bad_dense_pct(), bm.bad_dense_pct());
}

TEST(Middlebury, Sad5BeatsStereoBmOnEveryPair) {
  const std::string dir = data_dir("middlebury");
  HARMEX_NEED_DATA(dir);
  for (const char* name : {"tsukuba", "venus", "teddy", "cones"}) {
    const MiddleburyPair p = load_middlebury(dir + "/" + name);
    const double sad5 = run_on(p, MatcherKind::kSad5, p.nonocc).bad_dense_pct();
    const double bm = run_on(p, MatcherKind::kBm, p.nonocc).bad_dense_pct();
    EXPECT_LT(sad5, bm - 1.0) << name << ": SAD5 " << sad5 << "% vs StereoBM " << bm << "%";
  }
}

TEST(Middlebury, MultipleWindowsReduceErrorsAtDiscontinuities) {
  // The IJCV paper's point: near depth edges the five-window cost beats one window of the
  // same area (measured gaps 5 to 10 points, dense, on the disc masks).
  const std::string dir = data_dir("middlebury");
  HARMEX_NEED_DATA(dir);
  for (const char* name : {"tsukuba", "venus", "teddy", "cones"}) {
    const MiddleburyPair p = load_middlebury(dir + "/" + name);
    const double five = run_on(p, MatcherKind::kSad5, p.disc).bad_dense_pct();
    const double one = run_on(p, MatcherKind::kSad1, p.disc).bad_dense_pct();
    EXPECT_LT(five, one - 3.0) << name << ": SAD5 " << five << "% vs SAD1 " << one << "%";
  }
}

// ---- EuRoC MAV, V1_01_easy: raw 752x480 pairs with sensor.yaml calibration.

struct EurocFrame {
  cv::Mat left, right;
};

EurocFrame first_frame(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir + "/cam0/data")) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return {load_grey(dir + "/cam0/data/" + names.front()),
          load_grey(dir + "/cam1/data/" + names.front())};
}

// Vertical offsets |y_left - y_right| of ORB matches that pass Lowe's ratio test, have a
// low descriptor distance and a plausible disparity (0 < x_l - x_r < 120). Repetitive
// patterns (the checkerboard) still leave about a quarter of them wrong.
std::vector<double> vertical_offsets(const cv::Mat& l, const cv::Mat& r) {
  auto orb = cv::ORB::create(1500);
  std::vector<cv::KeyPoint> kl, kr;
  cv::Mat dl, dr;
  orb->detectAndCompute(l, cv::noArray(), kl, dl);
  orb->detectAndCompute(r, cv::noArray(), kr, dr);
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_HAMMING).knnMatch(dl, dr, knn, 2);
  std::vector<double> dy;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance > 0.8f * m[1].distance || m[0].distance > 40) continue;
    const cv::Point2f a = kl[m[0].queryIdx].pt, b = kr[m[0].trainIdx].pt;
    if (a.x - b.x <= 0.0f || a.x - b.x > 120.0f) continue;
    dy.push_back(std::abs(a.y - b.y));
  }
  std::sort(dy.begin(), dy.end());
  return dy;
}

double fraction_below(const std::vector<double>& v, double limit) {
  return static_cast<double>(
             std::count_if(v.begin(), v.end(), [&](double x) { return x < limit; })) /
         static_cast<double>(v.size());
}

TEST(Euroc, CalibrationLoads) {
  const std::string dir = data_dir("euroc_v1_01_easy_stereo");
  HARMEX_NEED_DATA(dir);
  const StereoCalibration c = load_euroc_stereo_dir(dir);
  EXPECT_EQ(c.left.width, 752);
  EXPECT_EQ(c.left.height, 480);
  EXPECT_DOUBLE_EQ(c.left.fx, 458.654);
  EXPECT_DOUBLE_EQ(c.right.cy, 255.238);
  EXPECT_DOUBLE_EQ(c.left.distortion[0], -0.28340811);
  EXPECT_DOUBLE_EQ(c.left.T_body_camera.translation().x(), -0.0216401454975);
  EXPECT_NEAR(c.T_right_left().translation().norm(), 0.110, 0.002);  // the VI-sensor baseline
}

TEST(Euroc, RectifiedRowsAlignAndDepthsArePlausible) {
  const std::string dir = data_dir("euroc_v1_01_easy_stereo");
  HARMEX_NEED_DATA(dir);
  const StereoRectifier rect(load_euroc_stereo_dir(dir));
  const EurocFrame raw = first_frame(dir);
  cv::Mat l, r;
  rect.rectify(raw.left, raw.right, l, r);
  ASSERT_EQ(l.size(), cv::Size(752, 480));
  EXPECT_NEAR(rect.rig().baseline_m, 0.110, 0.002);
  // In the rectified left frame the right camera's centre lies on the +x axis, one
  // baseline away.
  const StereoCalibration calib = load_euroc_stereo_dir(dir);
  const Eigen::Vector3d right_centre =
      rect.T_left_rectified().inverse() * calib.T_right_left().inverse().translation();
  EXPECT_NEAR((right_centre - Eigen::Vector3d(rect.rig().baseline_m, 0, 0)).norm(), 0.0, 1e-6);

  // Raw, matched features sit several rows apart; rectified, on the same row.
  const std::vector<double> raw_dy = vertical_offsets(raw.left, raw.right);
  const std::vector<double> dy = vertical_offsets(l, r);
  ASSERT_GT(dy.size(), 200u);
  ASSERT_GT(raw_dy.size(), 200u);
  // Measured: raw median 12.1 px, 0% within 1 px; rectified median 0.0, 67% within 1 px.
  EXPECT_GT(raw_dy[raw_dy.size() / 2], 5.0);
  EXPECT_LT(fraction_below(raw_dy, 1.0), 0.1);
  EXPECT_LT(dy[dy.size() / 2], 0.5);
  EXPECT_GT(fraction_below(dy, 1.0), 0.55);

  // SAD5 on the rectified pair: mostly valid depths, in the range of a small room.
  StereoMatcherParams mp;
  mp.num_disparities = 64;
  auto matcher = make_stereo_matcher(mp);
  const DepthImage z = stereo_depth(*matcher, l, r, rect.rig());
  std::vector<float> valid;
  for (float v : z.depth_m) {
    if (DepthImage::is_valid(v)) valid.push_back(v);
  }
  std::sort(valid.begin(), valid.end());
  const double fraction = static_cast<double>(valid.size()) / z.depth_m.size();
  EXPECT_GT(fraction, 0.65);
  EXPECT_GT(valid[valid.size() / 20], 0.6);  // 5th percentile
  EXPECT_LT(valid[valid.size() / 2], 4.0);   // median (measured 2.2 m)
  EXPECT_GT(valid[valid.size() / 2], 1.0);
  EXPECT_LT(valid[valid.size() * 19 / 20], 8.0);  // 95th percentile
}

TEST(Euroc, BadCalibrationFilesGiveClearErrors) {
  EXPECT_THROW(load_euroc_camera("/nonexistent/sensor.yaml"), IoError);
  const fs::path tmp = fs::temp_directory_path() / "harmex_sense_bad_sensor.yaml";
  {
    std::ofstream out(tmp);
    out << "%YAML:1.0\ncamera_model: pinhole\ndistortion_model: radial-tangential\n"
           "resolution: [752, 480]\nintrinsics: [458.6, 457.3, 367.2]\n";
  }
  try {
    load_euroc_camera(tmp.string());
    FAIL() << "no error for a short intrinsics list";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("intrinsics"), std::string::npos) << e.what();
  }
  {
    std::ofstream out(tmp);
    out << "%YAML:1.0\ncamera_model: omni\n";
  }
  EXPECT_THROW(load_euroc_camera(tmp.string()), ParseError);
  // What fuzzing found: OpenCV's parser throwing std::length_error (not cv::Exception) for
  // a broken key, recursing into 60000 nested lists until the stack overflowed, looping on an
  // 851-byte file, and a resolution outside int (tests/data/fuzz_regressions/fuzz_euroc_calib).
  auto error_of = [&](const std::string& text) {
    std::ofstream(tmp) << text;
    try {
      load_euroc_camera(tmp.string());
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // The reader is yaml-cpp's now (OpenCV's also hung on one file): the broken key is a file
  // without the fields, 20000 nested lists within the size cap are yaml-cpp's depth limit.
  EXPECT_EQ(error_of("%YAML:1.0\nT_BS:\n  cols: 4\n  :owrs 4\n").rfind(tmp.string(), 0), 0u);
  const std::string nested =
      "%YAML:1.0\nresolution: " + std::string(20000, '[') + std::string(20000, ']') + "\n";
  EXPECT_NE(error_of(nested).find("not a readable YAML file"), std::string::npos)
      << error_of(nested);
  const std::string deep =
      "%YAML:1.0\nresolution: " + std::string(60000, '[') + std::string(60000, ']') + "\n";
  EXPECT_NE(error_of(deep).find("bytes, more than a camera's sensor.yaml (at most 65536 bytes)"),
            std::string::npos);
  EXPECT_NE(error_of("%YAML:1.0\ncamera_model: pinhole\ndistortion_model: radial-tangential\n"
                     "resolution: [1e300, 480]\n")
                .find("field 'resolution' must be [width, height] in whole pixels in [1, 32768], "
                      "got width 1e+300"),
            std::string::npos);
  fs::remove(tmp);
}

}  // namespace
}  // namespace harmex::sense
