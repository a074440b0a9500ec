// Tools for depth images (core's DepthImage): bringing a stereo depth image down to the
// resolution the loop integrates, and the intrinsics of a resampled image.
#pragma once

#include "harmex/core/camera.hpp"

namespace harmex::sense {

/// Brings a depth image to out_width x out_height. Inverse depth is linear in the pixel
/// coordinates on a plane, so each output pixel fits a plane to the valid inverse depths of
/// its block of input pixels and takes the plane's depth on its own (the block's centre)
/// ray: a median or a mean of depths would not lie on that ray's surface point when the
/// surface is slanted. NaN when fewer than min_valid_fraction of the block is valid or the
/// fit misses a pixel by more than max_spread of the centre's inverse depth (invalid stays
/// invalid; it never averages into a false depth).
DepthImage downsample_depth(const DepthImage& depth, int out_width, int out_height,
                            double min_valid_fraction, double max_spread = 0.03);

/// The intrinsics of an image resampled from k's size to width x height (same field of view).
PinholeIntrinsics scale_intrinsics(const PinholeIntrinsics& k, int width, int height);

}  // namespace harmex::sense
