// Stereo visual odometry: the 6-DOF pose of the stereo camera from its own rectified
// images, so that the explorer needs no input but the camera (section V-2 of the paper,
// which uses the relative bundle-adjustment VO of Sibley et al.). Per frame:
//   1. ORB features (OpenCV) in the left and right images, matched along the rectified
//      rows (row tolerance, disparity range, Hamming threshold, ratio test), the right
//      position refined to sub-pixel by SAD along the row, and triangulated;
//   2. the left descriptors matched against the landmarks of the last keyframe;
//   3. the pose from those 3D-2D correspondences with RANSAC (cv::solvePnPRansac with EPnP:
//      the iterative solver's planar start can put a wall-filled view behind the camera),
//      then a motion-only refinement of the stereo reprojection error, Huber loss (Ceres);
//   4. when the view has changed enough, the frame becomes a keyframe and a sliding window
//      of keyframes and their landmarks is bundle-adjusted (Ceres, left and right
//      reprojection errors, Huber loss, the oldest keyframe(s) fixed to remove the gauge).
// Every failure is a status, and the pose estimate then holds its last value: the VO never
// returns a pose it does not believe. Deterministic: a seeded RANSAC and single-threaded
// Ceres give the same poses for the same images.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "harmex/sense/stereo_rig.hpp"

namespace harmex::sense {

/// Parameters of StereoVisualOdometry; defaults suit 640x480-class images at 20-30 Hz.
struct VoParams {
  // --- Features (cv::ORB) ---
  int max_features = 1000;        ///< ORB features per image
  int orb_levels = 4;             ///< pyramid levels (scale invariance vs. position accuracy)
  double orb_scale_factor = 1.2;  ///< pyramid scale step, > 1
  int fast_threshold = 12;        ///< FAST corner threshold, grey levels

  // --- Left-right matching on rectified rows ---
  double max_row_error_px = 1.5;  ///< |v_l - v_r| allowed, times the feature's scale
  double min_disparity_px = 1.0;  ///< smaller disparities (far points) are not used
  double max_disparity_px = 160.0;
  int max_stereo_hamming = 60;  ///< of 256 bits
  double stereo_ratio = 0.9;    ///< best / second-best Hamming distance along the row, (0, 1]

  // --- Tracking against the last keyframe ---
  int max_track_hamming = 64;
  double track_ratio = 0.85;  ///< best / second-best Hamming distance, (0, 1]
  int min_features = 40;      ///< stereo features a frame needs (else kTooFewFeatures)
  int min_matches = 20;       ///< landmark matches a frame needs (else kTooFewMatches)
  int min_inliers = 15;       ///< RANSAC and final inliers needed (else kRansacFailed)
  int ransac_iterations = 200;
  double ransac_reprojection_px = 2.0;
  double ransac_confidence = 0.999;
  /// cv::setRNGSeed(ransac_seed) before each RANSAC (this resets the calling thread's
  /// OpenCV RNG, so that the same images give the same poses).
  int ransac_seed = 0x2011;

  // --- Plausibility: a larger step from the last tracked pose is kImplausibleJump (a
  // camera cannot move that far in one frame; a wrong pose can). After untracked frames
  // the step is still measured from the last tracked pose. ---
  double max_translation_m = 0.5;
  double max_rotation_deg = 30.0;

  // --- Keyframes and the sliding window ---
  double keyframe_translation_m = 0.15;  ///< a new keyframe after this much motion ...
  double keyframe_rotation_deg = 5.0;    ///< ... or this much rotation from the last one,
  double keyframe_inlier_ratio = 0.5;    ///< ... or when fewer than this share of its
                                         ///< landmarks are still tracked
  int window_keyframes = 6;              ///< keyframes in the bundle adjustment, >= 2
  int fixed_keyframes = 1;               ///< the oldest ones held fixed (gauge), 1 .. window - 1

  // --- Bundle adjustment (Ceres) ---
  double huber_px = 2.0;    ///< Huber loss scale on the whitened reprojection error
  double outlier_px = 3.0;  ///< observations whose error exceeds this are dropped
  int ba_max_iterations = 15;
  int motion_max_iterations = 10;

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

enum class VoStatus {
  kOk,               ///< tracked; the pose is estimated from this frame
  kInitialized,      ///< first frame (after construction, reset or set_initial_pose): it
                     ///< defines the world and becomes the first keyframe
  kTooFewFeatures,   ///< fewer than min_features stereo features (blank, dark, blurred)
  kTooFewMatches,    ///< too few matches with the last keyframe's landmarks
  kRansacFailed,     ///< no pose with min_inliers inliers (RANSAC or after refinement)
  kImplausibleJump,  ///< the pose moved more than max_translation_m / max_rotation_deg
};

const char* to_string(VoStatus status);
/// kOk and kInitialized: the frame's pose was estimated. Anything else: it was not.
inline bool is_tracked(VoStatus s) { return s == VoStatus::kOk || s == VoStatus::kInitialized; }

struct VoFrameResult {
  VoStatus status = VoStatus::kTooFewFeatures;
  /// The pose of the left rectified camera's optical frame (x right, y down, z forward).
  /// When status is not tracked, the last estimate, held.
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  double timestamp_s = 0.0;
  int keypoints = 0;          ///< ORB features detected in the left image
  int features = 0;           ///< of those, matched left-right and triangulated
  int matches = 0;            ///< matches with the last keyframe's landmarks
  int inliers = 0;            ///< matches consistent with the final pose
  bool keyframe = false;      ///< this frame became a keyframe
  int failures_in_a_row = 0;  ///< untracked frames up to and including this one
  std::string message;
};

class StereoVisualOdometry {
 public:
  /// Throws InvalidArgument for an invalid rig or parameters.
  explicit StereoVisualOdometry(const StereoRig& rig, const VoParams& params = {});
  ~StereoVisualOdometry();
  StereoVisualOdometry(StereoVisualOdometry&&) noexcept;
  StereoVisualOdometry& operator=(StereoVisualOdometry&&) noexcept;
  StereoVisualOdometry(const StereoVisualOdometry&) = delete;
  StereoVisualOdometry& operator=(const StereoVisualOdometry&) = delete;

  /// Tracks one rectified pair (8-bit grey or BGR, same size every frame). Throws
  /// InvalidArgument for empty, mismatched or non-8-bit images and for a timestamp that is
  /// not finite or not after the previous frame's; every other problem is a status.
  VoFrameResult track(const cv::Mat& left_rectified, const cv::Mat& right_rectified,
                      double timestamp_s);

  /// Forgets the map; the next frame is a first frame at T_world_camera (for the explorer,
  /// the true start pose). Throws InvalidArgument for a non-rigid pose.
  void set_initial_pose(const Eigen::Isometry3d& T_world_camera);
  /// Forgets the map; the next frame is a first frame at the identity.
  void reset();

  /// The current estimate (the last tracked pose, or the initial pose).
  const Eigen::Isometry3d& pose() const;
  bool initialized() const;
  int num_keyframes() const;  ///< in the window now
  int num_landmarks() const;
  const StereoRig& rig() const;
  const VoParams& params() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace harmex::sense
