// The visual-odometry source (issue 9): on a short rendered motion, fed frames at the
// pass-through spacing, it tracks with a small error; on a blank view it says pose_valid =
// false instead of returning a pose; after a gap of blank frames it tracks again, with the
// odometry's error across the gap only; the same motion gives the same poses twice.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "harmex/sim/world.hpp"
#include "harmex/sources/vo_stereo_source.hpp"
#include "sources/stereo_test_worlds.hpp"
#include "test_data.hpp"

namespace harmex::sources {
namespace {

using V = Eigen::Vector3d;

struct Waypoint {
  V position;
  double yaw_deg;
};

struct Drive {
  std::vector<explore::Scan> scans;
  std::vector<Eigen::Isometry3d> truth;
  double path_m = 0.0;
  VoSourceStats stats;
};

/// Moves through the waypoints the way the explorer does: a scan at each waypoint and
/// pass_through() every pass_spacing_m / pass_spacing_deg in between.
Drive drive(const sim::WorldSpec& spec, const std::vector<Waypoint>& waypoints,
            const VoStereoParams& params = {}) {
  const sim::World world(spec);
  sim::StereoCamera camera(world, spec.camera, 1);
  VoStereoSource source(camera, spec.camera.width, spec.camera.height, spec.camera.max_range_m,
                        params);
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

double angle_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / std::numbers::pi;
}

int failed(const VoSourceStats& s, sense::VoStatus status) {
  return s.failed_by_status.at(static_cast<std::size_t>(status));
}

TEST(VoStereoSource, TracksAgainAfterAGapOfBlankFrames) {
  // Tracking the textured -y wall, turning square onto the blank +x wall from 0.5 m (every
  // frame there blank), then on to the textured +y wall, which the map from before the gap
  // never saw: only a restart at the odometry's prediction can track it.
  const std::vector<Waypoint> motion = {{V(3.6, 1.0, 1.2), -90.0},
                                        {V(3.7, 1.0, 1.2), 0.0},
                                        {V(3.7, 1.3, 1.2), 90.0},
                                        {V(3.5, 1.5, 1.2), 110.0}};
  const Drive run = drive(harmex::testing::stereo_room(true), motion);
  ASSERT_EQ(run.scans.size(), motion.size());
  EXPECT_TRUE(run.scans[0].pose_valid);
  // The blank view is a failure, not the held or predicted pose passed off as tracked.
  EXPECT_FALSE(run.scans[1].pose_valid);
  EXPECT_GT(failed(run.stats, sense::VoStatus::kTooFewFeatures), 0);
  EXPECT_EQ(run.stats.failed_scans, 1);
  EXPECT_GE(run.stats.restarts, 1);
  EXPECT_EQ(run.stats.restarts, failed(run.stats, sense::VoStatus::kRestarted));
  EXPECT_LT(run.stats.failed_frames, run.stats.frames / 2);
  // After the gap: tracked again. The error (about 3 cm, 0.8 deg) is mostly from the last
  // frames before it, whose few features crowd into the corner, and the odometry's noise.
  for (std::size_t i = 2; i < run.scans.size(); ++i) {
    ASSERT_TRUE(run.scans[i].pose_valid) << "scan " << i << ": " << run.stats.last_message;
    const double err_m =
        (run.scans[i].T_world_camera.translation() - run.truth[i].translation()).norm();
    const double err_deg = angle_deg(run.scans[i].T_world_camera, run.truth[i]);
    report("after the blank gap, scan " + std::to_string(i) + ": " + std::to_string(1000 * err_m) +
           " mm, " + std::to_string(err_deg) + " deg (" + std::to_string(run.stats.failed_frames) +
           " of " + std::to_string(run.stats.frames) + " frames failed, " +
           std::to_string(run.stats.restarts) + " restart)");
    EXPECT_LT(err_m, 0.05) << "scan " << i;
    EXPECT_LT(err_deg, 2.0) << "scan " << i;
  }
  // Vision alone (no odometry) also tracks again, restarted at the held pose, and still
  // reports the blank view as a failure; its error across the 90-degree gap is not bounded
  // by anything but the gap itself.
  VoStereoParams vision_only;
  vision_only.odometry = false;
  const Drive alone = drive(harmex::testing::stereo_room(true), motion, vision_only);
  EXPECT_FALSE(alone.scans[1].pose_valid);
  EXPECT_GE(alone.stats.restarts, 1);
  EXPECT_TRUE(alone.scans.back().pose_valid);
  EXPECT_GT(angle_deg(alone.scans.back().T_world_camera, run.truth.back()), 20.0);
}

}  // namespace
}  // namespace harmex::sources
