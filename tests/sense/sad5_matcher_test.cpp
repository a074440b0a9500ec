// SAD5 / SAD1 on synthetic pairs with known disparities, against a brute-force reference,
// and its input checks.
#include "harmex/sense/sad5_matcher.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "harmex/core/error.hpp"
#include "sense/sad5_isa.hpp"
#include "sense/test_images.hpp"

namespace harmex::sense {
namespace {

using testing::random_texture;
using testing::shift_left_by;
using testing::subpixel_pair;

// Pixels whose windows and whose match lie inside both images.
bool interior(int x, int y, int w, int h, int d, int margin) {
  return x >= d + margin && x < w - margin && y >= margin && y < h - margin;
}

TEST(Sad5Matcher, RecoversIntegerShiftExactly) {
  const cv::Mat left = random_texture(160, 120, 1);
  for (int d0 : {0, 3, 17, 40}) {
    const cv::Mat right = shift_left_by(left, d0);
    for (SupportWindows w : {SupportWindows::kFive, SupportWindows::kOne}) {
      Sad5Params p;
      p.windows = w;
      p.num_disparities = 48;
      p.subpixel = false;
      Sad5Matcher m(p);
      const cv::Mat d = m.compute(left, right);
      ASSERT_EQ(d.type(), CV_32FC1);
      int checked = 0;
      for (int y = 0; y < d.rows; ++y) {
        for (int x = 0; x < d.cols; ++x) {
          if (!interior(x, y, d.cols, d.rows, d0, 12)) continue;
          ++checked;
          ASSERT_EQ(d.at<float>(y, x), static_cast<float>(d0))
              << "at " << x << "," << y << " windows " << to_string(w);
        }
      }
      EXPECT_GT(checked, 5000);
    }
  }
}

TEST(Sad5Matcher, SubpixelRefinementStaysNearAnExactShift) {
  // With sub-pixel fitting on, an integer shift comes back within a small fraction of a
  // pixel (the SAD cost curve is only nearly symmetric about its minimum).
  const cv::Mat left = random_texture(160, 120, 2);
  const cv::Mat right = shift_left_by(left, 9);
  Sad5Params p;
  p.num_disparities = 32;
  Sad5Matcher m(p);
  const cv::Mat d = m.compute(left, right);
  double worst = 0.0;
  for (int y = 0; y < d.rows; ++y) {
    for (int x = 0; x < d.cols; ++x) {
      if (!interior(x, y, d.cols, d.rows, 9, 12)) continue;
      ASSERT_TRUE(std::isfinite(d.at<float>(y, x)));
      worst = std::max(worst, std::abs(d.at<float>(y, x) - 9.0));
    }
  }
  EXPECT_LT(worst, 0.15);
}

TEST(Sad5Matcher, SubpixelShiftsWithinAQuarterPixel) {
  for (int fine : {21, 22, 23, 26}) {  // 5.25, 5.5, 5.75, 6.5 pixels
    cv::Mat left, right;
    subpixel_pair(160, 100, fine, 4, 3 + fine, left, right);
    const double d0 = fine / 4.0;
    Sad5Params p;
    p.num_disparities = 24;
    Sad5Matcher m(p);
    const cv::Mat d = m.compute(left, right);
    std::vector<double> err;
    for (int y = 0; y < d.rows; ++y) {
      for (int x = 0; x < d.cols; ++x) {
        if (!interior(x, y, d.cols, d.rows, 8, 12) || !std::isfinite(d.at<float>(y, x))) continue;
        err.push_back(std::abs(d.at<float>(y, x) - d0));
      }
    }
    ASSERT_GT(err.size(), 5000u);
    std::sort(err.begin(), err.end());
    // Measured: mean 0.04-0.10, worst 0.18-0.21 (the parabola's pull towards integers).
    const double mean = std::accumulate(err.begin(), err.end(), 0.0) / err.size();
    EXPECT_LT(mean, 0.15) << "shift " << d0;
    EXPECT_LT(err.back(), 0.25) << "shift " << d0 << ": worst pixel";
    // Without refinement every error is the distance to an integer (0.25 or 0.5).
    p.subpixel = false;
    const cv::Mat di = Sad5Matcher(p).compute(left, right);
    double sum = 0.0;
    int n = 0;
    for (int y = 12; y < di.rows - 12; ++y) {
      for (int x = 20; x < di.cols - 12; ++x) {
        const float v = di.at<float>(y, x);
        if (!std::isfinite(v)) continue;
        EXPECT_EQ(v, std::round(v));
        sum += std::abs(v - d0);
        ++n;
      }
    }
    ASSERT_GT(n, 5000);
    EXPECT_GT(sum / n, mean + 0.1) << "shift " << d0;
  }
}

// A textured square at disparity 12 in front of a background at disparity 4. The 8
// background columns just left of the square are seen by the left camera only.
struct OcclusionScene {
  cv::Mat left, right;
  int x0 = 60, x1 = 110, y0 = 20, y1 = 80;
  static constexpr int kBack = 4, kFront = 12;

  OcclusionScene() {
    const cv::Mat back = random_texture(200, 100, 11);
    const cv::Mat front = random_texture(200, 100, 12);
    left = cv::Mat(100, 160, CV_8U);
    right = cv::Mat(100, 160, CV_8U);
    for (int y = 0; y < 100; ++y) {
      for (int x = 0; x < 160; ++x) {
        const bool in_front = y >= y0 && y < y1 && x >= x0 && x < x1;
        left.at<std::uint8_t>(y, x) =
            in_front ? front.at<std::uint8_t>(y, x) : back.at<std::uint8_t>(y, x);
        // Right pixel xr shows the front at left column xr + 12, else the back at xr + 4.
        const bool r_front = y >= y0 && y < y1 && x + kFront >= x0 && x + kFront < x1;
        right.at<std::uint8_t>(y, x) =
            r_front ? front.at<std::uint8_t>(y, x + kFront) : back.at<std::uint8_t>(y, x + kBack);
      }
    }
  }
  bool occluded(int x, int y) const {
    return y >= y0 && y < y1 && x >= x0 - (kFront - kBack) && x < x0;
  }
};

TEST(Sad5Matcher, LeftRightCheckRejectsOccludedPixels) {
  const OcclusionScene s;
  Sad5Params p;
  p.num_disparities = 24;
  p.uniqueness_ratio_pct = 0;  // let the left-right check alone decide
  p.min_texture = 0.0;
  auto count = [&](const Sad5Params& params, int& occluded_valid, int& occluded, int& visible_right,
                   int& visible) {
    const cv::Mat d = Sad5Matcher(params).compute(s.left, s.right);
    occluded_valid = occluded = visible_right = visible = 0;
    for (int y = s.y0 + 6; y < s.y1 - 6; ++y) {
      for (int x = 20; x < 150; ++x) {
        const float v = d.at<float>(y, x);
        if (s.occluded(x, y)) {
          ++occluded;
          occluded_valid += std::isfinite(v);
        } else if (x < s.x0 - 14 || (x > s.x0 + 6 && x < s.x1 - 6) || x > s.x1 + 6) {
          // Away from both edges of the square: a true match exists.
          const float truth =
              (x >= s.x0 && x < s.x1) ? OcclusionScene::kFront : OcclusionScene::kBack;
          ++visible;
          visible_right += std::isfinite(v) && std::abs(v - truth) <= 1.0f;
        }
      }
    }
  };
  int ov = 0, o = 0, vr = 0, v = 0;
  count(p, ov, o, vr, v);
  ASSERT_GT(o, 300);
  EXPECT_LT(ov, o / 5) << "occluded pixels kept by the left-right check";
  EXPECT_GT(vr, v * 97 / 100) << "visible pixels lost or wrong";
  // Without the check nearly every occluded pixel gets some (wrong) disparity.
  p.lr_tolerance_px = -1;
  int ov_off = 0;
  count(p, ov_off, o, vr, v);
  EXPECT_GT(ov_off, o * 9 / 10);
}

TEST(Sad5Matcher, UniquenessRejectsRepetitiveTexture) {
  // A texture repeating every 8 columns matches equally well at d and d +- 8.
  const cv::Mat tile = random_texture(8, 80, 21, 0.0);
  cv::Mat left(80, 160, CV_8U);
  for (int x = 0; x < 160; ++x) tile.col(x % 8).copyTo(left.col(x));
  const cv::Mat right = shift_left_by(left, 3);
  Sad5Params p;
  p.num_disparities = 32;
  p.lr_tolerance_px = -1;
  Sad5Matcher m(p);
  const cv::Mat d = m.compute(left, right);
  EXPECT_GT(m.last_stats().rejected_uniqueness, m.last_stats().pixels * 8 / 10);
  // Where all of d, d + 8, d + 16 can be matched, nothing survives.
  const cv::Mat inner = d(cv::Rect(40, 8, 100, 64));
  EXPECT_EQ(cv::countNonZero(inner == inner), 0);  // NaN != NaN: counts valid pixels
}

TEST(Sad5Matcher, TexturelessAreasAreInvalid) {
  cv::Mat left = random_texture(120, 80, 5);
  left(cv::Rect(40, 20, 40, 40)).setTo(128);
  const cv::Mat right = shift_left_by(left, 5);
  Sad5Params p;
  p.num_disparities = 16;
  const cv::Mat d = Sad5Matcher(p).compute(left, right);
  for (int y = 30; y < 50; ++y) {
    for (int x = 50; x < 70; ++x) EXPECT_TRUE(std::isnan(d.at<float>(y, x))) << x << "," << y;
  }
}

TEST(Sad5Matcher, NoDisparityIsZeroOrNegativeWhenInvalid) {
  const cv::Mat left = random_texture(100, 60, 8);
  const cv::Mat right = random_texture(100, 60, 9);  // unrelated: mostly rejected
  const cv::Mat d = Sad5Matcher().compute(left, right);
  for (int y = 0; y < d.rows; ++y) {
    for (int x = 0; x < d.cols; ++x) {
      const float v = d.at<float>(y, x);
      EXPECT_TRUE(std::isnan(v) || (v >= 0.0f && v <= 63.0f));
    }
  }
}

TEST(Sad5Matcher, BadInputGivesAClearError) {
  Sad5Matcher m;
  const cv::Mat a = random_texture(64, 48, 1);
  const cv::Mat b = random_texture(60, 48, 2);
  try {
    m.compute(a, b);
    FAIL() << "no error for mismatched sizes";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("differ in size (64x48 vs 60x48)"), std::string::npos)
        << e.what();
  }
  try {
    m.compute(cv::Mat(), a);
    FAIL() << "no error for an empty image";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("left image is empty"), std::string::npos) << e.what();
  }
  EXPECT_THROW(m.compute(a, cv::Mat()), InvalidArgument);
  EXPECT_THROW(m.compute(cv::Mat(48, 64, CV_16U, cv::Scalar(0)), a), InvalidArgument);
  // Colour input is converted to grey.
  cv::Mat colour;
  cv::cvtColor(a, colour, cv::COLOR_GRAY2BGR);
  EXPECT_NO_THROW(m.compute(colour, colour));
}

TEST(Sad5Params, ValidateNamesTheField) {
  Sad5Params p;
  p.window_width_px = 8;
  try {
    p.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("window_width_px"), std::string::npos);
  }
  p = Sad5Params{};
  p.num_disparities = 0;
  EXPECT_THROW(Sad5Matcher{p}, InvalidArgument);
  p = Sad5Params{};
  p.min_texture = -1.0;
  EXPECT_THROW(p.validate(), InvalidArgument);
  EXPECT_NO_THROW(Sad5Params{}.validate());
}

TEST(Sad5Params, SingleWindowOfTheSameArea) {
  const Sad5Params one = Sad5Params::same_area_single(Sad5Params{});
  EXPECT_EQ(one.windows, SupportWindows::kOne);
  EXPECT_EQ(one.window_width_px, 15);
  EXPECT_EQ(one.window_height_px, 13);
  // Three 9x7 windows cover 189 pixels; 15x13 is within 5% of it.
  EXPECT_NEAR(one.window_width_px * one.window_height_px, 3 * 9 * 7, 0.05 * 189);
}

// ---- Brute-force reference: every window summed pixel by pixel, as the IJCV paper
// defines the cost, with the matcher's border rules (columns and rows clamped).

cv::Mat reference_sad5(const cv::Mat& left, const cv::Mat& right, const Sad5Params& p) {
  const int W = left.cols, H = left.rows, nd = p.num_disparities;
  const int hw = p.window_width_px / 2, hh = p.window_height_px / 2;
  const bool five = p.windows == SupportWindows::kFive;
  const int ox = five ? (p.window_width_px + 1) / 2 : 0;
  const int oy = five ? (p.window_height_px + 1) / 2 : 0;
  // Raw grey levels: differences are halved when three windows of 255 would overflow int16.
  const int shift = (five ? 3 : 1) * (p.window_width_px + 1) * p.window_height_px * 255 >= 32767;
  auto L = [&](int x, int y) {
    return left.at<std::uint8_t>(std::clamp(y, 0, H - 1), std::clamp(x, 0, W - 1));
  };
  auto R = [&](int x, int y) {
    return right.at<std::uint8_t>(std::clamp(y, 0, H - 1), std::clamp(x, 0, W - 1));
  };
  auto window = [&](int cx, int cy, int d) {
    int s = 0;
    for (int y = cy - hh; y <= cy + hh; ++y) {
      // Outside the image the left column is clamped, and the right one is clamped after
      // the shift by d.
      for (int x = cx - hw; x <= cx + hw; ++x) s += std::abs(L(x, y) - R(x - d, y)) >> shift;
    }
    return s;
  };
  auto cost = [&](int x, int y, int d) {
    int c = window(x, y, d);
    if (five) {
      int k[4] = {window(x - ox, y - oy, d), window(x + ox, y - oy, d), window(x - ox, y + oy, d),
                  window(x + ox, y + oy, d)};
      std::sort(k, k + 4);
      c += k[0] + k[1];
    }
    return c;
  };
  constexpr int kNone = std::numeric_limits<int>::max();
  std::vector<int> c(static_cast<std::size_t>(W) * nd);
  cv::Mat out(H, W, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      for (int d = 0; d < nd; ++d) c[x * nd + d] = d <= x ? cost(x, y, d) : kNone;
    }
    std::vector<int> right_d(W, 0);
    for (int xr = 0; xr < W; ++xr) {
      int best = kNone;
      for (int d = 0; d < nd && xr + d < W; ++d) {
        if (c[(xr + d) * nd + d] < best) {
          best = c[(xr + d) * nd + d];
          right_d[xr] = d;
        }
      }
    }
    for (int x = 0; x < W; ++x) {
      int best = kNone, bd = 0;
      for (int d = 0; d < nd; ++d) {
        if (c[x * nd + d] < best) {
          best = c[x * nd + d];
          bd = d;
        }
      }
      int second = kNone;
      for (int d = 0; d < nd; ++d) {
        if (std::abs(d - bd) >= 2) second = std::min(second, c[x * nd + d]);
      }
      if (p.uniqueness_ratio_pct > 0 && second != kNone &&
          static_cast<long>(second) * 100 <=
              static_cast<long>(best) * (100 + p.uniqueness_ratio_pct)) {
        continue;
      }
      if (p.lr_tolerance_px >= 0 && std::abs(right_d[x - bd] - bd) > p.lr_tolerance_px) continue;
      float off = 0.0f;
      if (p.subpixel && bd > 0 && bd + 1 < nd && c[x * nd + bd + 1] != kNone) {
        const int cm = c[x * nd + bd - 1], cp = c[x * nd + bd + 1];
        const int denom = cm + cp - 2 * best;
        if (denom > 0) off = std::clamp(0.5f * (cm - cp) / static_cast<float>(denom), -0.5f, 0.5f);
      }
      out.at<float>(y, x) = static_cast<float>(bd) + off;
    }
  }
  return out;
}

void expect_same(const cv::Mat& a, const cv::Mat& b) {
  ASSERT_EQ(a.size(), b.size());
  int diff = 0;
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) {
      const float u = a.at<float>(y, x), v = b.at<float>(y, x);
      const bool same = (std::isnan(u) && std::isnan(v)) || std::abs(u - v) <= 1e-5f;
      if (!same && ++diff <= 5) ADD_FAILURE() << "at " << x << "," << y << ": " << u << " vs " << v;
    }
  }
  EXPECT_EQ(diff, 0);
}

TEST(Sad5Matcher, MatchesBruteForceReference) {
  // A blurred texture and a right view shifted by a varying amount, so costs, ties,
  // left borders, uniqueness and left-right decisions all occur.
  const cv::Mat left = random_texture(56, 40, 31, 1.2);
  cv::Mat right(left.size(), CV_8U);
  for (int y = 0; y < left.rows; ++y) {
    for (int x = 0; x < left.cols; ++x) {
      const int d = 2 + (x / 9 + y / 7) % 6;
      right.at<std::uint8_t>(y, x) = left.at<std::uint8_t>(y, std::min(x + d, left.cols - 1));
    }
  }
  for (SupportWindows w : {SupportWindows::kFive, SupportWindows::kOne}) {
    Sad5Params p;
    p.windows = w;
    p.num_disparities = 12;
    p.prefilter = Prefilter::kNone;
    p.min_texture = 0.0;
    if (w == SupportWindows::kOne) {
      p.window_width_px = 11;
      p.window_height_px = 9;
    }
    SCOPED_TRACE(to_string(w));
    expect_same(Sad5Matcher(p).compute(left, right), reference_sad5(left, right, p));
  }
}

TEST(Sad5Matcher, PortableAndAvx2BuildsAgree) {
  if (!sad5_detail::avx2_available()) GTEST_SKIP() << "no AVX2 kernel on this machine";
  const cv::Mat left = random_texture(200, 90, 41, 1.0);
  cv::Mat right(left.size(), CV_8U);
  for (int y = 0; y < left.rows; ++y) {
    for (int x = 0; x < left.cols; ++x) {
      const int d = 3 + (x / 13) % 20;
      right.at<std::uint8_t>(y, x) = left.at<std::uint8_t>(y, std::min(x + d, left.cols - 1));
    }
  }
  for (int nd : {16, 40, 64}) {
    Sad5Params p;
    p.num_disparities = nd;
    const cv::Mat fast = Sad5Matcher(p).compute(left, right);
    sad5_detail::set_isa(sad5_detail::Isa::kPortable);
    const cv::Mat portable = Sad5Matcher(p).compute(left, right);
    sad5_detail::set_isa(sad5_detail::Isa::kAuto);
    SCOPED_TRACE(nd);
    expect_same(fast, portable);
  }
}

}  // namespace
}  // namespace harmex::sense
