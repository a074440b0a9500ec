// The stereo depth source (issue 8): a rendered textured pair through SAD5 gives depth
// close to the simulator's true depth; a blank wall gives invalid pixels, not false depth;
// downsampling keeps invalid invalid; integrated scans mark no free cell occupied.
#include "harmex/sources/stereo_depth_source.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"
#include "sources/stereo_test_worlds.hpp"

namespace harmex::sources {
namespace {

using V = Eigen::Vector3d;

struct DepthErrors {
  std::size_t truth = 0;    ///< pixels with a true depth
  std::size_t valid = 0;    ///< of those, with a stereo depth
  std::size_t bad = 0;      ///< of the valid, relative error > 5%
  double median_abs_m = 0;  ///< of the valid
  double mean_abs_m = 0;
  double median_rel = 0;
};

DepthErrors compare(const DepthImage& stereo, const DepthImage& truth) {
  DepthErrors e;
  std::vector<double> abs_err, rel_err;
  for (std::size_t i = 0; i < truth.depth_m.size(); ++i) {
    const float t = truth.depth_m[i];
    if (!DepthImage::is_valid(t)) continue;
    ++e.truth;
    const float s = stereo.depth_m[i];
    if (!DepthImage::is_valid(s)) continue;
    ++e.valid;
    abs_err.push_back(std::abs(s - t));
    rel_err.push_back(std::abs(s - t) / t);
    e.bad += rel_err.back() > 0.05;
    e.mean_abs_m += abs_err.back();
  }
  if (!abs_err.empty()) {
    e.mean_abs_m /= static_cast<double>(abs_err.size());
    auto median = [](std::vector<double>& v) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    e.median_abs_m = median(abs_err);
    e.median_rel = median(rel_err);
  }
  return e;
}

void report(const std::string& what) {
  std::cout << "[ figures  ] " << what << std::endl;
  ::testing::Test::RecordProperty("figures", what);
}

TEST(StereoDepthSource, TexturedPairGivesDepthCloseToTheTruth) {
  for (double noise : {0.0, 2.0}) {
    SCOPED_TRACE("image noise " + std::to_string(noise));
    sim::WorldSpec spec = harmex::testing::stereo_room();
    spec.camera.image_noise_grey = noise;
    const sim::World world(spec);
    sim::StereoCamera camera(world, spec.camera, 1);
    StereoDepthSource source(camera, spec.camera.width, spec.camera.height,
                             spec.camera.max_range_m);
    // Three views: along the room, into a corner and the doorway, and down at the floor.
    const std::vector<Eigen::Isometry3d> poses = {camera_pose(V(0.6, 1.0, 1.1), 0.0, 0.0),
                                                  camera_pose(V(1.0, 1.0, 1.1), 45.0, 10.0),
                                                  camera_pose(V(1.7, 2.6, 1.5), -120.0, -35.0)};
    DepthErrors all;
    double median_abs = 0.0, mean_abs = 0.0, median_rel = 0.0;
    for (const auto& pose : poses) {
      const sim::StereoFrame f = camera.render(pose);
      const DepthErrors e = compare(source.stereo_depth(f.left, f.right), f.depth_left);
      all.truth += e.truth;
      all.valid += e.valid;
      all.bad += e.bad;
      median_abs += e.median_abs_m / 3.0;
      mean_abs += e.mean_abs_m / 3.0;
      median_rel += e.median_rel / 3.0;
    }
    const double valid = static_cast<double>(all.valid) / static_cast<double>(all.truth);
    const double bad = static_cast<double>(all.bad) / static_cast<double>(all.valid);
    report("SAD5 on rendered 512x384 pairs (3 views, noise " + std::to_string(noise) + "): valid " +
           std::to_string(100 * valid) + "%, median |error| " + std::to_string(1000 * median_abs) +
           " mm (" + std::to_string(100 * median_rel) + "% of depth), mean |error| " +
           std::to_string(1000 * mean_abs) + " mm, error > 5%: " + std::to_string(100 * bad) + "%");
    EXPECT_GT(valid, noise > 0.0 ? 0.4 : 0.85);
    EXPECT_LT(median_rel, 0.01);
    EXPECT_LT(median_abs, 0.02);
    EXPECT_LT(bad, 0.03);
  }
}

TEST(StereoDepthSource, BlankWallGivesInvalidPixelsNotFalseDepth) {
  // Facing the blank +x wall from 1.8 m, square on: the view is blank wall but for a strip
  // of the textured -y wall (0.6 m to the right) on the right.
  for (double noise : {0.0, 2.0}) {
    SCOPED_TRACE("image noise " + std::to_string(noise));
    sim::WorldSpec spec = harmex::testing::stereo_room(true);
    spec.camera.image_noise_grey = noise;
    const sim::World world(spec);
    sim::StereoCamera camera(world, spec.camera, 3);
    StereoDepthSource source(camera, spec.camera.width, spec.camera.height,
                             spec.camera.max_range_m);
    const sim::StereoFrame f = camera.render(camera_pose(V(2.4, 0.8, 1.2), 0.0, 0.0));
    const DepthImage d = source.stereo_depth(f.left, f.right);
    std::size_t on_wall = 0, valid_on_wall = 0, wrong_on_wall = 0, textured_valid = 0;
    for (int v = 0; v < f.left.height; ++v) {
      for (int u = 0; u < f.left.width; ++u) {
        // The wall's pixels: true depth 1.8 m (its plane, z = 4.2 - 2.4), away from its
        // edges (a window there straddles texture).
        const float t = f.depth_left.at(u, v);
        const bool wall = std::abs(t - 1.8f) < 1e-3f;
        bool inner = wall;
        for (int dv = -8; dv <= 8 && inner; dv += 4) {
          for (int du = -8; du <= 8 && inner; du += 4) {
            const int uu = std::clamp(u + du, 0, f.left.width - 1);
            const int vv = std::clamp(v + dv, 0, f.left.height - 1);
            inner = std::abs(f.depth_left.at(uu, vv) - 1.8f) < 1e-3f;
          }
        }
        const bool valid = DepthImage::is_valid(d.at(u, v));
        if (inner) {
          ++on_wall;
          valid_on_wall += valid;
          wrong_on_wall += valid && std::abs(d.at(u, v) - t) > 0.05 * t;
        } else if (!wall) {
          textured_valid += valid;
        }
      }
    }
    ASSERT_GT(on_wall, 100000u);
    report("blank wall, noise " + std::to_string(noise) + ": " + std::to_string(valid_on_wall) +
           " of " + std::to_string(on_wall) + " wall pixels valid, " +
           std::to_string(wrong_on_wall) + " of them wrong by > 5%");
    EXPECT_LT(static_cast<double>(valid_on_wall), 0.002 * on_wall);
    EXPECT_LT(static_cast<double>(wrong_on_wall), 0.001 * on_wall);
    // The textured rim still gives depth (the test can tell matching from not matching).
    EXPECT_GT(textured_valid, 3000u);
  }
}

// Integrated stereo scans mark no occupied cell in free space: every occupied cell of the
// map is solid in truth or touches a solid face. (A cell beside a convex corner, a door
// jamb's edge, can be marked occupied by the integration even with perfect depth; the
// count is reported beside the depth camera's from the same poses.)
TEST(StereoDepthSource, IntegratedScansMarkNoFreeCellOccupied) {
  const sim::WorldSpec spec = harmex::testing::stereo_room();
  const sim::World world(spec);
  const sim::GroundTruth truth(world);
  sim::StereoCamera camera(world, spec.camera, 1);
  sim::DepthCamera depth_camera(world, spec.camera, 1);
  StereoDepthSource source(camera, spec.camera.width, spec.camera.height, spec.camera.max_range_m);
  map::MapParams mp;
  mp.resolution_m = spec.resolution_m;
  map::OccupancyMap stereo_map(mp), perfect_map(mp);
  int scans = 0;
  for (double yaw = 0.0; yaw < 360.0; yaw += 45.0) {
    for (const V& p : {V(1.0, 1.0, 1.1), V(3.2, 2.2, 1.3)}) {
      const Eigen::Isometry3d pose = camera_pose(p, yaw, yaw == 90.0 ? 20.0 : -10.0);
      const explore::Scan s = source.capture(pose);
      ASSERT_TRUE(s.pose_valid);
      stereo_map.integrate_depth(s.depth, source.intrinsics(), s.T_world_camera,
                                 source.max_range_m());
      perfect_map.integrate_depth(depth_camera.render(pose), depth_camera.intrinsics(), pose,
                                  spec.camera.max_range_m);
      ++scans;
    }
  }
  auto solid = [&](const V& c) {
    return (truth.flags(truth.index_of(c)) & sim::GroundTruth::kSolid) != 0;
  };
  struct Count {
    std::size_t occupied = 0, beside_solid = 0, in_free_space = 0;
  };
  auto count = [&](const map::OccupancyMap& m) {
    Count n;
    for (const V& c : m.occupied_centers()) {
      if (!spec.bounds.contains(c)) continue;
      ++n.occupied;
      if (solid(c)) continue;
      bool touches = false;
      for (int a = 0; a < 3; ++a) {
        for (double sign : {-1.0, 1.0}) {
          V nb = c;
          nb[a] += sign * spec.resolution_m;
          touches = touches || solid(nb);
        }
      }
      ++(touches ? n.beside_solid : n.in_free_space);
    }
    return n;
  };
  const Count st = count(stereo_map), pe = count(perfect_map);
  const sim::Coverage cov = truth.coverage(stereo_map);
  report("stereo room, " + std::to_string(scans) + " scans: stereo " + std::to_string(st.occupied) +
         " occupied cells, " + std::to_string(st.beside_solid) + " free beside a solid, " +
         std::to_string(st.in_free_space) + " in free space; depth camera " +
         std::to_string(pe.occupied) + ", " + std::to_string(pe.beside_solid) + ", " +
         std::to_string(pe.in_free_space) + "; stereo surface " +
         std::to_string(100 * cov.surface_fraction) + "%");
  EXPECT_GT(cov.surface_fraction, 0.5);
  EXPECT_EQ(st.in_free_space, 0u);
  EXPECT_LT(static_cast<double>(st.beside_solid), 0.04 * static_cast<double>(st.occupied));
}

}  // namespace
}  // namespace harmex::sources
