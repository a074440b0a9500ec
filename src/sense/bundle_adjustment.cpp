#include "bundle_adjustment.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <array>
#include <cmath>

namespace harmex::sense::detail {

namespace {

// A pose block is a small correction d = (w, u) applied on the left of the pose it
// started from, T = [exp(w) | u] * T0: the rotation vector stays near zero, far from the
// angle-axis singularity at 180 degrees that an absolute camera orientation can reach.
using PoseBlock = std::array<double, 6>;

Eigen::Isometry3d correction(const PoseBlock& b) {
  const Eigen::Vector3d w(b[0], b[1], b[2]);
  const double angle = w.norm();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (angle > 0.0) t.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  t.translation() = Eigen::Vector3d(b[3], b[4], b[5]);
  return t;
}

// The stereo reprojection error of the header, differentiated by Ceres' automatic
// differentiation (exact Jacobians, no hand-written derivative to get wrong).
struct StereoReprojection {
  double fx, fy, cx, cy, b;
  double u_left, v, u_right, inv_sigma;
  std::array<double, 9> r0;  // T0 of the pose block, row-major rotation ...
  std::array<double, 3> t0;  // ... and translation

  template <typename T>
  bool operator()(const T* pose, const T* point, T* residual) const {
    T q[3];
    for (int i = 0; i < 3; ++i) {
      q[i] = T(r0[3 * i]) * point[0] + T(r0[3 * i + 1]) * point[1] + T(r0[3 * i + 2]) * point[2] +
             T(t0[i]);
    }
    T p[3];
    ceres::AngleAxisRotatePoint(pose, q, p);
    p[0] += pose[3];
    p[1] += pose[4];
    p[2] += pose[5];
    // Behind (or on) the camera the projection is meaningless: reject the step.
    if (!(p[2] > T(1e-6))) return false;
    const T inv_z = T(1.0) / p[2];
    residual[0] = (T(fx) * p[0] * inv_z + T(cx) - T(u_left)) * T(inv_sigma);
    residual[1] = (T(fy) * p[1] * inv_z + T(cy) - T(v)) * T(inv_sigma);
    residual[2] = (T(fx) * (p[0] - T(b)) * inv_z + T(cx) - T(u_right)) * T(inv_sigma);
    return true;
  }
};

}  // namespace

Eigen::Vector3d stereo_residual(const StereoRig& rig, const Eigen::Isometry3d& T_camera_world,
                                const Eigen::Vector3d& point_world, const BaObservation& obs) {
  const Eigen::Vector3d p = T_camera_world * point_world;
  if (!(p.z() > 1e-6)) return Eigen::Vector3d::Constant(1e6);
  const double inv_sigma = 1.0 / obs.sigma_px;
  return Eigen::Vector3d(
      (rig.fx * p.x() / p.z() + rig.cx - obs.u_left) * inv_sigma,
      (rig.fy * p.y() / p.z() + rig.cy - obs.v) * inv_sigma,
      (rig.fx * (p.x() - rig.baseline_m) / p.z() + rig.cx - obs.u_right) * inv_sigma);
}

BaSummary bundle_adjust(const StereoRig& rig, const BaOptions& options, BaProblem& problem) {
  BaSummary summary;
  std::vector<PoseBlock> poses(problem.T_camera_world.size(), PoseBlock{});
  std::vector<Eigen::Vector3d> points = problem.points_world;

  ceres::Problem::Options problem_options;
  // The loss function is owned here, once, for all residual blocks.
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  ceres::HuberLoss loss(options.huber_px);
  std::vector<bool> used_pose(poses.size(), false), used_point(points.size(), false);
  for (const BaObservation& o : problem.observations) {
    const auto pi = static_cast<std::size_t>(o.pose);
    const auto li = static_cast<std::size_t>(o.landmark);
    const Eigen::Isometry3d& t0 = problem.T_camera_world[pi];
    // An observation already behind its camera has no projection to start from; the
    // solver would stop at its first evaluation. The caller's outlier test drops it.
    if (!((t0 * points[li]).z() > 1e-6)) {
      ++summary.skipped;
      continue;
    }
    StereoReprojection* functor =
        new StereoReprojection{rig.fx,
                               rig.fy,
                               rig.cx,
                               rig.cy,
                               rig.baseline_m,
                               o.u_left,
                               o.v,
                               o.u_right,
                               1.0 / o.sigma_px,
                               {},
                               {t0.translation().x(), t0.translation().y(), t0.translation().z()}};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        functor->r0[static_cast<std::size_t>(3 * i + j)] = t0.linear()(i, j);
    }
    auto* cost = new ceres::AutoDiffCostFunction<StereoReprojection, 3, 6, 3>(functor);
    ceres_problem.AddResidualBlock(cost, &loss, poses[pi].data(), points[li].data());
    used_pose[pi] = true;
    used_point[li] = true;
  }
  bool any_free_point = false, any_free_pose = false;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!used_pose[i]) continue;
    if (problem.pose_fixed[i]) {
      ceres_problem.SetParameterBlockConstant(poses[i].data());
    } else {
      any_free_pose = true;
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!used_point[i]) continue;
    if (problem.point_fixed[i]) {
      ceres_problem.SetParameterBlockConstant(points[i].data());
    } else {
      any_free_point = true;
    }
  }
  if (!any_free_pose && !any_free_point) {
    summary.usable = true;
    summary.message = "nothing to optimise";
    return summary;
  }

  ceres::Solver::Options solver_options;
  // Points eliminated by the Schur complement when there are any; one thread, so the
  // result does not depend on scheduling.
  solver_options.linear_solver_type = any_free_point ? ceres::DENSE_SCHUR : ceres::DENSE_QR;
  solver_options.num_threads = 1;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &ceres_problem, &ceres_summary);

  summary.iterations = static_cast<int>(ceres_summary.iterations.size());
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  summary.message = ceres_summary.BriefReport();
  summary.usable = ceres_summary.IsSolutionUsable() && std::isfinite(ceres_summary.final_cost);
  if (!summary.usable) return summary;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (used_pose[i] && !problem.pose_fixed[i]) {
      problem.T_camera_world[i] = correction(poses[i]) * problem.T_camera_world[i];
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (used_point[i] && !problem.point_fixed[i]) problem.points_world[i] = points[i];
  }
  return summary;
}

}  // namespace harmex::sense::detail
