// Builds any of harmex's stereo matchers from one parameter struct, so a caller (the CLI's
// --matcher, a simulated stereo sensor) picks the algorithm by name.
#pragma once

#include <memory>

#include "harmex/sense/opencv_matchers.hpp"
#include "harmex/sense/sad5_matcher.hpp"
#include "harmex/sense/stereo_matcher.hpp"

namespace harmex::sense {

struct StereoMatcherParams {
  MatcherKind kind = MatcherKind::kSad5;
  /// Disparities searched, 0 .. num_disparities - 1; overrides the nested structs' own
  /// (StereoBM and StereoSGBM round it up to a multiple of 16).
  int num_disparities = 64;
  /// SAD5 settings; for kSad1, Sad5Params::same_area_single(sad5) is used.
  Sad5Params sad5;
  BmParams bm;
  SgbmParams sgbm;

  void validate() const;
};

/// Throws InvalidArgument for invalid parameters.
std::unique_ptr<StereoMatcher> make_stereo_matcher(const StereoMatcherParams& params);

}  // namespace harmex::sense
