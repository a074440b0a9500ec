// sim::DepthCamera: z-depth against analytic planes, rays past max range, misses as NaN,
// seeded stereo-like noise.
#include "harmex/sim/depth_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "harmex/core/error.hpp"

namespace harmex::sim {
namespace {

/// A closed cubic room, inside [0, 4]^3, walls 0.2 thick.
WorldSpec box_room() {
  WorldSpec spec;
  spec.name = "room";
  spec.resolution_m = 0.2;
  spec.bounds =
      Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-0.2), Eigen::Vector3d::Constant(4.2));
  const double lo = -0.2, hi = 4.2;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d a = Eigen::Vector3d::Constant(lo), b = Eigen::Vector3d::Constant(hi);
    b[axis] = 0.0;
    spec.solids.push_back(BoxSolid{Eigen::AlignedBox3d(a, b)});
    a = Eigen::Vector3d::Constant(lo);
    a[axis] = 4.0;
    b = Eigen::Vector3d::Constant(hi);
    spec.solids.push_back(BoxSolid{Eigen::AlignedBox3d(a, b)});
  }
  spec.start.position = {2.1, 2.1, 2.1};
  return spec;
}

TEST(DepthCamera, ZDepthOfAFrontalWallIsConstantPlusTheSurfaceBias) {
  const World world(box_room());
  CameraParams params;  // 128x96, 65 degrees
  DepthCamera camera(world, params, 1);
  const Eigen::Vector3d eye(2.0, 2.0, 2.0);
  const DepthImage image = camera.render(camera_pose(eye, 0.0, 0.0));  // looks along +x
  ASSERT_EQ(image.width, 128);
  ASSERT_EQ(image.height, 96);
  const PinholeIntrinsics k = camera.intrinsics();
  // tan(32.5 deg) < 1: every ray meets the wall x = 4, 2 m ahead; the reported hit is
  // pushed 1 mm along the ray, so z = 2 + 1e-3 * cos(angle to the axis).
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const double cos_angle = 1.0 / k.ray(u, v).norm();
      ASSERT_NEAR(image.at(u, v), 2.0 + kSurfaceBias_m * cos_angle, 2e-5) << u << " " << v;
    }
  }
  EXPECT_EQ(camera.rays_cast(), 128u * 96u);
}

TEST(DepthCamera, DepthsBeyondMaxRangeAreStillReported) {
  const World world(box_room());
  CameraParams params;
  params.max_range_m = 1.0;  // used when integrating, never to cut rays
  DepthCamera camera(world, params, 1);
  const DepthImage image = camera.render(camera_pose({2.0, 2.0, 2.0}, 90.0, 0.0));
  for (float z : image.depth_m) ASSERT_GT(z, 1.99f);
}

TEST(DepthCamera, PitchAndYawLookWhereCameraPoseSays) {
  const World world(box_room());
  CameraParams params;
  params.width = 33;
  params.height = 33;  // an odd size has a pixel on the optical axis
  DepthCamera camera(world, params, 1);
  struct Case {
    double yaw, pitch, expected;
  };
  const Eigen::Vector3d eye(1.0, 3.0, 0.5);
  for (const Case c : {Case{0, 0, 3.0}, Case{180, 0, 1.0}, Case{90, 0, 1.0}, Case{-90, 0, 3.0},
                       Case{0, 90, 3.5}, Case{0, -90, 0.5}}) {
    const DepthImage image = camera.render(camera_pose(eye, c.yaw, c.pitch));
    EXPECT_NEAR(image.at(16, 16), c.expected + kSurfaceBias_m, 1e-5)
        << "yaw " << c.yaw << " pitch " << c.pitch;
  }
}

TEST(DepthCamera, RaysThatHitNothingAreNaN) {
  WorldSpec spec = box_room();
  spec.solids = {BoxSolid{
      Eigen::AlignedBox3d(Eigen::Vector3d(3.0, 0.0, 0.0), Eigen::Vector3d(4.0, 4.0, 4.0))}};
  const World world(spec);
  DepthCamera camera(world, CameraParams{}, 1);
  const DepthImage away = camera.render(camera_pose({2.0, 2.0, 2.0}, 180.0, 0.0));
  for (float z : away.depth_m) ASSERT_TRUE(std::isnan(z));
  const DepthImage toward = camera.render(camera_pose({2.0, 2.0, 2.0}, 0.0, 0.0));
  EXPECT_NEAR(toward.at(64, 48), 1.0, 2e-3);
}

TEST(DepthCamera, NoiseGrowsWithRangeSquaredAndIsSeeded) {
  const World world(box_room());
  CameraParams params;
  params.depth_noise = 0.01;                                // sigma = 0.01 * z^2
  const auto far = camera_pose({0.5, 2.0, 2.0}, 0.0, 0.0);  // wall 3.5 m ahead
  DepthCamera a(world, params, 42), b(world, params, 42), c(world, params, 7);
  const DepthImage ia = a.render(far), ib = b.render(far), ic = c.render(far);
  EXPECT_EQ(ia.depth_m, ib.depth_m);
  EXPECT_NE(ia.depth_m, ic.depth_m);
  EXPECT_NE(a.render(far).depth_m, ia.depth_m);  // each render draws fresh noise

  // Divided by z^2 the error is depth_noise times a standard normal, 1 m or 3.5 m away.
  CameraParams clean = params;
  clean.depth_noise = 0.0;
  for (const auto& pose : {far, camera_pose({3.0, 2.0, 2.0}, 0.0, 0.0)}) {
    const DepthImage truth = DepthCamera(world, clean, 0).render(pose);
    const DepthImage noisy = c.render(pose);
    double sum = 0.0, sum2 = 0.0;
    for (std::size_t i = 0; i < noisy.depth_m.size(); ++i) {
      const double z = truth.depth_m[i];
      const double e = (noisy.depth_m[i] - z) / (z * z);
      sum += e;
      sum2 += e * e;
    }
    const double n = static_cast<double>(noisy.depth_m.size());
    const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(sigma, 0.01, 0.0005) << pose.translation().transpose();
    EXPECT_NEAR(mean, 0.0, 0.0005);
  }
}

TEST(DepthCamera, ThreadCountDoesNotChangeTheImage) {
  const World world(box_room());
  CameraParams params;
  params.depth_noise = 0.02;
  const auto pose = camera_pose({1.0, 1.3, 2.7}, 37.0, -21.0);
  DepthCamera one(world, params, 5, 1), two(world, params, 5, 2), three(world, params, 5, 3);
  const DepthImage i1 = one.render(pose);
  EXPECT_EQ(i1.depth_m, two.render(pose).depth_m);
  EXPECT_EQ(i1.depth_m, three.render(pose).depth_m);
}

TEST(DepthCamera, RejectsBadParamsAndPoses) {
  const World world(box_room());
  CameraParams params;
  params.hfov_deg = -3;
  try {
    DepthCamera camera(world, params, 1);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "camera.hfov_deg: expected a number in (0, 180), got -3");
  }
  DepthCamera camera(world, CameraParams{}, 1);
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW(camera.render(bad), InvalidArgument);
}

}  // namespace
}  // namespace harmex::sim
