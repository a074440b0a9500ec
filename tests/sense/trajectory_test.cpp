// Trajectory utilities: the TUM format round trip, and the ATE and RPE against analytic
// answers (a rigid copy has ATE 0; known perturbations give known errors).
#include "harmex/sense/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::sense {
namespace {

Eigen::Isometry3d pose(double x, double y, double z, double angle_rad = 0.0,
                       const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

Eigen::Isometry3d random_pose(std::mt19937_64& rng, double spread_m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return pose(spread_m * u(rng), spread_m * u(rng), spread_m * u(rng), 3.0 * u(rng),
              Eigen::Vector3d(u(rng), u(rng), u(rng)) + Eigen::Vector3d(0, 0, 0.01));
}

// A wandering trajectory of n poses, 0.1 s apart.
Trajectory random_walk(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, 0.05);
  Trajectory t;
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  for (int i = 0; i < n; ++i) {
    t.push_back({100.0 + 0.1 * i, p});
    p = p * pose(0.05 + step(rng), step(rng), step(rng), step(rng),
                 Eigen::Vector3d(step(rng), step(rng), 1.0));
  }
  return t;
}

TEST(Trajectory, TumRoundTripIsExact) {
  Trajectory t = random_walk(3, 25);
  t[3].timestamp_s = 1403715273.262142976;  // EuRoC-sized stamps survive too
  t[4].timestamp_s = 1403715273.312143104;
  for (std::size_t i = 5; i < t.size(); ++i) t[i].timestamp_s = t[i - 1].timestamp_s + 0.05;
  std::stringstream s;
  write_tum(s, t);
  // One line per pose, 8 numbers each.
  std::string first;
  std::getline(std::stringstream(s.str()), first);
  std::istringstream fields(first);
  int count = 0;
  for (double v; fields >> v;) ++count;
  EXPECT_EQ(count, 8);
  const Trajectory back = read_tum(s, "memory");
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(back[i].timestamp_s, t[i].timestamp_s, 1e-9);
    EXPECT_TRUE(back[i].T_world_camera.isApprox(t[i].T_world_camera, 1e-12)) << i;
  }

  const auto path = std::filesystem::temp_directory_path() / "harmex_trajectory_test.txt";
  write_tum(path.string(), t);
  const Trajectory from_file = read_tum(path.string());
  ASSERT_EQ(from_file.size(), t.size());
  EXPECT_TRUE(from_file.back().T_world_camera.isApprox(t.back().T_world_camera, 1e-12));
  std::filesystem::remove(path);
}

TEST(Trajectory, ReaderSkipsCommentsAndNamesTheBadLine) {
  std::istringstream good(
      "# timestamp tx ty tz qx qy qz qw\n\n1.0 1 2 3 0 0 0 1\n  2.0 1 2 3 0 0 0.70710678 "
      "0.70710678\n");
  const Trajectory t = read_tum(good, "good");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0].timestamp_s, 1.0);
  EXPECT_TRUE(t[0].T_world_camera.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_NEAR(Eigen::AngleAxisd(t[1].T_world_camera.linear()).angle(), std::numbers::pi / 2, 1e-7);

  auto message = [](const std::string& text) {
    std::istringstream in(text);
    try {
      read_tum(in, "f.txt");
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("1 2 3\n").find("f.txt:1:"), std::string::npos);
  EXPECT_NE(message("# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 x\n").find("f.txt:3:"), std::string::npos);
  EXPECT_NE(message("1 0 0 0 0 0 0 1 9\n").find("more than 8"), std::string::npos);
  EXPECT_NE(message("1 0 0 0 0 0 0 2\n").find("not unit"), std::string::npos);
  EXPECT_NE(message("1 0 0 nan 0 0 0 1\n").find("f.txt:1:"), std::string::npos);
  EXPECT_THROW(read_tum(std::string("/nonexistent/harmex/traj.txt")), IoError);
  EXPECT_THROW(write_tum(std::string("/nonexistent/harmex/traj.txt"), Trajectory{}), IoError);
}

TEST(Trajectory, AteOfARigidCopyIsZero) {
  const Trajectory reference = random_walk(7, 40);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Isometry3d motion = random_pose(rng, 10.0);
    Trajectory moved = reference;
    for (auto& p : moved) p.T_world_camera = motion * p.T_world_camera;
    const AteResult ate = absolute_trajectory_error(moved, reference);
    ASSERT_EQ(ate.status, TrajectoryErrorStatus::kOk);
    EXPECT_EQ(ate.pairs, reference.size());
    EXPECT_LT(ate.rmse_m, 1e-9);
    EXPECT_LT(ate.max_m, 1e-9);
    // The alignment found is the inverse of the motion applied.
    EXPECT_TRUE(
        (ate.T_reference_estimate * motion).matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-9));
    // Without the alignment the offset shows.
    AteParams raw;
    raw.align = false;
    EXPECT_GT(absolute_trajectory_error(moved, reference, raw).rmse_m, 1e-3);
  }
  EXPECT_LT(absolute_trajectory_error(reference, reference).rmse_m, 1e-12);
}

TEST(Trajectory, AteOfKnownPerturbationsIsTheAnalyticValue) {
  // Four positions on a square in the z = 0 plane, the estimate moved +d, -d, +d, -d along z:
  // the perturbation is orthogonal to every rigid motion's effect (sum_i e_i p_i^T = 0 and
  // sum_i e_i = 0), so the best alignment is the identity and every error is d.
  const double d = 0.07;
  Trajectory reference, estimate;
  const double xy[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  for (int i = 0; i < 4; ++i) {
    reference.push_back({1.0 * i, pose(xy[i][0], xy[i][1], 0.0)});
    estimate.push_back({1.0 * i, pose(xy[i][0], xy[i][1], (i % 2 == 0 ? d : -d))});
  }
  AteResult ate = absolute_trajectory_error(estimate, reference);
  ASSERT_EQ(ate.status, TrajectoryErrorStatus::kOk);
  EXPECT_NEAR(ate.rmse_m, d, 1e-12);
  EXPECT_NEAR(ate.mean_m, d, 1e-12);
  EXPECT_NEAR(ate.median_m, d, 1e-12);
  EXPECT_NEAR(ate.max_m, d, 1e-12);

  // A scale error s: the best rigid alignment keeps the shape (R = I, centroids matched),
  // leaving |s - 1| times the RMS distance from the centroid; a similarity removes it.
  const Trajectory walk = random_walk(5, 30);
  const double s = 1.03;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : walk) centroid += p.T_world_camera.translation();
  centroid /= static_cast<double>(walk.size());
  double spread = 0.0;
  Trajectory scaled = walk;
  for (auto& p : scaled) {
    const Eigen::Vector3d r = p.T_world_camera.translation() - centroid;
    spread += r.squaredNorm();
    p.T_world_camera.translation() = centroid + s * r + Eigen::Vector3d(0.4, -0.2, 1.0);
  }
  spread = std::sqrt(spread / static_cast<double>(walk.size()));
  ate = absolute_trajectory_error(scaled, walk);
  EXPECT_NEAR(ate.rmse_m, (s - 1.0) * spread, 1e-9);
  AteParams sim3;
  sim3.with_scale = true;
  ate = absolute_trajectory_error(scaled, walk, sim3);
  EXPECT_LT(ate.rmse_m, 1e-9);
  EXPECT_NEAR(ate.scale, 1.0 / s, 1e-9);
}

TEST(Trajectory, AssociationPairsNearestStampsWithinTheWindow) {
  Trajectory reference, estimate;
  for (int i = 0; i < 10; ++i) reference.push_back({1.0 * i, pose(i, 0, 0)});
  for (int i = 0; i < 10; ++i)
    estimate.push_back({1.0 * i + (i % 3 == 0 ? 0.004 : 0.2), pose(i, 0, 0)});
  const auto pairs = associate(estimate, reference, 0.01);
  ASSERT_EQ(pairs.size(), 4u);  // i = 0, 3, 6, 9
  for (const auto& [e, r] : pairs) {
    EXPECT_EQ(e, r);
    EXPECT_EQ(e % 3, 0u);
  }
  EXPECT_EQ(associate(estimate, reference, 0.5).size(), 10u);
  AteParams tight;
  tight.max_time_difference_s = 0.001;
  EXPECT_EQ(absolute_trajectory_error(estimate, reference, tight).status,
            TrajectoryErrorStatus::kTooFewPairs);
  Trajectory unsorted = reference;
  std::swap(unsorted[2], unsorted[3]);
  EXPECT_THROW(associate(estimate, unsorted, 0.01), InvalidArgument);
  EXPECT_THROW(associate(estimate, reference, -1.0), InvalidArgument);
}

TEST(Trajectory, RpeOfKnownDriftsIsTheAnalyticValue) {
  // Straight along x at 5 cm per pose, 3 m in all.
  Trajectory reference;
  for (int i = 0; i <= 60; ++i) reference.push_back({0.1 * i, pose(0.05 * i, 0.0, 0.0)});
  RpeParams params;
  params.segment_length_m = 0.99;  // 20 strides; clear of the rounding in summing 0.05s
  RpeResult rpe = relative_pose_error(reference, reference, params);
  ASSERT_EQ(rpe.status, TrajectoryErrorStatus::kOk);
  EXPECT_EQ(rpe.segments, 41u);  // starts 0..40 reach a segment before the end
  EXPECT_LT(rpe.translation_rmse_per_m, 1e-12);
  EXPECT_LT(rpe.rotation_rmse_deg_per_m, 1e-9);

  // 1% too long a stride: 0.01 m of error per metre, no rotation.
  Trajectory longer = reference;
  for (auto& p : longer) p.T_world_camera.translation() *= 1.01;
  rpe = relative_pose_error(longer, reference, params);
  EXPECT_NEAR(rpe.translation_rmse_per_m, 0.01, 1e-9);
  EXPECT_NEAR(rpe.translation_mean_per_m, 0.01, 1e-9);
  EXPECT_LT(rpe.rotation_rmse_deg_per_m, 1e-9);

  // A roll about the direction of travel growing by k degrees per metre: rotation error
  // k per metre, and (rolling about x leaves an x step unchanged) no translation error.
  const double k = 2.0;
  Trajectory rolling = reference;
  for (auto& p : rolling) {
    const double x = p.T_world_camera.translation().x();
    p.T_world_camera.linear() =
        Eigen::AngleAxisd(k * x * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX())
            .toRotationMatrix();
  }
  rpe = relative_pose_error(rolling, reference, params);
  EXPECT_NEAR(rpe.rotation_rmse_deg_per_m, k, 1e-9);
  EXPECT_NEAR(rpe.rotation_mean_deg_per_m, k, 1e-9);
  EXPECT_LT(rpe.translation_rmse_per_m, 1e-12);

  // RPE compares relative motions: a rigid copy has none.
  Trajectory moved = longer;
  const Eigen::Isometry3d m = pose(3.0, -1.0, 2.0, 0.7, Eigen::Vector3d(1, 2, 3));
  for (auto& p : moved) p.T_world_camera = m * p.T_world_camera;
  EXPECT_NEAR(relative_pose_error(moved, reference, params).translation_rmse_per_m, 0.01, 1e-9);

  params.segment_length_m = 5.0;
  EXPECT_EQ(relative_pose_error(reference, reference, params).status,
            TrajectoryErrorStatus::kPathTooShort);
  params.segment_length_m = 0.0;
  EXPECT_THROW(relative_pose_error(reference, reference, params), InvalidArgument);
}

TEST(Trajectory, PathLength) {
  Trajectory t;
  EXPECT_EQ(path_length_m(t), 0.0);
  t.push_back({0.0, pose(0, 0, 0)});
  t.push_back({1.0, pose(3, 4, 0)});
  t.push_back({2.0, pose(3, 4, 2)});
  EXPECT_DOUBLE_EQ(path_length_m(t), 7.0);
}

}  // namespace
}  // namespace harmex::sense
