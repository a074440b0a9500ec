// Stereo visual odometry: the 6-DOF pose of the stereo camera from its own rectified
// images, so that the explorer needs no input but the camera (section V-2 of the paper,
// which uses the relative bundle-adjustment VO of Sibley et al.). Per frame:
//   1. ORB features (OpenCV) in the left and right images, matched along the rectified
//      rows (row tolerance, disparity range, Hamming threshold, ratio test), the right
//      position refined to sub-pixel by SAD along the row, and triangulated;
//   2. the left descriptors matched against the local map (the landmarks of every keyframe
//      in the window);
//   3. the pose from those 3D-2D correspondences with RANSAC (cv::solvePnPRansac with EPnP:
//      the iterative solver's planar start can put a wall-filled view behind the camera),
//      then a motion-only refinement of the stereo reprojection error, Huber loss (Ceres);
//   4. when the view has changed enough, the frame becomes a keyframe and a sliding window
//      of keyframes and their landmarks is bundle-adjusted (Ceres, left and right
//      reprojection errors, Huber loss, the oldest keyframe(s) fixed to remove the gauge).
// Every failure is a status, and the pose estimate then holds its last value (moved by the
// odometry, when the caller has some): the VO never returns a pose it does not believe.
// When tracking stays lost (the camera came too close to a wall, turned onto a blank one),
// the map is restarted at that prediction, so that tracking resumes once the view has
// features again; the prediction's error across the gap stays in every later pose. Deterministic: a
// seeded RANSAC and single-threaded Ceres give the same poses for the same images.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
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

  // --- Tracking against the local map ---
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

  // --- Plausibility: a larger step from the predicted pose (the last tracked one, moved
  // by the odometry given since) is kImplausibleJump (a camera cannot move that far in one
  // frame; a wrong pose can). Without odometry, after untracked frames the step is still
  // measured from the last tracked pose. ---
  double max_translation_m = 0.5;
  double max_rotation_deg = 30.0;
  /// The limits instead when the frame comes with odometry: the prediction then misses by
  /// the odometry's noise only (a few percent of the motion since the last tracked frame).
  double odometry_max_error_m = 0.1;
  double odometry_max_error_deg = 2.0;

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

  // --- Loss of tracking ---
  /// After this many untracked frames in a row, a frame with features that still does not
  /// fit the map restarts the map at the predicted pose (kRestarted). Blank frames (too
  /// few features) count towards it but cannot restart anything; a single bad frame does
  /// not throw away a good map.
  int restart_after_failures = 3;

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

enum class VoStatus {
  kOk,               ///< tracked; the pose is estimated from this frame
  kInitialized,      ///< first frame (after construction, reset or set_initial_pose): it
                     ///< defines the world and becomes the first keyframe
  kTooFewFeatures,   ///< fewer than min_features stereo features (blank, dark, blurred)
  kTooFewMatches,    ///< too few matches with the local map's landmarks
  kRansacFailed,     ///< no pose with min_inliers inliers (RANSAC or after refinement)
  kImplausibleJump,  ///< the pose moved more than max_translation_m / max_rotation_deg
                     ///< from the predicted pose
  kRestarted,        ///< tracking was lost restart_after_failures frames in a row: the map
                     ///< was restarted at the predicted pose with this frame's features.
                     ///< Not tracked (the pose is only the prediction); the next frames
                     ///< track against the new map.
};

const char* to_string(VoStatus status);
/// kOk and kInitialized: the frame's pose was estimated. Anything else: it was not.
inline bool is_tracked(VoStatus s) { return s == VoStatus::kOk || s == VoStatus::kInitialized; }

struct VoFrameResult {
  VoStatus status = VoStatus::kTooFewFeatures;
  /// The pose of the left rectified camera's optical frame (x right, y down, z forward).
  /// When status is not tracked, the prediction: the last estimate moved by the odometry
  /// given since (the last estimate, held, without odometry).
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  double timestamp_s = 0.0;
  int keypoints = 0;          ///< ORB features detected in the left image
  int features = 0;           ///< of those, matched left-right and triangulated
  int matches = 0;            ///< matches with the local map's landmarks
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

  /// Tracks one rectified pair (8-bit grey or BGR, same size every frame). `motion`, when
  /// given, is odometry: the camera's motion since the previous frame, T_previous_current
  /// (e.g. from wheel encoders). It moves the prediction, which only bridges frames that
  /// cannot be tracked (where the untracked pose is reported, where a restarted map starts,
  /// what the plausibility test measures against); a tracked pose comes from the images
  /// alone. Throws InvalidArgument for empty, mismatched or non-8-bit images, a timestamp
  /// that is not finite or not after the previous frame's, and a non-rigid motion; every
  /// other problem is a status.
  VoFrameResult track(const cv::Mat& left_rectified, const cv::Mat& right_rectified,
                      double timestamp_s,
                      const std::optional<Eigen::Isometry3d>& motion = std::nullopt);

  /// Forgets the map; the next frame is a first frame at T_world_camera (for the explorer,
  /// the true start pose). Throws InvalidArgument for a non-rigid pose.
  void set_initial_pose(const Eigen::Isometry3d& T_world_camera);
  /// Forgets the map; the next frame is a first frame at the identity.
  void reset();

  /// The current estimate (the last tracked pose, or the initial pose).
  const Eigen::Isometry3d& pose() const;
  /// The estimate moved by the odometry given since the last tracked frame.
  const Eigen::Isometry3d& predicted_pose() const;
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
