// The visual-odometry source (issue 9): on a short rendered motion, fed frames at the
// pass-through spacing, it tracks with a small error; on a blank view it says pose_valid =
// false instead of returning a pose; the same motion gives the same poses twice.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "explore/stereo_test_worlds.hpp"
#include "harmex/explore/vo_stereo_source.hpp"
#include "harmex/sim/world.hpp"
#include "test_data.hpp"

namespace harmex::explore {
namespace {

using V = Eigen::Vector3d;

struct Waypoint {
  V position;
  double yaw_deg;
};

struct Drive {
  std::vector<Scan> scans;
  std::vector<Eigen::Isometry3d> truth;
  double path_m = 0.0;
  VoSourceStats stats;
};

/// Moves through the waypoints the way the explorer does: a scan at each waypoint and
/// pass_through() every pass_spacing_m / pass_spacing_deg in between.
Drive drive(const sim::WorldSpec& spec, const std::vector<Waypoint>& waypoints) {
  const sim::World world(spec);
  sim::StereoCamera camera(world, spec.camera, 1);
  VoStereoSource source(camera, spec.camera.width, spec.camera.height, spec.camera.max_range_m);
  Drive run;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (i > 0) {
      const Waypoint& a = waypoints[i - 1];
      const Waypoint& b = waypoints[i];
      const double dist = (b.position - a.position).norm();
      run.path_m += dist;
      const int n = std::max({1, static_cast<int>(std::ceil(dist / source.pass_spacing_m())),
                              static_cast<int>(std::ceil(std::abs(b.yaw_deg - a.yaw_deg) /
                                                         source.pass_spacing_deg()))});
      for (int k = 1; k < n; ++k) {
        const double t = static_cast<double>(k) / n;
        source.pass_through(camera_pose(a.position + t * (b.position - a.position),
                                        a.yaw_deg + t * (b.yaw_deg - a.yaw_deg), 0.0));
      }
    }
    run.truth.push_back(camera_pose(waypoints[i].position, waypoints[i].yaw_deg, 0.0));
    run.scans.push_back(source.capture(run.truth.back()));
  }
  run.stats = source.stats();
  return run;
}

void report(const std::string& what) {
  std::cout << "[ figures  ] " << what << std::endl;
  ::testing::Test::RecordProperty("figures", what);
}

std::vector<Waypoint> short_motion() {
  // 0.8 m forward and sideways with a 30-degree turn; shorter under the sanitizers.
  if (harmex::testing::sanitized()) return {{V(0.8, 1.2, 1.1), 10.0}, {V(1.1, 1.3, 1.1), 20.0}};
  return {{V(0.8, 1.2, 1.1), 10.0}, {V(1.2, 1.3, 1.1), 25.0}, {V(1.5, 1.5, 1.15), 40.0}};
}

TEST(VoStereoSource, TracksAShortMotionWithSmallError) {
  const Drive run = drive(harmex::testing::stereo_room(), short_motion());
  double worst_m = 0.0, worst_deg = 0.0;
  for (std::size_t i = 0; i < run.scans.size(); ++i) {
    ASSERT_TRUE(run.scans[i].pose_valid) << "scan " << i << ": " << run.stats.last_message;
    const Eigen::Isometry3d& est = run.scans[i].T_world_camera;
    worst_m = std::max(worst_m, (est.translation() - run.truth[i].translation()).norm());
    worst_deg = std::max(
        worst_deg, Eigen::AngleAxisd(run.truth[i].linear().transpose() * est.linear()).angle() *
                       180.0 / std::numbers::pi);
  }
  report("VO source: " + std::to_string(run.stats.frames) + " frames over " +
         std::to_string(run.path_m) + " m, worst scan error " + std::to_string(1000 * worst_m) +
         " mm, " + std::to_string(worst_deg) + " deg");
  EXPECT_EQ(run.stats.failed_frames, 0);
  EXPECT_LT(worst_m, 0.01 * run.path_m + 0.005);
  EXPECT_LT(worst_deg, 0.5);
  // The first scan is the start pose itself.
  EXPECT_TRUE(run.scans.front().T_world_camera.isApprox(run.truth.front(), 1e-9));
}

TEST(VoStereoSource, SameMotionSamePoses) {
  const std::vector<Waypoint> motion = {{V(0.8, 1.2, 1.1), 10.0}, {V(1.0, 1.25, 1.1), 16.0}};
  const Drive a = drive(harmex::testing::stereo_room(), motion);
  const Drive b = drive(harmex::testing::stereo_room(), motion);
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    EXPECT_EQ(a.scans[i].T_world_camera.matrix(), b.scans[i].T_world_camera.matrix());
  }
}

TEST(VoStereoSource, BlankViewIsNoPose) {
  // Every solid blank: the first frame has no features, so there is no pose to give.
  const Drive blank = drive(harmex::testing::stereo_room(false, true), {{V(1.0, 1.0, 1.1), 0.0}});
  ASSERT_EQ(blank.scans.size(), 1u);
  EXPECT_FALSE(blank.scans[0].pose_valid);
  EXPECT_EQ(blank.stats.failed_scans, 1);
  EXPECT_EQ(blank.stats.last_status, sense::VoStatus::kTooFewFeatures);
  // Tracking, then turning square onto the blank +x wall from close by: tracking is lost
  // there, and the scan says so instead of returning the held pose as if it were true.
  const Drive lost = drive(harmex::testing::stereo_room(true),
                           {{V(3.6, 1.0, 1.2), -90.0}, {V(3.7, 1.0, 1.2), 0.0}});
  ASSERT_EQ(lost.scans.size(), 2u);
  EXPECT_TRUE(lost.scans[0].pose_valid);
  EXPECT_FALSE(lost.scans[1].pose_valid);
  EXPECT_GT(lost.stats.failed_frames, 0);
}

}  // namespace
}  // namespace harmex::explore
