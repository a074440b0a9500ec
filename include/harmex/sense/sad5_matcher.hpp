// SAD5: the multiple-supporting-window correlation matcher of Hirschmueller, Innocent and
// Garibaldi, "Real-time correlation-based stereo vision with reduced border errors"
// (IJCV 47, 2002), which the paper uses for its depth maps (section V.1). The cost of a
// left pixel at disparity d is the SAD of a central window C0 plus the two best (lowest)
// of four corner windows C1..C4, C = C0 + C(1) + C(2), so that near a depth edge the
// support can move off the edge. Window sums are running sums (vertical and horizontal
// box filters over the absolute-difference volume), so the cost per pixel and disparity
// does not grow with the window. Matches are kept only if they pass a left-right
// consistency check, a uniqueness (ambiguity) test and a texture test; the integer
// disparity is refined by fitting a parabola through the costs at d-1, d, d+1. The right
// image's disparities for the left-right check come from the same costs (the usual
// shortcut: right pixel x - d's cost at d is left pixel x's), so the check costs
// no second matching pass. Left pixels closer to the border than the disparity range
// search the disparities their match can have (d <= x) instead of being dropped.
// With windows = kOne the same code is the plain single-window SAD ("SAD1").
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "harmex/sense/stereo_matcher.hpp"

namespace harmex::sense {

/// How many windows support a pixel's cost.
enum class SupportWindows : std::uint8_t {
  kOne = 1,   ///< one central window (SAD1)
  kFive = 5,  ///< central window plus the best two of four corner windows (SAD5)
};

/// Image pre-filter applied to both images before matching.
enum class Prefilter : std::uint8_t {
  kNone,    ///< raw grey levels
  kXSobel,  ///< horizontal Sobel response clamped to +-prefilter_cap (as OpenCV StereoBM):
            ///< removes brightness offsets between the cameras and weights texture
};

const char* to_string(SupportWindows w);
const char* to_string(Prefilter p);

/// SAD5 / SAD1 parameters. Defaults follow the IJCV paper where it gives them (9x7
/// windows, left-right tolerance 1 pixel); the rest were measured on the Middlebury pairs
/// (scripts/middlebury_table.sh) and are explained beside each field.
struct Sad5Params {
  /// Disparities searched: 0 .. num_disparities - 1 (x_right = x_left - d).
  int num_disparities = 64;
  SupportWindows windows = SupportWindows::kFive;
  /// Size of each window (odd). The IJCV paper found 9x7 best for five windows.
  int window_width_px = 9;
  int window_height_px = 7;
  /// Offset of the corner windows' centres from the central one. 0 means half a window,
  /// rounded up ((w+1)/2, (h+1)/2: 5 and 4 for 9x7), so each corner window overlaps the
  /// central one by 4 of its 9 columns and 3 of its 7 rows. Measured on Middlebury against
  /// corner windows that only touch the central one (offset w, h): fewer bad pixels at
  /// discontinuities (dense, Tsukuba 26.6% vs 32.6%, Cones 23.6% vs 30.3%) and over
  /// nonocc on average (9.6% vs 10.4%).
  int corner_shift_x_px = 0;
  int corner_shift_y_px = 0;
  Prefilter prefilter = Prefilter::kXSobel;
  /// Clamp of the Sobel pre-filter (StereoBM's preFilterCap); 1..63.
  int prefilter_cap = 31;
  /// Left-right consistency: keep a match only if the right image's best match points
  /// back within this many pixels. IJCV paper: 1. Negative disables the check.
  int lr_tolerance_px = 1;
  /// Ambiguity (the IJCV paper's error filter, in StereoBM's form): reject when another
  /// disparity (not d-1, d, d+1) costs at most (1 + ratio/100) times the best. 0 disables
  /// the test. 10 trades about 1.5 points of dense error for 1-1.5 points less sparse
  /// error on Middlebury against 5.
  int uniqueness_ratio_pct = 10;
  /// Textureless: reject when the mean |dI/dx| over the central window of the left image
  /// is below this, in grey levels per pixel. 0 disables the test. The default only
  /// rejects (nearly) flat areas such as saturated or untextured rendered surfaces, where
  /// every disparity costs the same; weak but real texture is left to the uniqueness test
  /// (1.0 rejected 23% of Tsukuba and 25% of a EuRoC frame, most of it matchable).
  double min_texture = 0.1;
  /// Fit a parabola through the costs at d-1, d, d+1 for a sub-pixel disparity.
  bool subpixel = true;

  /// Throws InvalidArgument naming the field.
  void validate() const;

  /// The single-window SAD of (about) the same area as these five-window settings: the
  /// central and two corner windows cover 3 w h pixels, so the single window is about
  /// sqrt(3) w by sqrt(3) h (9x7 -> 15x13, 195 pixels vs 189).
  static Sad5Params same_area_single(const Sad5Params& five);
};

/// What the last compute() did, for reports and tests.
struct Sad5Stats {
  std::int64_t pixels = 0;
  std::int64_t valid = 0;
  std::int64_t rejected_texture = 0;
  std::int64_t rejected_uniqueness = 0;
  std::int64_t rejected_lr = 0;
  std::int64_t no_candidate = 0;  ///< every window cost saturated (cannot happen in range)
};

class Sad5Matcher final : public StereoMatcher {
 public:
  /// Throws InvalidArgument (from params.validate()).
  explicit Sad5Matcher(const Sad5Params& params = {});

  cv::Mat compute(const cv::Mat& left, const cv::Mat& right) override;
  int num_disparities() const override { return params_.num_disparities; }
  MatcherKind kind() const override;

  const Sad5Params& params() const { return params_; }
  const Sad5Stats& last_stats() const { return stats_; }

 private:
  Sad5Params params_;
  Sad5Stats stats_;
  std::vector<std::int16_t> scratch_;
};

}  // namespace harmex::sense
