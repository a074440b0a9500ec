// The simulated stereo camera (issue 8): left and right views agree on the texture fixed
// to the surface, the true depth is the plane's, a blank solid is flat grey, the texture
// is a function of the 3D point only, and the image noise is seeded.
#include "harmex/sim/stereo_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <set>

#include "harmex/core/error.hpp"
#include "harmex/sim/surface_texture.hpp"

namespace harmex::sim {
namespace {

using B = Eigen::AlignedBox3d;
using V = Eigen::Vector3d;

/// A wall facing a camera at the origin that looks along +x, at the distance where the
/// disparity is exactly `disparity_px`.
WorldSpec wall_at_disparity(double disparity_px, Texture texture, double& depth_m) {
  WorldSpec spec;
  spec.name = "wall";
  spec.resolution_m = 0.2;
  spec.bounds = B(V(-1, -20, -20), V(20, 20, 20));
  const PinholeIntrinsics k = spec.camera.stereo_intrinsics();
  depth_m = k.fx * spec.camera.baseline_m / disparity_px;
  spec.solids = {BoxSolid{B(V(depth_m, -15, -15), V(depth_m + 0.2, 15, 15)), texture}};
  spec.start.position = V(0, 0, 0);
  return spec;
}

Eigen::Isometry3d looking_along_x() { return camera_pose(V(0, 0, 0), 0.0, 0.0); }

TEST(StereoCamera, LeftAndRightSeeTheSameTextureAtTheSamePoint) {
  // At an integer disparity d the right pixel (u - d, v) and its footprint see exactly
  // the surface points of the left pixel (u, v): the grey levels must agree.
  double z = 0.0;
  const World world(wall_at_disparity(16.0, Texture::kNoise, z));
  StereoCamera camera(world, world.spec().camera, 1);
  const StereoFrame f = camera.render(looking_along_x());
  ASSERT_EQ(f.left.width, 512);
  ASSERT_EQ(f.left.height, 384);
  int equal = 0, total = 0, worst = 0;
  std::set<int> levels;
  for (int v = 0; v < f.left.height; ++v) {
    for (int u = 16; u < f.left.width; ++u) {
      const int a = f.left.at(u, v), b = f.right.at(u - 16, v);
      equal += a == b;
      worst = std::max(worst, std::abs(a - b));
      ++total;
      levels.insert(a);
    }
  }
  // Float rounding at a texture cell boundary may flip a footprint sample: rare, 1/4 of a
  // cell's step at most.
  EXPECT_GT(equal, 0.99 * total);
  EXPECT_LE(worst, 40);
  EXPECT_GT(levels.size(), 100u) << "the texture should span the grey range";
  // The shifted comparison must be able to fail: off by one pixel, most differ.
  int equal_shifted = 0;
  for (int v = 0; v < f.left.height; ++v) {
    for (int u = 17; u < f.left.width; ++u)
      equal_shifted += f.left.at(u, v) == f.right.at(u - 17, v);
  }
  EXPECT_LT(equal_shifted, 0.2 * total);
}

TEST(StereoCamera, TrueDepthIsThePlanesZ) {
  double z = 0.0;
  const World world(wall_at_disparity(20.0, Texture::kNoise, z));
  StereoCamera camera(world, world.spec().camera, 1);
  const StereoFrame f = camera.render(looking_along_x());
  for (float d : f.depth_left.depth_m) ASSERT_NEAR(d, z, 1e-4 * z);
}

TEST(StereoCamera, BlankSolidIsFlatGrey) {
  double z = 0.0;
  const World world(wall_at_disparity(20.0, Texture::kNone, z));
  StereoCamera camera(world, world.spec().camera, 1);
  const StereoFrame f = camera.render(looking_along_x());
  for (std::uint8_t g : f.left.pixels) ASSERT_EQ(g, SurfaceTexture::kBlankGrey);
  for (std::uint8_t g : f.right.pixels) ASSERT_EQ(g, SurfaceTexture::kBlankGrey);
}

TEST(StereoCamera, TextureDependsOnThePointOnly) {
  // A camera moved down (world -z) by 7 pixel heights at the wall's distance sees every
  // surface point 7 rows higher: the grey levels must match, the view moved, the texture
  // did not.
  double z = 0.0;
  const World world(wall_at_disparity(20.0, Texture::kNoise, z));
  StereoCamera camera(world, world.spec().camera, 1);
  const double step_m = 7.0 * z / camera.intrinsics().fy;
  const StereoFrame a = camera.render(looking_along_x());
  const StereoFrame b = camera.render(camera_pose(V(0, 0, -step_m), 0.0, 0.0));
  int equal = 0, total = 0;
  for (int v = 7; v < a.left.height; ++v) {
    for (int u = 0; u < a.left.width; ++u, ++total) equal += a.left.at(u, v) == b.left.at(u, v - 7);
  }
  EXPECT_GT(equal, 0.99 * total);
  // Another seed is another texture.
  SurfaceTextureParams other_params = camera.texture().params();
  other_params.seed += 1;
  const SurfaceTexture other(other_params);
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    const V p(z, -1.0 + 0.01 * i, 0.37 - 0.005 * i);
    differ += camera.texture().grey(p) != other.grey(p);
  }
  EXPECT_GT(differ, 150);
}

TEST(StereoCamera, ImageNoiseIsSeeded) {
  double z = 0.0;
  WorldSpec spec = wall_at_disparity(20.0, Texture::kNone, z);
  spec.camera.image_noise_grey = 2.0;
  const World world(spec);
  StereoCamera a(world, spec.camera, 5), b(world, spec.camera, 5), c(world, spec.camera, 6);
  const StereoFrame fa = a.render(looking_along_x());
  const StereoFrame fb = b.render(looking_along_x());
  const StereoFrame fc = c.render(looking_along_x());
  EXPECT_EQ(fa.left.pixels, fb.left.pixels);
  EXPECT_EQ(fa.right.pixels, fb.right.pixels);
  EXPECT_NE(fa.left.pixels, fc.left.pixels);
  EXPECT_NE(fa.left.pixels, fa.right.pixels);
  double sum = 0.0, sq = 0.0;
  for (std::uint8_t g : fa.left.pixels) {
    sum += g;
    sq += (g - SurfaceTexture::kBlankGrey) * (g - SurfaceTexture::kBlankGrey);
  }
  const double n = static_cast<double>(fa.left.pixels.size());
  EXPECT_NEAR(sum / n, SurfaceTexture::kBlankGrey, 0.1);
  EXPECT_NEAR(std::sqrt(sq / n), 2.0, 0.15);
}

TEST(StereoCamera, BadParamsNameTheKey) {
  double z = 0.0;
  WorldSpec spec = wall_at_disparity(20.0, Texture::kNoise, z);
  const World world(spec);
  CameraParams p = spec.camera;
  p.baseline_m = 0.0;
  try {
    StereoCamera camera(world, p, 1);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("camera.baseline_m: expected"), std::string::npos);
  }
}

}  // namespace
}  // namespace harmex::sim
