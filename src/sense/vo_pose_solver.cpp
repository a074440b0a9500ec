#include "vo_pose_solver.hpp"

#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <utility>

namespace harmex::sense::detail {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double rotation_deg(const Eigen::Matrix3d& r) { return Eigen::AngleAxisd(r).angle() * kRadToDeg; }

Eigen::Isometry3d from_cv(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.linear()(i, j) = r.at<double>(i, j);
    t.translation()(i) = tvec.at<double>(i);
  }
  return t;
}

// Marks the solution failed; returns false, for the caller to return.
bool fail(PoseSolution& out, VoStatus status, std::string message) {
  out.status = status;
  out.message = std::move(message);
  return false;
}

}  // namespace

PoseStep pose_step(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
  const Eigen::Isometry3d step = from.inverse() * to;
  return {step.translation().norm(), rotation_deg(step.linear())};
}

PoseSolver::PoseSolver(const StereoRig& rig, const VoParams& params) : rig_(rig), params_(params) {}

StepLimits PoseSolver::limits(bool odometry) const {
  // With odometry the prediction is close (its noise over the frames since the last
  // tracked one): a pose that disagrees with it by more than the odometry limits is a
  // wrong one (a view whose features crowd into a corner, a fresh map's first frames).
  if (odometry) return {params_.odometry_max_error_m, params_.odometry_max_error_deg};
  return {params_.max_translation_m, params_.max_rotation_deg};
}

PoseSolution PoseSolver::solve(const Correspondences& matches,
                               const Eigen::Isometry3d& T_world_keyframe,
                               const Eigen::Isometry3d& predicted, bool odometry) const {
  PoseSolution out;
  Eigen::Isometry3d T_cw = Eigen::Isometry3d::Identity();
  if (!ransac(matches, T_world_keyframe, T_cw, out) || !refine(matches, T_cw, out)) return out;
  out.T_world_camera = T_cw.inverse();
  plausible(predicted, odometry, out);
  return out;
}

// Pose from 3D-2D correspondences, RANSAC (in the keyframe's frame).
bool PoseSolver::ransac(const Correspondences& matches, const Eigen::Isometry3d& T_world_keyframe,
                        Eigen::Isometry3d& T_camera_world, PoseSolution& out) const {
  const VoParams& p = params_;
  const Eigen::Isometry3d T_kf_world = T_world_keyframe.inverse();
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (std::size_t m = 0; m < matches.observations.size(); ++m) {
    const Eigen::Vector3d pk = T_kf_world * matches.points_world[m];
    object.emplace_back(pk.x(), pk.y(), pk.z());
    image.emplace_back(matches.observations[m].u_left, matches.observations[m].v);
  }
  const cv::Mat k =
      (cv::Mat_<double>(3, 3) << rig_.fx, 0.0, rig_.cx, 0.0, rig_.fy, rig_.cy, 0.0, 0.0, 1.0);
  cv::Mat rvec, tvec;
  std::vector<int> ransac_inliers;
  cv::setRNGSeed(p.ransac_seed);
  bool ok = false;
  try {
    ok = cv::solvePnPRansac(object, image, k, cv::noArray(), rvec, tvec, false, p.ransac_iterations,
                            static_cast<float>(p.ransac_reprojection_px), p.ransac_confidence,
                            ransac_inliers, cv::SOLVEPNP_EPNP);
  } catch (const cv::Exception& e) {
    return fail(out, VoStatus::kRansacFailed, std::string("solvePnPRansac: ") + e.err);
  }
  if (!ok || static_cast<int>(ransac_inliers.size()) < p.min_inliers) {
    out.inliers = static_cast<int>(ransac_inliers.size());
    return fail(out, VoStatus::kRansacFailed,
                "RANSAC found " + std::to_string(ransac_inliers.size()) + " inliers of " +
                    std::to_string(matches.observations.size()) + ", need " +
                    std::to_string(p.min_inliers));
  }
  T_camera_world = from_cv(rvec, tvec) * T_kf_world;
  if (!T_camera_world.matrix().allFinite()) {
    return fail(out, VoStatus::kRansacFailed, "RANSAC returned a non-finite pose");
  }
  out.inlier.assign(matches.observations.size(), 0);
  for (int i : ransac_inliers) out.inlier[static_cast<std::size_t>(i)] = 1;
  return true;
}

// Motion-only refinement of the stereo reprojection error (Huber), twice: first over the
// RANSAC inliers, then over every match the refined pose explains.
bool PoseSolver::refine(const Correspondences& matches, Eigen::Isometry3d& T_camera_world,
                        PoseSolution& out) const {
  const VoParams& p = params_;
  BaOptions options;
  options.huber_px = p.huber_px;
  options.max_iterations = p.motion_max_iterations;
  const std::size_t n = matches.observations.size();
  int n_inliers = 0;
  for (int round = 0; round < 2; ++round) {
    BaProblem problem;
    problem.T_camera_world = {T_camera_world};
    problem.pose_fixed = {false};
    problem.points_world = matches.points_world;
    problem.point_fixed.assign(n, true);
    for (std::size_t m = 0; m < n; ++m) {
      if (out.inlier[m]) problem.observations.push_back(matches.observations[m]);
    }
    const BaSummary summary = bundle_adjust(rig_, options, problem);
    if (!summary.usable) {
      return fail(out, VoStatus::kRansacFailed, "motion refinement failed: " + summary.message);
    }
    T_camera_world = problem.T_camera_world[0];
    n_inliers = 0;
    for (std::size_t m = 0; m < n; ++m) {
      out.inlier[m] =
          stereo_residual(rig_, T_camera_world, matches.points_world[m], matches.observations[m])
              .norm() <= p.outlier_px;
      n_inliers += out.inlier[m];
    }
    if (n_inliers < p.min_inliers) break;
  }
  out.inliers = n_inliers;
  if (n_inliers < p.min_inliers) {
    return fail(out, VoStatus::kRansacFailed,
                std::to_string(n_inliers) + " inliers after refinement, need " +
                    std::to_string(p.min_inliers));
  }
  return true;
}

// Plausibility against the prediction: a camera cannot move that far in one frame; a wrong
// pose can.
bool PoseSolver::plausible(const Eigen::Isometry3d& predicted, bool odometry,
                           PoseSolution& out) const {
  const PoseStep step = pose_step(predicted, out.T_world_camera);
  const StepLimits limit = limits(odometry);
  if (step.m > limit.m || step.deg > limit.deg) {
    return fail(out, VoStatus::kImplausibleJump,
                "moved " + std::to_string(step.m) + " m and " + std::to_string(step.deg) +
                    " deg from the predicted pose (limits " + std::to_string(limit.m) + " m, " +
                    std::to_string(limit.deg) + " deg)");
  }
  return true;
}

}  // namespace harmex::sense::detail
