// Private: the local map of the visual odometry (section V-2, after the relative bundle
// adjustment of Sibley et al.): a sliding window of keyframes, the landmarks they observe
// and the window's bundle adjustment (Ceres, left and right reprojection errors, Huber
// loss, the oldest keyframe(s) fixed to remove the gauge).
#pragma once

#include <Eigen/Geometry>
#include <deque>
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "harmex/sense/stereo_rig.hpp"
#include "harmex/sense/visual_odometry.hpp"
#include "vo_stereo_features.hpp"

namespace harmex::sense::detail {

struct Observation {
  int landmark = 0;
  double u_left = 0.0, v = 0.0, u_right = 0.0, sigma_px = 1.0;
};

struct Keyframe {
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  std::vector<Observation> observations;
  cv::Mat descriptors;  // row k describes observations[k] as seen from this keyframe
};

struct Landmark {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  int observations = 0;  // by keyframes in the window
};

/// The landmarks a frame is matched against: row i of descriptors describes landmarks[i].
struct LandmarkDescriptors {
  std::vector<int> landmarks;  // landmark ids
  cv::Mat descriptors;
};

/// The keyframe window and its landmarks. Copyable, so that an adjustment can be undone.
class LocalMap {
 public:
  LocalMap(const StereoRig& rig, const VoParams& params);

  bool empty() const { return window_.empty(); }
  int num_keyframes() const { return static_cast<int>(window_.size()); }
  int num_landmarks() const { return static_cast<int>(landmarks_.size()); }
  /// The newest keyframe; the map must not be empty.
  const Keyframe& newest() const { return window_.back(); }
  const Landmark& landmark(int id) const { return landmarks_.at(id); }

  /// Every landmark of the window's keyframes, described as its newest keyframe saw it.
  /// The newest keyframe alone is not enough: one taken from a poor view (a wall close by)
  /// holds few landmarks, and the frames after it lose track although the keyframes before
  /// it still see the same scene.
  LandmarkDescriptors landmark_descriptors() const;

  /// Makes the frame the newest keyframe at T_world_camera: feature i observes landmark
  /// landmark_of_feature[i], or a new one (-1, or an empty list) at its stereo position.
  /// Then drops the oldest keyframes beyond the window.
  void add_keyframe(const FrameFeatures& frame, const Eigen::Isometry3d& T_world_camera,
                    const std::vector<int>& landmark_of_feature);
  /// Bundle-adjusts the window (nothing to do below two keyframes); drops the observations
  /// the result does not explain.
  void bundle_adjust_window();
  /// Starts again from the frame alone, a keyframe at T_world_camera. The landmark ids go
  /// on counting.
  void restart(const FrameFeatures& frame, const Eigen::Isometry3d& T_world_camera);
  /// Forgets every keyframe and landmark; the ids start again from 0.
  void clear();

 private:
  void drop_oldest_keyframe();

  StereoRig rig_;
  VoParams params_;
  std::deque<Keyframe> window_;
  std::map<int, Landmark> landmarks_;  // ordered: iteration order never depends on hashing
  int next_landmark_ = 0;
};

}  // namespace harmex::sense::detail
