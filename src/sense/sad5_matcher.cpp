#include "harmex/sense/sad5_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>

#include "harmex/core/error.hpp"
#include "sense/sad5_isa.hpp"

// The kernel uses GCC/Clang vector extensions: portable C++ that the compiler lowers to
// the target's SIMD (8 int16 lanes: SSE2 on baseline x86-64, NEON on ARM; 16 lanes in the
// AVX2 build, chosen at run time). Helpers take vectors by reference and are always
// inlined, so no 32-byte vector crosses a call and GCC's warning about the ABI of
// returning one without AVX does not apply.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

// The kernel, twice: portable, and for AVX2 on x86-64 (chosen at run time).
#define HARMEX_SAD5_ISA portable
#define HARMEX_SAD5_LANES 8
#include "sense/sad5_kernel.hpp"
#undef HARMEX_SAD5_LANES
#undef HARMEX_SAD5_ISA
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define HARMEX_SAD5_HAVE_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2")
#define HARMEX_SAD5_ISA avx2
#define HARMEX_SAD5_LANES 16
#include "sense/sad5_kernel.hpp"
#undef HARMEX_SAD5_LANES
#undef HARMEX_SAD5_ISA
#pragma GCC pop_options
#elif defined(__x86_64__) && defined(__clang__)
#define HARMEX_SAD5_HAVE_AVX2 1
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#define HARMEX_SAD5_ISA avx2
#define HARMEX_SAD5_LANES 16
#include "sense/sad5_kernel.hpp"
#undef HARMEX_SAD5_LANES
#undef HARMEX_SAD5_ISA
#pragma clang attribute pop
#endif

namespace harmex::sense {
namespace {

using sad5_detail::Geometry;
using sad5_detail::Job;
using sad5_detail::kLanes;
using sad5_detail::kMaxCost;

sad5_detail::Isa g_isa = sad5_detail::Isa::kAuto;

void run(const Job& job, bool five) {
  if (g_isa != sad5_detail::Isa::kPortable && sad5_detail::avx2_available()) {
#ifdef HARMEX_SAD5_HAVE_AVX2
    sad5_detail::avx2::run(job, five);
    return;
#endif
  }
  sad5_detail::portable::run(job, five);
}

// The odd integer nearest to v (at least 1).
int odd_near(double v) {
  const int below = 2 * static_cast<int>(std::floor((v - 1.0) / 2.0)) + 1;
  const int nearest = (v - below <= below + 2 - v) ? below : below + 2;
  return std::max(1, nearest);
}

// Pre-filters one image into CV_8U: raw, or the clamped x-Sobel response + cap.
cv::Mat prefilter(const cv::Mat& img, const Sad5Params& p) {
  if (p.prefilter == Prefilter::kNone) return img;
  cv::Mat dx;
  cv::Sobel(img, dx, CV_16S, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Mat out(img.size(), CV_8U);
  const int cap = p.prefilter_cap;
  for (int y = 0; y < img.rows; ++y) {
    const std::int16_t* s = dx.ptr<std::int16_t>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < img.cols; ++x) {
      o[x] = static_cast<std::uint8_t>(std::clamp<int>(s[x], -cap, cap) + cap);
    }
  }
  return out;
}

}  // namespace

namespace sad5_detail {
void set_isa(Isa isa) { g_isa = isa; }
bool avx2_available() {
#ifdef HARMEX_SAD5_HAVE_AVX2
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}
}  // namespace sad5_detail

const char* to_string(SupportWindows w) { return w == SupportWindows::kFive ? "five" : "one"; }
const char* to_string(Prefilter p) { return p == Prefilter::kXSobel ? "xsobel" : "none"; }

void Sad5Params::validate() const {
  auto fail = [](const std::string& what) { throw InvalidArgument("sad5: " + what); };
  if (num_disparities < 1 || num_disparities > 512) {
    fail("num_disparities must be in [1, 512], got " + std::to_string(num_disparities));
  }
  if (window_width_px < 1 || window_width_px % 2 == 0 || window_width_px > 51) {
    fail("window_width_px must be odd in [1, 51], got " + std::to_string(window_width_px));
  }
  if (window_height_px < 1 || window_height_px % 2 == 0 || window_height_px > 51) {
    fail("window_height_px must be odd in [1, 51], got " + std::to_string(window_height_px));
  }
  if (corner_shift_x_px < 0 || corner_shift_x_px > 64) {
    fail("corner_shift_x_px must be in [0, 64] (0: half the window), got " +
         std::to_string(corner_shift_x_px));
  }
  if (corner_shift_y_px < 0 || corner_shift_y_px > 64) {
    fail("corner_shift_y_px must be in [0, 64] (0: half the window), got " +
         std::to_string(corner_shift_y_px));
  }
  if (windows != SupportWindows::kOne && windows != SupportWindows::kFive) {
    fail("windows must be kOne or kFive");
  }
  if (prefilter != Prefilter::kNone && prefilter != Prefilter::kXSobel) {
    fail("prefilter must be kNone or kXSobel");
  }
  if (prefilter_cap < 1 || prefilter_cap > 63) {
    fail("prefilter_cap must be in [1, 63], got " + std::to_string(prefilter_cap));
  }
  if (uniqueness_ratio_pct < 0 || uniqueness_ratio_pct > 100) {
    fail("uniqueness_ratio_pct must be in [0, 100], got " + std::to_string(uniqueness_ratio_pct));
  }
  if (!(std::isfinite(min_texture) && min_texture >= 0.0)) {
    fail("min_texture must be finite and >= 0, got " + std::to_string(min_texture));
  }
}

Sad5Params Sad5Params::same_area_single(const Sad5Params& five) {
  Sad5Params one = five;
  one.windows = SupportWindows::kOne;
  one.window_width_px = odd_near(five.window_width_px * std::sqrt(3.0));
  one.window_height_px = odd_near(five.window_height_px * std::sqrt(3.0));
  one.corner_shift_x_px = 0;
  one.corner_shift_y_px = 0;
  return one;
}

Sad5Matcher::Sad5Matcher(const Sad5Params& params) : params_(params) { params_.validate(); }

MatcherKind Sad5Matcher::kind() const {
  return params_.windows == SupportWindows::kFive ? MatcherKind::kSad5 : MatcherKind::kSad1;
}

cv::Mat Sad5Matcher::compute(const cv::Mat& left_in, const cv::Mat& right_in) {
  const char* who = params_.windows == SupportWindows::kFive ? "sad5" : "sad1";
  cv::Mat left, right;
  prepare_stereo_pair(left_in, right_in, who, left, right);
  const Sad5Params& p = params_;
  const bool five = p.windows == SupportWindows::kFive;

  Geometry g;
  g.width = left.cols;
  g.height = left.rows;
  g.nd = p.num_disparities;
  g.nd_pad = (g.nd + kLanes - 1) / kLanes * kLanes;
  g.hw = p.window_width_px / 2;
  g.hh = p.window_height_px / 2;
  g.ox = five ? (p.corner_shift_x_px > 0 ? p.corner_shift_x_px : (p.window_width_px + 1) / 2) : 0;
  g.oy = five ? (p.corner_shift_y_px > 0 ? p.corner_shift_y_px : (p.window_height_px + 1) / 2) : 0;
  g.pv = g.ox + g.hw + 1;
  g.wv = g.width + 2 * g.pv;
  g.ws = g.width + 2 * g.ox;
  g.ring = 2 * g.oy + 1;
  // The largest cost (three full windows of the largest difference) must stay below
  // kMaxCost, which marks "no candidate".
  const int max_ad = p.prefilter == Prefilter::kXSobel ? 2 * p.prefilter_cap : 255;
  const long area = static_cast<long>(p.window_width_px + 1) * p.window_height_px;
  const int windows = five ? 3 : 1;
  while (windows * area * (max_ad >> g.ad_shift) >= kMaxCost) ++g.ad_shift;

  const cv::Mat lf = prefilter(left, p);
  const cv::Mat rf = prefilter(right, p);
  cv::Mat lpad(g.height, g.wv, CV_8U);
  const int rlen = g.width + 2 * g.pv + g.nd_pad;
  cv::Mat rrev(g.height, rlen, CV_8U);
  for (int y = 0; y < g.height; ++y) {
    const std::uint8_t* ls = lf.ptr<std::uint8_t>(y);
    const std::uint8_t* rs = rf.ptr<std::uint8_t>(y);
    std::uint8_t* lo = lpad.ptr<std::uint8_t>(y);
    std::uint8_t* ro = rrev.ptr<std::uint8_t>(y);
    for (int j = 0; j < g.wv; ++j) lo[j] = ls[std::clamp(j - g.pv, 0, g.width - 1)];
    // rrev[m] = right(x_r), x_r = W + pv - 1 - m: see accumulate_row.
    for (int m = 0; m < rlen; ++m) ro[m] = rs[std::clamp(g.width + g.pv - 1 - m, 0, g.width - 1)];
  }
  cv::Mat texture;
  if (p.min_texture > 0.0) {
    cv::Mat dx;
    cv::Sobel(left, dx, CV_16S, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
    cv::Mat mag;
    cv::convertScaleAbs(dx, mag, 0.25);  // |Sobel| / 4 fits 8 bits (|Sobel| <= 1020)
    cv::boxFilter(mag, texture, CV_32F, cv::Size(p.window_width_px, p.window_height_px),
                  cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
    texture *= 4.0;
  } else {
    texture = cv::Mat::zeros(g.height, g.width, CV_32F);
  }

  const std::size_t nvsum = static_cast<std::size_t>(g.wv) * g.nd_pad;
  const std::size_t nring = static_cast<std::size_t>(g.ring) * g.ws * g.nd_pad;
  const std::size_t nrow = 4 * static_cast<std::size_t>(g.width) + g.nd_pad;
  scratch_.resize(nvsum + nring + nrow);
  std::vector<float> offsets(g.width);
  cv::Mat out(g.height, g.width, CV_32F);

  stats_ = Sad5Stats{};
  stats_.pixels = static_cast<std::int64_t>(g.width) * g.height;
  Job job;
  job.g = &g;
  job.p = &p;
  job.lpad = &lpad;
  job.rrev = &rrev;
  job.texture = &texture;
  job.vsum = scratch_.data();
  job.sring = job.vsum + nvsum;
  job.row_buf = job.sring + nring;
  job.row_off = offsets.data();
  job.out = &out;
  job.stats = &stats_;
  run(job, five);
  return out;
}

}  // namespace harmex::sense
