// Stereo visual odometry (section V-2): the bundle adjustment on exact data, rendered
// sequences with known motion (translation, rotation, both), the failure states (blank
// frame, implausible jump) and the real EuRoC pairs of a vehicle at rest.
#include "harmex/sense/visual_odometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "harmex/core/camera.hpp"
#include "harmex/core/error.hpp"
#include "harmex/sense/stereo_rectifier.hpp"
#include "harmex/sense/trajectory.hpp"
#include "sense/bundle_adjustment.hpp"
#include "sense/synthetic_stereo.hpp"
#include "test_data.hpp"

namespace harmex::sense {
namespace {

using harmex::testing::SyntheticStereo;

double angle_deg(const Eigen::Matrix3d& r) {
  return Eigen::AngleAxisd(r).angle() * 180.0 / std::numbers::pi;
}

// Frames in a sequence: shorter under the sanitizers, where everything runs 3-5x slower.
int frames(int n) { return harmex::testing::sanitized() ? std::max(8, n / 3) : n; }

// One renderer for every test: building the wall textures costs more than a frame.
const SyntheticStereo& scene() {
  static const SyntheticStereo s;
  return s;
}

struct SequenceRun {
  Trajectory estimate, truth;
  std::vector<VoFrameResult> results;
};

SequenceRun track_sequence(const std::vector<Eigen::Isometry3d>& poses,
                           const VoParams& params = {}) {
  StereoVisualOdometry vo(scene().rig(), params);
  vo.set_initial_pose(poses.front());
  SequenceRun run;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    cv::Mat left, right;
    scene().render_pair(poses[i], left, right);
    const double t = 0.05 * static_cast<double>(i);
    run.results.push_back(vo.track(left, right, t));
    run.estimate.push_back({t, run.results.back().T_world_camera});
    run.truth.push_back({t, poses[i]});
  }
  return run;
}

// The measured figures, on one line each, for the record (the assertions are below).
void report(const std::string& what) {
  std::cout << "[ figures  ] " << what << std::endl;
  ::testing::Test::RecordProperty("figures", what);
}

double max_rotation_error_deg(const SequenceRun& run) {
  double worst = 0.0;
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    worst = std::max(worst, angle_deg(run.truth[i].T_world_camera.linear().transpose() *
                                      run.estimate[i].T_world_camera.linear()));
  }
  return worst;
}

void expect_all_tracked(const SequenceRun& run) {
  for (std::size_t i = 0; i < run.results.size(); ++i) {
    EXPECT_TRUE(is_tracked(run.results[i].status))
        << "frame " << i << ": " << to_string(run.results[i].status) << ", "
        << run.results[i].message;
  }
  EXPECT_EQ(run.results.front().status, VoStatus::kInitialized);
}

// The sequences: a camera in the corridor-shaped room of SyntheticStereo (8 x 3.2 x 2.5 m),
// moving a few centimetres and degrees per frame.
std::vector<Eigen::Isometry3d> translation_sequence(int n) {
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < n; ++i) {
    poses.push_back(camera_pose(
        {-2.0 + 0.05 * i, 0.3 * std::sin(0.15 * i), 0.1 * std::sin(0.1 * i)}, 10.0, 0.0));
  }
  return poses;
}

constexpr double kRotationStepDeg = 2.75;
constexpr double kCombinedStepDeg = 2.4;

std::vector<Eigen::Isometry3d> rotation_sequence(int n) {
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < n; ++i) {
    poses.push_back(
        camera_pose({0.0, 0.0, 0.0}, -110.0 + kRotationStepDeg * i, 5.0 * std::sin(0.2 * i)));
  }
  return poses;
}

std::vector<Eigen::Isometry3d> combined_sequence(int n) {
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < n; ++i) {
    poses.push_back(camera_pose({-2.5 + 0.04 * i, -0.5 + 0.03 * i, 0.05 * std::sin(0.2 * i)},
                                20.0 - kCombinedStepDeg * i, 3.0 * std::cos(0.15 * i)));
  }
  return poses;
}

// --- Parameters ------------------------------------------------------------------------

TEST(VisualOdometry, DefaultParamsAreValidAndBadOnesNameTheField) {
  EXPECT_NO_THROW(VoParams{}.validate());
  VoParams p;
  p.window_keyframes = 1;
  try {
    p.validate();
    FAIL() << "window_keyframes = 1 accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("window_keyframes"), std::string::npos) << e.what();
  }
  p = VoParams{};
  p.stereo_ratio = 1.5;
  EXPECT_THROW(p.validate(), InvalidArgument);
  p = VoParams{};
  p.fixed_keyframes = p.window_keyframes;
  EXPECT_THROW(p.validate(), InvalidArgument);
  EXPECT_THROW(StereoVisualOdometry(StereoRig{}, VoParams{}), InvalidArgument);
}

// --- Bundle adjustment on exact data -----------------------------------------------------

TEST(BundleAdjustment, RecoversExactPosesAndPointsWithTheFirstPoseFixed) {
  const StereoRig rig{400.0, 400.0, 255.5, 191.5, 0.12};
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Eigen::Isometry3d> truth;  // T_world_camera
  for (int k = 0; k < 4; ++k) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() =
        Eigen::AngleAxisd(0.04 * k, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
    t.translation() = Eigen::Vector3d(0.08 * k, -0.02 * k, 0.05 * k);
    // Half a turn about the vertical: camera orientations near 180 degrees, where an
    // absolute angle-axis parameterisation would be singular.
    truth.push_back(
        Eigen::Isometry3d(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY())) * t);
  }
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 150; ++i) {
    points.emplace_back(2.0 * uniform(rng), 1.5 * uniform(rng), -4.0 + 1.5 * uniform(rng));
  }
  detail::BaProblem problem;
  for (int k = 0; k < 4; ++k) {
    problem.T_camera_world.push_back(truth[static_cast<std::size_t>(k)].inverse());
    problem.pose_fixed.push_back(k == 0);
  }
  for (const auto& p : points) {
    problem.points_world.push_back(p + 0.03 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    problem.point_fixed.push_back(false);
  }
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 150; ++i) {
      const Eigen::Vector3d c =
          truth[static_cast<std::size_t>(k)].inverse() * points[static_cast<std::size_t>(i)];
      problem.observations.push_back({k, i, rig.fx * c.x() / c.z() + rig.cx,
                                      rig.fy * c.y() / c.z() + rig.cy,
                                      rig.fx * (c.x() - rig.baseline_m) / c.z() + rig.cx, 1.0});
    }
  }
  // Start the free poses 3 cm and about 1 degree off.
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.linear() = Eigen::AngleAxisd(0.015, Eigen::Vector3d::UnitX()).toRotationMatrix();
  off.translation() = Eigen::Vector3d(0.02, -0.01, 0.02);
  for (int k = 1; k < 4; ++k)
    problem.T_camera_world[static_cast<std::size_t>(k)] =
        off * problem.T_camera_world[static_cast<std::size_t>(k)];
  const Eigen::Isometry3d fixed_before = problem.T_camera_world[0];

  const detail::BaSummary summary = detail::bundle_adjust(rig, detail::BaOptions{}, problem);
  ASSERT_TRUE(summary.usable) << summary.message;
  EXPECT_LT(summary.final_cost, 1e-10) << summary.message;
  EXPECT_TRUE(problem.T_camera_world[0].isApprox(fixed_before, 0.0)) << "the gauge pose moved";
  for (int k = 1; k < 4; ++k) {
    const Eigen::Isometry3d e =
        truth[static_cast<std::size_t>(k)] * problem.T_camera_world[static_cast<std::size_t>(k)];
    EXPECT_LT(e.translation().norm(), 1e-7) << "pose " << k;
    EXPECT_LT(angle_deg(e.linear()), 1e-6) << "pose " << k;
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_LT((problem.points_world[i] - points[i]).norm(), 1e-6) << "point " << i;
  }
  // The residual the solver minimised is zero at the truth, and one pixel off is one.
  detail::BaObservation o = problem.observations[5];
  EXPECT_LT(detail::stereo_residual(rig, truth[0].inverse(), points[5], o).norm(), 1e-9);
  o.u_left += 1.0;
  EXPECT_NEAR(detail::stereo_residual(rig, truth[0].inverse(), points[5], o).norm(), 1.0, 1e-9);
}

// --- Rendered sequences with known motion --------------------------------------------------

TEST(VisualOdometry, TracksATranslationWithinOnePercentOfThePath) {
  const SequenceRun run = track_sequence(translation_sequence(frames(30)));
  expect_all_tracked(run);
  const double length = path_length_m(run.truth);
  const AteResult ate = absolute_trajectory_error(run.estimate, run.truth);
  ASSERT_EQ(ate.status, TrajectoryErrorStatus::kOk);
  // The initial pose was given: the estimate is in the true world frame without alignment.
  AteParams raw;
  raw.align = false;
  const double raw_m = absolute_trajectory_error(run.estimate, run.truth, raw).rmse_m;
  report("translation: " + std::to_string(run.truth.size()) + " frames, path " +
         std::to_string(length) + " m, ATE " + std::to_string(ate.rmse_m) + " m (" +
         std::to_string(100.0 * ate.rmse_m / length) + "% of the path), unaligned " +
         std::to_string(raw_m) + " m, max rotation error " +
         std::to_string(max_rotation_error_deg(run)) + " deg");
  EXPECT_LT(ate.rmse_m, 0.01 * length) << "path " << length << " m";
  EXPECT_LT(raw_m, 0.01 * length);
  EXPECT_LT(max_rotation_error_deg(run), 0.5);
  // Keyframes were made (the motion exceeds keyframe_translation_m) and most were not.
  const auto keyframes = std::count_if(run.results.begin(), run.results.end(),
                                       [](const VoFrameResult& r) { return r.keyframe; });
  EXPECT_GT(keyframes, 2);
  EXPECT_LT(keyframes, static_cast<long>(run.results.size()));
}

TEST(VisualOdometry, TracksARotationInPlace) {
  const int n = frames(28);
  const SequenceRun run = track_sequence(rotation_sequence(n));
  expect_all_tracked(run);
  const double total_deg = kRotationStepDeg * (n - 1);
  // No path to speak of: the position must stay put to a centimetre, and the orientation
  // error stay below 1% of the rotation.
  AteParams raw;
  raw.align = false;
  const double raw_m = absolute_trajectory_error(run.estimate, run.truth, raw).rmse_m;
  report("rotation: " + std::to_string(n) + " frames, " + std::to_string(total_deg) +
         " deg of yaw, position RMSE " + std::to_string(raw_m) + " m, max rotation error " +
         std::to_string(max_rotation_error_deg(run)) + " deg");
  EXPECT_LT(raw_m, 0.01);
  EXPECT_LT(max_rotation_error_deg(run), 0.01 * total_deg) << "of " << total_deg << " deg";
}

TEST(VisualOdometry, TracksCombinedTranslationAndRotation) {
  const int n = frames(30);
  const SequenceRun run = track_sequence(combined_sequence(n));
  expect_all_tracked(run);
  const double length = path_length_m(run.truth);
  const AteResult ate = absolute_trajectory_error(run.estimate, run.truth);
  ASSERT_EQ(ate.status, TrajectoryErrorStatus::kOk);
  report("combined: " + std::to_string(n) + " frames, path " + std::to_string(length) + " m and " +
         std::to_string(kCombinedStepDeg * (n - 1)) + " deg of yaw, ATE " +
         std::to_string(ate.rmse_m) + " m (" + std::to_string(100.0 * ate.rmse_m / length) +
         "% of the path), max rotation error " + std::to_string(max_rotation_error_deg(run)) +
         " deg");
  EXPECT_LT(ate.rmse_m, 0.01 * length) << "path " << length << " m";
  EXPECT_LT(max_rotation_error_deg(run), 0.01 * kCombinedStepDeg * (n - 1));
}

TEST(VisualOdometry, IsDeterministic) {
  const auto poses = combined_sequence(harmex::testing::sanitized() ? 5 : 8);
  const SequenceRun a = track_sequence(poses);
  const SequenceRun b = track_sequence(poses);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(a.results[i].inliers, b.results[i].inliers) << "frame " << i;
    EXPECT_TRUE(a.estimate[i].T_world_camera.isApprox(b.estimate[i].T_world_camera, 0.0))
        << "frame " << i;
  }
}

// --- Failure states -------------------------------------------------------------------------

TEST(VisualOdometry, BlankFramesReportFailureAndHoldThePose) {
  const auto poses = translation_sequence(8);
  StereoVisualOdometry vo(scene().rig());
  vo.set_initial_pose(poses[0]);
  const cv::Mat blank(scene().params().height, scene().params().width, CV_8UC1, cv::Scalar(128));

  // A blank first frame cannot define the world: the initial pose holds.
  VoFrameResult r = vo.track(blank, blank, 0.0);
  EXPECT_EQ(r.status, VoStatus::kTooFewFeatures);
  EXPECT_FALSE(is_tracked(r.status));
  EXPECT_EQ(r.features, 0);
  EXPECT_TRUE(r.T_world_camera.isApprox(poses[0], 0.0));
  EXPECT_FALSE(vo.initialized());

  cv::Mat left, right;
  for (int i = 0; i < 4; ++i) {
    scene().render_pair(poses[static_cast<std::size_t>(i)], left, right);
    r = vo.track(left, right, 0.05 * (i + 1));
    ASSERT_TRUE(is_tracked(r.status)) << "frame " << i << ": " << r.message;
  }
  const Eigen::Isometry3d before = r.T_world_camera;
  // Two blank frames mid-sequence: failures, counted, the last pose held exactly.
  for (int k = 1; k <= 2; ++k) {
    r = vo.track(blank, blank, 0.3 + 0.05 * k);
    EXPECT_EQ(r.status, VoStatus::kTooFewFeatures) << r.message;
    EXPECT_EQ(r.failures_in_a_row, k);
    EXPECT_TRUE(r.T_world_camera.isApprox(before, 0.0));
    EXPECT_TRUE(vo.pose().isApprox(before, 0.0));
  }
  // Textured frames again: tracking resumes against the map, at the true pose.
  for (int i = 4; i < 8; ++i) {
    scene().render_pair(poses[static_cast<std::size_t>(i)], left, right);
    r = vo.track(left, right, 0.5 + 0.05 * i);
    ASSERT_EQ(r.status, VoStatus::kOk) << "frame " << i << ": " << r.message;
    EXPECT_EQ(r.failures_in_a_row, 0);
    EXPECT_LT(
        (r.T_world_camera.translation() - poses[static_cast<std::size_t>(i)].translation()).norm(),
        0.01);
  }
}

TEST(VisualOdometry, AJumpAboveTheLimitsIsRejectedAndThePoseHolds) {
  const Eigen::Isometry3d start = camera_pose({-2.0, 0.0, 0.0}, 5.0, 0.0);
  const Eigen::Isometry3d near = camera_pose({-1.98, 0.0, 0.0}, 5.0, 0.0);
  const Eigen::Isometry3d far = camera_pose({-1.80, 0.05, 0.0}, 12.0, 0.0);  // 20 cm, 7 deg
  auto run = [&](const VoParams& params) {
    StereoVisualOdometry vo(scene().rig(), params);
    vo.set_initial_pose(start);
    cv::Mat left, right;
    std::vector<VoFrameResult> out;
    double t = 0.0;
    for (const auto& pose : {start, near, far}) {
      scene().render_pair(pose, left, right);
      out.push_back(vo.track(left, right, t += 0.05));
    }
    return out;
  };
  // The default limits accept the step, and it is measured correctly: the frame itself is
  // trackable, so the rejection below is the plausibility check's doing.
  const auto accepted = run(VoParams{});
  ASSERT_EQ(accepted[2].status, VoStatus::kOk) << accepted[2].message;
  EXPECT_LT((accepted[2].T_world_camera.translation() - far.translation()).norm(), 0.01);

  VoParams strict;
  strict.max_translation_m = 0.1;
  const auto rejected = run(strict);
  ASSERT_EQ(rejected[1].status, VoStatus::kOk) << rejected[1].message;
  EXPECT_EQ(rejected[2].status, VoStatus::kImplausibleJump) << rejected[2].message;
  EXPECT_TRUE(rejected[2].T_world_camera.isApprox(rejected[1].T_world_camera, 0.0));

  VoParams strict_rotation;
  strict_rotation.max_rotation_deg = 3.0;
  EXPECT_EQ(run(strict_rotation)[2].status, VoStatus::kImplausibleJump);
}

TEST(VisualOdometry, FirstFrameDefinesTheWorldUnlessAnInitialPoseIsGiven) {
  cv::Mat left, right;
  const Eigen::Isometry3d pose = camera_pose({-1.0, 0.2, 0.1}, 15.0, 3.0);
  scene().render_pair(pose, left, right);
  StereoVisualOdometry vo(scene().rig());
  VoFrameResult r = vo.track(left, right, 0.0);
  ASSERT_EQ(r.status, VoStatus::kInitialized) << r.message;
  EXPECT_TRUE(r.keyframe);
  EXPECT_TRUE(r.T_world_camera.isApprox(Eigen::Isometry3d::Identity(), 0.0));
  EXPECT_EQ(vo.num_keyframes(), 1);
  EXPECT_EQ(vo.num_landmarks(), r.features);
  // The same frame again: no motion.
  r = vo.track(left, right, 0.05);
  ASSERT_EQ(r.status, VoStatus::kOk) << r.message;
  EXPECT_LT(r.T_world_camera.translation().norm(), 1e-3);

  vo.set_initial_pose(pose);
  EXPECT_FALSE(vo.initialized());
  r = vo.track(left, right, 0.0);  // a new start: timestamps may begin again
  ASSERT_EQ(r.status, VoStatus::kInitialized);
  EXPECT_TRUE(r.T_world_camera.isApprox(pose, 0.0));
  vo.reset();
  EXPECT_TRUE(vo.pose().isApprox(Eigen::Isometry3d::Identity(), 0.0));
  EXPECT_EQ(vo.num_keyframes(), 0);
}

TEST(VisualOdometry, RejectsBadInput) {
  StereoVisualOdometry vo(scene().rig());
  cv::Mat left, right;
  scene().render_pair(camera_pose({0.0, 0.0, 0.0}, 0.0, 0.0), left, right);
  EXPECT_THROW(vo.track(cv::Mat(), right, 0.0), InvalidArgument);
  EXPECT_THROW(vo.track(left, right(cv::Rect(0, 0, 100, 100)), 0.0), InvalidArgument);
  cv::Mat float_image;
  left.convertTo(float_image, CV_32F);
  EXPECT_THROW(vo.track(float_image, float_image, 0.0), InvalidArgument);
  EXPECT_THROW(vo.track(left, right, std::nan("")), InvalidArgument);
  ASSERT_TRUE(is_tracked(vo.track(left, right, 1.0).status));
  EXPECT_THROW(vo.track(left, right, 1.0), InvalidArgument);  // not after the last frame
  cv::Mat small_left, small_right;
  cv::resize(left, small_left, cv::Size(256, 192));
  cv::resize(right, small_right, cv::Size(256, 192));
  EXPECT_THROW(vo.track(small_left, small_right, 2.0), InvalidArgument);  // size changed
  EXPECT_THROW(vo.set_initial_pose(Eigen::Isometry3d(Eigen::Matrix4d::Zero())), InvalidArgument);
}

// --- Real data: EuRoC V1_01_easy, ten pairs with the vehicle at rest -------------------------

TEST(VisualOdometry, EurocPairsAtRestShowNoMotion) {
  namespace fs = std::filesystem;
  const std::string dir = harmex::testing::shared_data("euroc_v1_01_easy_stereo");
  HARMEX_REQUIRE_FILE(dir + "/cam0/sensor.yaml");
  const StereoRectifier rectifier(load_euroc_stereo_dir(dir));
  std::vector<fs::path> names;
  for (const auto& e : fs::directory_iterator(dir + "/cam0/data"))
    names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names.size(), 10u);

  StereoVisualOdometry vo(rectifier.rig());
  Trajectory trajectory;
  for (const auto& name : names) {
    const cv::Mat left_raw = cv::imread(dir + "/cam0/data/" + name.string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat right_raw = cv::imread(dir + "/cam1/data/" + name.string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(left_raw.empty() || right_raw.empty()) << name;
    cv::Mat left, right;
    rectifier.rectify(left_raw, right_raw, left, right);
    const double t = std::stod(name.stem().string()) * 1e-9;
    const VoFrameResult r = vo.track(left, right, t);
    ASSERT_TRUE(is_tracked(r.status)) << name << ": " << r.message;
    EXPECT_GT(r.features, 100) << name;
    trajectory.push_back({t, r.T_world_camera});
  }
  // In total, along the way and from the first frame: below 1 cm and 0.5 degrees.
  double turned_deg = 0.0, furthest_deg = 0.0, furthest_m = 0.0;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    turned_deg += angle_deg(trajectory[i - 1].T_world_camera.linear().transpose() *
                            trajectory[i].T_world_camera.linear());
    const Eigen::Isometry3d from_first =
        trajectory.front().T_world_camera.inverse() * trajectory[i].T_world_camera;
    furthest_m = std::max(furthest_m, from_first.translation().norm());
    furthest_deg = std::max(furthest_deg, angle_deg(from_first.linear()));
  }
  report("euroc at rest: path " + std::to_string(path_length_m(trajectory)) +
         " m, furthest from the first frame " + std::to_string(furthest_m) + " m, turned " +
         std::to_string(turned_deg) + " deg, largest turn from the first frame " +
         std::to_string(furthest_deg) + " deg");
  EXPECT_LT(path_length_m(trajectory), 0.01);
  EXPECT_LT(furthest_m, 0.01);
  EXPECT_LT(turned_deg, 0.5);
  EXPECT_LT(furthest_deg, 0.5);
}

}  // namespace
}  // namespace harmex::sense
