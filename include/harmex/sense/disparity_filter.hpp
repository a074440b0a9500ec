// Post-filtering of a disparity image before it becomes depth for a map. A correlation
// window that straddles a depth discontinuity takes the disparity of the stronger-textured
// (usually the nearer) side, so the foreground "fattens" by up to half a window into the
// background (Hirschmueller et al., IJCV 2002, the border errors SAD5 reduces but does not
// remove). In a map those pixels become occupied cells in the free space beside an edge
// (a doorway's jamb). Invalidating the pixels near a disparity jump removes that band.
#pragma once

#include <opencv2/core.hpp>

namespace harmex::sense {

struct DiscontinuityFilterParams {
  /// Pixels within this many pixels (Chebyshev) of a jump are invalidated: half the
  /// matcher's window plus one covers the fattened band (SAD5's 9x7 window: 5).
  int radius_px = 5;
  /// A jump: the valid disparities within radius_px differ by more than this (pixels).
  /// Smooth slanted surfaces stay below it (a floor 0.9 m below a 0.12 m rig changes by
  /// 0.13 px per row, 1.3 px over an 11-pixel window).
  double jump_px = 3.0;

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

/// Sets to NaN every pixel of a CV_32FC1 disparity image (NaN = invalid) that lies within
/// radius_px of a disparity jump; returns how many valid pixels it invalidated. Throws
/// InvalidArgument for an empty or non-CV_32FC1 image.
int invalidate_near_discontinuities(cv::Mat& disparity_px,
                                    const DiscontinuityFilterParams& params = {});

}  // namespace harmex::sense
