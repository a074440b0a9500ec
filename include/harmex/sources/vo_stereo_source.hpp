// Stereo with visual odometry as the exploration loop's DepthSource (paper section V-2,
// issue 9): the same rendered pairs and depth as StereoDepthSource, but the pose the depth
// is integrated at is sense::StereoVisualOdometry's estimate, tracked over frames rendered
// at the poses the camera passes between scans (every pass_spacing_m / pass_spacing_deg),
// initialised at the true start pose. When tracking fails (a blank view, too few matches,
// an implausible jump) the scan says pose_valid = false and the loop does not integrate it:
// never a silent wrong pose.
//
// Odometry: a real robot knows how far its wheels turned. The source hands the VO the
// motion between consecutive frames, the true pose's delta (T_previous^-1 T_current, the
// one thing of the truth that reaches the estimate) with seeded relative noise, as
// odometry. The VO uses it only to bridge frames it cannot track (the camera at a wall, a
// blank view): the untracked pose, and the pose a restarted map starts at, are the last
// estimate moved by the odometry since. Tracked poses come from the images; but what the
// odometry got wrong across a gap stays in every pose after it, so drift accumulates over
// gaps. Otherwise the true pose only renders the images.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "harmex/sense/visual_odometry.hpp"
#include "harmex/sources/stereo_depth_source.hpp"

namespace harmex::sources {

struct VoStereoParams {
  StereoDepthParams depth;
  /// The VO. Its defaults suit frames a few centimetres and degrees apart, which is what
  /// pass_spacing_m and pass_spacing_deg give it.
  sense::VoParams vo;
  /// Frames rendered along the motion between scans, at most this far apart (metres) ...
  double pass_spacing_m = 0.05;
  /// ... and this much turn apart (degrees).
  double pass_spacing_deg = 5.0;
  /// Time between frames handed to the VO (it needs increasing timestamps only).
  double frame_interval_s = 0.1;
  /// Hand the VO odometry (the true motion between frames, with the noise below); false:
  /// vision only, a lost track is restarted at the last estimate, held.
  bool odometry = true;
  /// Odometry noise, standard deviations relative to each step: of the translation per
  /// axis (a fraction of the step's length) and of the rotation per axis (a fraction of
  /// the step's angle). 2% is wheel odometry on a good floor.
  double odometry_translation_noise = 0.02;
  double odometry_rotation_noise = 0.02;
  std::uint64_t odometry_seed = 0x0d0e;

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

/// Counts of what the VO did, for the summary.
struct VoSourceStats {
  int frames = 0;         ///< pairs tracked (scans and pass-through frames)
  int failed_frames = 0;  ///< of those, not tracked
  int failed_scans = 0;   ///< scans returned with pose_valid = false
  /// Failed frames by sense::VoStatus (indexed by its value; kOk and kInitialized stay 0).
  std::array<int, 7> failed_by_status{};
  int restarts = 0;  ///< of the failed frames, those that restarted the map (kRestarted)
  sense::VoStatus last_status = sense::VoStatus::kInitialized;
  std::string last_message;
};

class VoStereoSource : public explore::DepthSource {
 public:
  /// As StereoDepthSource; the camera must outlive the source.
  VoStereoSource(sim::StereoCamera& camera, int depth_width, int depth_height, double max_range_m,
                 const VoStereoParams& params = {});

  PinholeIntrinsics intrinsics() const override { return depth_.intrinsics(); }
  double max_range_m() const override { return depth_.max_range_m(); }
  /// Renders at the true pose, tracks the frame, returns the depth at the VO's estimate
  /// (pose_valid = false if the frame was not tracked).
  explore::Scan capture(const Eigen::Isometry3d& T_world_camera) override;
  /// Renders at the true pose and tracks the frame (no depth).
  void pass_through(const Eigen::Isometry3d& T_world_camera) override;
  double pass_spacing_m() const override { return params_.pass_spacing_m; }
  double pass_spacing_deg() const override { return params_.pass_spacing_deg; }

  const VoSourceStats& stats() const { return stats_; }
  const sense::StereoVisualOdometry& odometry() const { return vo_; }

 private:
  /// Tracks one pair; the first frame starts the VO at the true pose.
  sense::VoFrameResult track(const sim::GreyImage& left, const sim::GreyImage& right,
                             const Eigen::Isometry3d& T_world_camera_true);

  StereoDepthSource depth_;
  VoStereoParams params_;
  sense::StereoVisualOdometry vo_;
  bool started_ = false;
  double time_s_ = 0.0;
  Eigen::Isometry3d last_true_ = Eigen::Isometry3d::Identity();
  std::mt19937_64 odometry_rng_;
  sim::GreyImage left_, right_;
  VoSourceStats stats_;
};

}  // namespace harmex::sources
