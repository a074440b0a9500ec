#include "harmex/sources/vo_stereo_source.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::sources {

namespace {

cv::Mat as_mat(const sim::GreyImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC1,
                 const_cast<std::uint8_t*>(image.pixels.data()));
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void VoStereoParams::validate() const {
  depth.validate();
  vo.validate();
  if (!(std::isfinite(pass_spacing_m) && pass_spacing_m > 0.0)) {
    throw InvalidArgument("vo.pass_spacing_m: expected a positive number, got " +
                          num(pass_spacing_m));
  }
  if (!(std::isfinite(pass_spacing_deg) && pass_spacing_deg > 0.0)) {
    throw InvalidArgument("vo.pass_spacing_deg: expected a positive number, got " +
                          num(pass_spacing_deg));
  }
  if (!(std::isfinite(odometry_translation_noise) && odometry_translation_noise >= 0.0)) {
    throw InvalidArgument("vo.odometry_translation_noise: expected a number >= 0, got " +
                          num(odometry_translation_noise));
  }
  if (!(std::isfinite(odometry_rotation_noise) && odometry_rotation_noise >= 0.0)) {
    throw InvalidArgument("vo.odometry_rotation_noise: expected a number >= 0, got " +
                          num(odometry_rotation_noise));
  }
  if (!(std::isfinite(frame_interval_s) && frame_interval_s > 0.0)) {
    throw InvalidArgument("vo.frame_interval_s: expected a positive number, got " +
                          num(frame_interval_s));
  }
}

VoStereoSource::VoStereoSource(sim::StereoCamera& camera, int depth_width, int depth_height,
                               double max_range_m, const VoStereoParams& params)
    : depth_(camera, depth_width, depth_height, max_range_m, params.depth),
      params_(params),
      vo_((params.validate(), depth_.rig()), params.vo),
      odometry_rng_(params.odometry_seed) {}

sense::VoFrameResult VoStereoSource::track(const sim::GreyImage& left, const sim::GreyImage& right,
                                           const Eigen::Isometry3d& T_world_camera_true) {
  if (!started_) {
    // The estimate's world is the true world: the VO starts at the true start pose.
    vo_.set_initial_pose(T_world_camera_true);
    last_true_ = T_world_camera_true;  // no motion before the first frame
    started_ = true;
  }
  time_s_ += params_.frame_interval_s;
  std::optional<Eigen::Isometry3d> odometry;
  if (params_.odometry) {
    // The true motion since the last frame (odometry), with noise relative to the step.
    const Eigen::Isometry3d delta = last_true_.inverse() * T_world_camera_true;
    const Eigen::AngleAxisd turn(delta.linear());
    std::normal_distribution<double> unit(0.0, 1.0);
    Eigen::Vector3d dt, dr;
    for (int i = 0; i < 3; ++i) dt(i) = unit(odometry_rng_);
    for (int i = 0; i < 3; ++i) dr(i) = unit(odometry_rng_);
    dt *= params_.odometry_translation_noise * delta.translation().norm();
    dr *= params_.odometry_rotation_noise * std::abs(turn.angle());
    Eigen::Isometry3d noisy = delta;
    noisy.translation() += dt;
    if (dr.norm() > 0.0) {
      noisy.linear() =
          delta.linear() * Eigen::AngleAxisd(dr.norm(), dr.normalized()).toRotationMatrix();
    }
    odometry = noisy;
  }
  last_true_ = T_world_camera_true;
  sense::VoFrameResult r = vo_.track(as_mat(left), as_mat(right), time_s_, odometry);
  ++stats_.frames;
  if (!sense::is_tracked(r.status)) {
    ++stats_.failed_frames;
    ++stats_.failed_by_status.at(static_cast<std::size_t>(r.status));
    if (r.status == sense::VoStatus::kRestarted) ++stats_.restarts;
  }
  stats_.last_status = r.status;
  stats_.last_message = r.message;
  return r;
}

void VoStereoSource::pass_through(const Eigen::Isometry3d& T_world_camera) {
  depth_.camera().render_images(T_world_camera, left_, right_);
  track(left_, right_, T_world_camera);
}

explore::Scan VoStereoSource::capture(const Eigen::Isometry3d& T_world_camera) {
  depth_.camera().render_images(T_world_camera, left_, right_);
  const sense::VoFrameResult r = track(left_, right_, T_world_camera);
  explore::Scan scan;
  scan.pose_valid = sense::is_tracked(r.status);
  scan.T_world_camera = r.T_world_camera;
  if (scan.pose_valid) {
    scan.depth = depth_.measure(left_, right_);
  } else {
    ++stats_.failed_scans;
    scan.depth = DepthImage(depth_.intrinsics().width, depth_.intrinsics().height);
  }
  return scan;
}

}  // namespace harmex::sources
