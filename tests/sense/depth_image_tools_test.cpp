#include "harmex/sense/depth_image_tools.hpp"

#include <gtest/gtest.h>

#include "harmex/core/error.hpp"

namespace harmex::sense {
namespace {

TEST(DepthImageTools, DownsamplingKeepsInvalidInvalid) {
  DepthImage d(8, 4);
  // Block (0, 0): all valid 1, 2, 3, ...; block (1, 0): 3 of 16 valid; the rest invalid.
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 4; ++u) d.at(u, v) = static_cast<float>(1 + u + 4 * v);
  }
  d.at(4, 0) = 2.0f;
  d.at(5, 1) = 2.0f;
  d.at(7, 3) = 2.0f;
  const DepthImage out = downsample_depth(d, 2, 1, 0.5);
  ASSERT_EQ(out.width, 2);
  ASSERT_EQ(out.height, 1);
  // The plane through the inverse depths of 1..16 is no plane: rejected; a constant one is.
  EXPECT_FALSE(DepthImage::is_valid(out.at(0, 0)));
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 4; ++u) d.at(u, v) = 2.5f;
  }
  EXPECT_FLOAT_EQ(downsample_depth(d, 2, 1, 0.5).at(0, 0), 2.5f);
  EXPECT_FALSE(DepthImage::is_valid(out.at(1, 0)));
  EXPECT_THROW(downsample_depth(d, 16, 1, 0.5), InvalidArgument);
  // The intrinsics of the smaller image see the same rays through the same pixel corners.
  const PinholeIntrinsics k = PinholeIntrinsics::from_hfov(512, 384, 65.0);
  const PinholeIntrinsics s = scale_intrinsics(k, 128, 96);
  const PinholeIntrinsics direct = PinholeIntrinsics::from_hfov(128, 96, 65.0);
  EXPECT_NEAR(s.fx, direct.fx, 1e-9);
  EXPECT_NEAR(s.cx, direct.cx, 1e-9);
  EXPECT_NEAR(s.cy, direct.cy, 1e-9);
}

}  // namespace
}  // namespace harmex::sense
