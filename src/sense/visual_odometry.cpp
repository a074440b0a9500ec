#include "harmex/sense/visual_odometry.hpp"

#include <climits>
#include <cmath>
#include <limits>
#include <opencv2/features2d.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "harmex/core/camera.hpp"
#include "harmex/core/error.hpp"
#include "vo_local_map.hpp"
#include "vo_pose_solver.hpp"
#include "vo_stereo_features.hpp"

namespace harmex::sense {

namespace {

using detail::FrameFeatures;
using detail::LocalMap;

// A feature of the frame matched with a landmark of the local map.
struct MapMatch {
  int feature = 0;
  int landmark = 0;
};

// The ratio test of a landmark's best match in the frame against its next candidate that
// is another corner.
bool distinct(const std::vector<cv::DMatch>& candidates, const FrameFeatures& frame, double ratio) {
  const cv::DMatch& best = candidates[0];
  const cv::Point2f at = frame.features[static_cast<std::size_t>(best.trainIdx)].left;
  for (std::size_t c = 1; c < candidates.size(); ++c) {
    const cv::Point2f other = frame.features[static_cast<std::size_t>(candidates[c].trainIdx)].left;
    if (cv::norm(other - at) <= detail::kSameCornerPx) continue;  // the same corner, another level
    return best.distance < ratio * candidates[c].distance;
  }
  return true;
}

// Matches with the local map: every landmark of the window's keyframes against the frame's
// left descriptors; a feature claimed by several landmarks goes to the closest. In the
// order of the features.
std::vector<MapMatch> match_with_map(const LocalMap& map, const FrameFeatures& frame,
                                     const VoParams& p) {
  const detail::LandmarkDescriptors landmarks = map.landmark_descriptors();
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  matcher.knnMatch(landmarks.descriptors, frame.descriptors, knn, 3);
  std::vector<int> feature_match(frame.features.size(), -1);  // -> landmark id
  std::vector<int> feature_distance(frame.features.size(), INT_MAX);
  for (const auto& candidates : knn) {
    if (candidates.empty()) continue;
    const cv::DMatch& best = candidates[0];
    if (best.distance > p.max_track_hamming || !distinct(candidates, frame, p.track_ratio)) {
      continue;
    }
    const auto f = static_cast<std::size_t>(best.trainIdx);
    if (static_cast<int>(best.distance) < feature_distance[f]) {
      feature_distance[f] = static_cast<int>(best.distance);
      feature_match[f] = landmarks.landmarks[static_cast<std::size_t>(best.queryIdx)];
    }
  }
  std::vector<MapMatch> out;
  for (std::size_t f = 0; f < feature_match.size(); ++f) {
    if (feature_match[f] >= 0) out.push_back({static_cast<int>(f), feature_match[f]});
  }
  return out;
}

// The matches as the pose solver takes them: correspondence m is matches[m].
detail::Correspondences correspondences(const FrameFeatures& frame,
                                        const std::vector<MapMatch>& matches, const LocalMap& map) {
  detail::Correspondences out;
  for (std::size_t m = 0; m < matches.size(); ++m) {
    const detail::StereoFeature& f = frame.features[static_cast<std::size_t>(matches[m].feature)];
    out.points_world.push_back(map.landmark(matches[m].landmark).p_world);
    out.observations.push_back({0, static_cast<int>(m), f.left.x, f.left.y, f.u_right, f.sigma_px});
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------
void VoParams::validate() const {
  auto fail = [](const std::string& what) { throw InvalidArgument("vo params: " + what); };
  auto finite_pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (max_features < 10) fail("max_features must be >= 10");
  if (orb_levels < 1 || orb_levels > 16) fail("orb_levels must be in [1, 16]");
  if (!(orb_scale_factor > 1.0 && orb_scale_factor <= 2.0)) {
    fail("orb_scale_factor must be in (1, 2]");
  }
  if (fast_threshold < 1 || fast_threshold > 255) fail("fast_threshold must be in [1, 255]");
  if (!finite_pos(max_row_error_px)) fail("max_row_error_px must be positive");
  if (!(std::isfinite(min_disparity_px) && min_disparity_px > 0.0)) {
    fail("min_disparity_px must be positive");
  }
  if (!(std::isfinite(max_disparity_px) && max_disparity_px > min_disparity_px)) {
    fail("max_disparity_px must be finite and > min_disparity_px");
  }
  if (max_stereo_hamming < 0 || max_stereo_hamming > 256) {
    fail("max_stereo_hamming must be in [0, 256]");
  }
  if (max_track_hamming < 0 || max_track_hamming > 256) {
    fail("max_track_hamming must be in [0, 256]");
  }
  if (!(stereo_ratio > 0.0 && stereo_ratio <= 1.0)) fail("stereo_ratio must be in (0, 1]");
  if (!(track_ratio > 0.0 && track_ratio <= 1.0)) fail("track_ratio must be in (0, 1]");
  if (min_inliers < 6) fail("min_inliers must be >= 6 (a pose needs more than the minimum)");
  if (min_matches < min_inliers) fail("min_matches must be >= min_inliers");
  if (min_features < min_matches) fail("min_features must be >= min_matches");
  if (ransac_iterations < 1) fail("ransac_iterations must be >= 1");
  if (!finite_pos(ransac_reprojection_px)) fail("ransac_reprojection_px must be positive");
  if (!(ransac_confidence > 0.0 && ransac_confidence < 1.0)) {
    fail("ransac_confidence must be in (0, 1)");
  }
  if (!finite_pos(max_translation_m)) fail("max_translation_m must be positive");
  if (!(max_rotation_deg > 0.0 && max_rotation_deg <= 180.0)) {
    fail("max_rotation_deg must be in (0, 180]");
  }
  if (!finite_pos(keyframe_translation_m)) fail("keyframe_translation_m must be positive");
  if (!finite_pos(keyframe_rotation_deg)) fail("keyframe_rotation_deg must be positive");
  if (!(keyframe_inlier_ratio >= 0.0 && keyframe_inlier_ratio <= 1.0)) {
    fail("keyframe_inlier_ratio must be in [0, 1]");
  }
  if (window_keyframes < 2) fail("window_keyframes must be >= 2");
  if (fixed_keyframes < 1 || fixed_keyframes >= window_keyframes) {
    fail("fixed_keyframes must be in [1, window_keyframes - 1]");
  }
  if (!finite_pos(huber_px)) fail("huber_px must be positive");
  if (!finite_pos(outlier_px)) fail("outlier_px must be positive");
  if (ba_max_iterations < 1) fail("ba_max_iterations must be >= 1");
  if (motion_max_iterations < 1) fail("motion_max_iterations must be >= 1");
  if (restart_after_failures < 1) fail("restart_after_failures must be >= 1");
  if (!finite_pos(odometry_max_error_m)) fail("odometry_max_error_m must be positive");
  if (!(odometry_max_error_deg > 0.0 && odometry_max_error_deg <= 180.0)) {
    fail("odometry_max_error_deg must be in (0, 180]");
  }
}

const char* to_string(VoStatus status) {
  switch (status) {
    case VoStatus::kOk:
      return "ok";
    case VoStatus::kInitialized:
      return "initialized";
    case VoStatus::kTooFewFeatures:
      return "too few features";
    case VoStatus::kTooFewMatches:
      return "too few matches";
    case VoStatus::kRansacFailed:
      return "ransac failed";
    case VoStatus::kImplausibleJump:
      return "implausible jump";
    case VoStatus::kRestarted:
      return "restarted";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------
struct StereoVisualOdometry::State {
  State(const StereoRig& rig_in, const VoParams& params_in)
      : rig(rig_in),
        params(params_in),
        extractor(rig_in, params_in),
        map(rig_in, params_in),
        solver(rig_in, params_in) {}

  StereoRig rig;
  VoParams params;
  detail::StereoFeatureExtractor extractor;
  LocalMap map;
  detail::PoseSolver solver;
  cv::Size size;  // set by the first frame
  double last_timestamp_s = -std::numeric_limits<double>::infinity();
  bool have_timestamp = false;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // The last estimate moved by the odometry given since: the pose itself after a tracked
  // frame, and where the camera is believed to be while tracking is lost.
  Eigen::Isometry3d predicted = Eigen::Isometry3d::Identity();
  bool initialized = false;
  int failures = 0;

  void check_frame(const cv::Mat& left, const cv::Mat& right, double timestamp_s);
  void predict(const std::optional<Eigen::Isometry3d>& motion);
  VoFrameResult fail(VoFrameResult r, VoStatus status, const std::string& message);
  VoFrameResult lost(VoFrameResult r, const FrameFeatures& frame, VoStatus status,
                     const std::string& message);
  VoFrameResult initialize(VoFrameResult r, const FrameFeatures& frame);
  VoFrameResult tracked(VoFrameResult r, const FrameFeatures& frame,
                        const std::vector<MapMatch>& matches, const detail::PoseSolution& solution,
                        const detail::StepLimits& limits);
  bool needs_keyframe(const Eigen::Isometry3d& T_world_camera, int inliers) const;
  void add_keyframe(const FrameFeatures& frame, const std::vector<MapMatch>& matches,
                    const detail::PoseSolution& solution, const detail::StepLimits& limits);
  void forget(const Eigen::Isometry3d& pose_now);
};

// Throws for a pair that does not fit the frames before it; else records its size and time.
void StereoVisualOdometry::State::check_frame(const cv::Mat& left, const cv::Mat& right,
                                              double timestamp_s) {
  if (left.size() != right.size()) {
    throw InvalidArgument("vo: left and right images differ in size");
  }
  if (!size.empty() && left.size() != size) {
    throw InvalidArgument("vo: image size changed from " + std::to_string(size.width) + "x" +
                          std::to_string(size.height) + " to " + std::to_string(left.cols) + "x" +
                          std::to_string(left.rows));
  }
  if (!std::isfinite(timestamp_s)) throw InvalidArgument("vo: timestamp is not finite");
  if (have_timestamp && !(timestamp_s > last_timestamp_s)) {
    throw InvalidArgument("vo: timestamp " + std::to_string(timestamp_s) +
                          " s is not after the previous frame's " +
                          std::to_string(last_timestamp_s) + " s");
  }
  size = left.size();
  last_timestamp_s = timestamp_s;
  have_timestamp = true;
}

// The prediction: the last estimate, moved by the odometry given since (untouched when
// none is given: a camera without odometry predicts no motion).
void StereoVisualOdometry::State::predict(const std::optional<Eigen::Isometry3d>& motion) {
  if (!motion) return;
  validate_pose(*motion, "vo: odometry motion");
  predicted = predicted * *motion;
}

VoFrameResult StereoVisualOdometry::State::fail(VoFrameResult r, VoStatus status,
                                                const std::string& message) {
  ++failures;
  r.status = status;
  // Never a pose the tracker does not believe: the prediction (the held estimate when
  // there is no odometry), marked untracked.
  r.T_world_camera = predicted;
  r.failures_in_a_row = failures;
  r.message = message;
  return r;
}

// Tracking is lost (the frame has features, but they do not fit the map): after
// restart_after_failures untracked frames in a row the map is restarted at the prediction
// with this frame's features, so that the next frames can track again. The map the camera
// left behind may never come back into view (it drove up to a wall, turned onto a blank
// one): without a restart one loss would be for good. The restarted map's frame is only as
// good as the prediction: the error of the odometry across the gap (or, without odometry,
// the whole motion during it) stays in every later pose. The frame itself is not tracked.
VoFrameResult StereoVisualOdometry::State::lost(VoFrameResult r, const FrameFeatures& frame,
                                                VoStatus status, const std::string& message) {
  r = fail(std::move(r), status, message);
  if (failures < params.restart_after_failures) return r;
  map.restart(frame, predicted);
  pose = predicted;
  failures = 0;
  r.status = VoStatus::kRestarted;
  r.T_world_camera = predicted;
  r.keyframe = true;
  r.message = message + "; " + std::to_string(r.failures_in_a_row) +
              " untracked frames in a row: map restarted at the predicted pose";
  return r;
}

// The first frame defines the world (at the initial pose) and becomes the first keyframe.
VoFrameResult StereoVisualOdometry::State::initialize(VoFrameResult r, const FrameFeatures& frame) {
  map.add_keyframe(frame, pose, {});
  initialized = true;
  failures = 0;
  r.status = VoStatus::kInitialized;
  r.T_world_camera = pose;
  r.keyframe = true;
  r.message = "first keyframe, " + std::to_string(r.features) + " landmarks";
  return r;
}

VoFrameResult StereoVisualOdometry::State::tracked(VoFrameResult r, const FrameFeatures& frame,
                                                   const std::vector<MapMatch>& matches,
                                                   const detail::PoseSolution& solution,
                                                   const detail::StepLimits& limits) {
  failures = 0;
  pose = solution.T_world_camera;
  predicted = solution.T_world_camera;
  r.status = VoStatus::kOk;
  r.T_world_camera = solution.T_world_camera;
  if (needs_keyframe(solution.T_world_camera, solution.inliers)) {
    add_keyframe(frame, matches, solution, limits);
    r.T_world_camera = pose;
    r.keyframe = true;
  }
  r.message = std::to_string(solution.inliers) + " inliers of " + std::to_string(r.matches) +
              " matches" + (r.keyframe ? ", keyframe" : "");
  return r;
}

// A new keyframe when the view has changed enough: far from the newest keyframe, or too
// few of its landmarks still tracked.
bool StereoVisualOdometry::State::needs_keyframe(const Eigen::Isometry3d& T_world_camera,
                                                 int inliers) const {
  const detail::Keyframe& kf = map.newest();
  const detail::PoseStep from_kf = detail::pose_step(kf.T_world_camera, T_world_camera);
  const bool far =
      from_kf.m > params.keyframe_translation_m || from_kf.deg > params.keyframe_rotation_deg;
  const bool thin =
      inliers < params.keyframe_inlier_ratio * static_cast<double>(kf.observations.size());
  return far || thin;
}

// The frame becomes a keyframe (its inlier matches observe their landmarks, the other
// features new ones), and the window is bundle-adjusted.
void StereoVisualOdometry::State::add_keyframe(const FrameFeatures& frame,
                                               const std::vector<MapMatch>& matches,
                                               const detail::PoseSolution& solution,
                                               const detail::StepLimits& limits) {
  std::vector<int> landmark_of_feature(frame.features.size(), -1);
  for (std::size_t m = 0; m < matches.size(); ++m) {
    if (!solution.inlier[m]) continue;
    landmark_of_feature[static_cast<std::size_t>(matches[m].feature)] = matches[m].landmark;
  }
  map.add_keyframe(frame, solution.T_world_camera, landmark_of_feature);
  // A window whose landmarks barely constrain it (a fresh map after a restart, a view
  // whose features crowd into a corner) can let the adjustment carry the newest keyframe
  // away from the pose this frame's own matches gave: past half the plausibility limits
  // the adjustment is undone and the motion-only pose kept.
  const LocalMap before = map;
  map.bundle_adjust_window();
  const detail::PoseStep moved =
      detail::pose_step(solution.T_world_camera, map.newest().T_world_camera);
  if (moved.m > 0.5 * limits.m || moved.deg > 0.5 * limits.deg) map = before;
  pose = map.newest().T_world_camera;
  predicted = pose;
}

void StereoVisualOdometry::State::forget(const Eigen::Isometry3d& pose_now) {
  map.clear();
  initialized = false;
  failures = 0;
  have_timestamp = false;
  size = cv::Size();
  pose = pose_now;
  predicted = pose_now;
}

// ---------------------------------------------------------------------------------------
StereoVisualOdometry::StereoVisualOdometry(const StereoRig& rig, const VoParams& params) {
  rig.validate();
  params.validate();
  state_ = std::make_unique<State>(rig, params);
}

StereoVisualOdometry::~StereoVisualOdometry() = default;
StereoVisualOdometry::StereoVisualOdometry(StereoVisualOdometry&&) noexcept = default;
StereoVisualOdometry& StereoVisualOdometry::operator=(StereoVisualOdometry&&) noexcept = default;

void StereoVisualOdometry::set_initial_pose(const Eigen::Isometry3d& T_world_camera) {
  validate_pose(T_world_camera, "vo: initial pose");
  state_->forget(T_world_camera);
}

void StereoVisualOdometry::reset() { state_->forget(Eigen::Isometry3d::Identity()); }

const Eigen::Isometry3d& StereoVisualOdometry::pose() const { return state_->pose; }
const Eigen::Isometry3d& StereoVisualOdometry::predicted_pose() const { return state_->predicted; }
bool StereoVisualOdometry::initialized() const { return state_->initialized; }
int StereoVisualOdometry::num_keyframes() const { return state_->map.num_keyframes(); }
int StereoVisualOdometry::num_landmarks() const { return state_->map.num_landmarks(); }
const StereoRig& StereoVisualOdometry::rig() const { return state_->rig; }
const VoParams& StereoVisualOdometry::params() const { return state_->params; }

// The steps of section V-2 on one pair: stereo features, matches with the local map, the
// pose from those, and the keyframe and bundle adjustment when the view has changed.
VoFrameResult StereoVisualOdometry::track(const cv::Mat& left_rectified,
                                          const cv::Mat& right_rectified, double timestamp_s,
                                          const std::optional<Eigen::Isometry3d>& motion) {
  State& s = *state_;
  const VoParams& p = s.params;
  const cv::Mat left = detail::to_grey(left_rectified, "left");
  const cv::Mat right = detail::to_grey(right_rectified, "right");
  s.check_frame(left, right, timestamp_s);
  s.predict(motion);
  VoFrameResult r;
  r.timestamp_s = timestamp_s;

  const FrameFeatures frame = s.extractor.extract(left, right);
  r.keypoints = frame.keypoints;
  r.features = static_cast<int>(frame.features.size());
  if (r.features < p.min_features) {
    return s.fail(r, VoStatus::kTooFewFeatures,
                  std::to_string(r.features) + " stereo features (" + std::to_string(r.keypoints) +
                      " keypoints), need " + std::to_string(p.min_features));
  }
  if (!s.initialized) return s.initialize(r, frame);

  const std::vector<MapMatch> matches = match_with_map(s.map, frame, p);
  r.matches = static_cast<int>(matches.size());
  if (r.matches < p.min_matches) {
    return s.lost(r, frame, VoStatus::kTooFewMatches,
                  std::to_string(r.matches) + " matches with the local map, need " +
                      std::to_string(p.min_matches));
  }
  const detail::PoseSolution solution =
      s.solver.solve(correspondences(frame, matches, s.map), s.map.newest().T_world_camera,
                     s.predicted, motion.has_value());
  r.inliers = solution.inliers;
  if (solution.status != VoStatus::kOk) return s.lost(r, frame, solution.status, solution.message);
  return s.tracked(r, frame, matches, solution, s.solver.limits(motion.has_value()));
}

}  // namespace harmex::sense
