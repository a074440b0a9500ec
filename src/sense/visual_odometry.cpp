#include "harmex/sense/visual_odometry.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bundle_adjustment.hpp"
#include "harmex/core/camera.hpp"
#include "harmex/core/error.hpp"

namespace harmex::sense {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr int kDescriptorBytes = 32;  // ORB: 256 bits
// A second-best match closer than this to the best one is the same corner found at another
// pyramid level, not a rival: it must not fail the ratio test.
constexpr double kSameCornerPx = 3.0;
// Half size of the SAD window that refines the right image position (ORB-SLAM2's 11x11).
constexpr int kSadHalf = 5;

double rotation_deg(const Eigen::Matrix3d& r) { return Eigen::AngleAxisd(r).angle() * kRadToDeg; }

// A left feature matched in the right image and triangulated (left camera optical frame).
struct StereoFeature {
  cv::Point2f left;  // level-0 pixel coordinates
  double u_right = 0.0;
  double sigma_px = 1.0;  // position uncertainty: the pyramid scale of its level
  Eigen::Vector3d p_camera = Eigen::Vector3d::Zero();
};

struct FrameFeatures {
  int keypoints = 0;
  std::vector<StereoFeature> features;
  cv::Mat descriptors;  // row i describes features[i]
};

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

cv::Mat to_grey(const cv::Mat& image, const char* which) {
  if (image.empty()) throw InvalidArgument(std::string("vo: ") + which + " image is empty");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw InvalidArgument(std::string("vo: ") + which +
                          " image must be 8-bit grey or BGR, got type " +
                          std::to_string(image.type()));
  }
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

// Sub-pixel right position of a left feature: mean-removed SAD of a (2 kSadHalf + 1)^2
// window along the same rectified row, around the descriptor match, with a parabola
// through the minimum and its neighbours. NaN if the window leaves an image or the minimum
// sits at the edge of the search (no true minimum found).
double refine_right_u(const cv::Mat& left, const cv::Mat& right, double u_left, double v,
                      double u_right, int search_px) {
  const int ul = static_cast<int>(std::lround(u_left));
  const int row = static_cast<int>(std::lround(v));
  const int ur0 = static_cast<int>(std::lround(u_right));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (row - kSadHalf < 0 || row + kSadHalf >= left.rows || ul - kSadHalf < 0 ||
      ul + kSadHalf >= left.cols || ur0 - search_px - kSadHalf - 1 < 0 ||
      ur0 + search_px + kSadHalf + 1 >= right.cols) {
    return nan;
  }
  constexpr int kSide = 2 * kSadHalf + 1;
  double left_mean = 0.0;
  for (int dy = -kSadHalf; dy <= kSadHalf; ++dy) {
    const uchar* l = left.ptr<uchar>(row + dy);
    for (int dx = -kSadHalf; dx <= kSadHalf; ++dx) left_mean += l[ul + dx];
  }
  left_mean /= kSide * kSide;
  std::vector<double> sad(static_cast<std::size_t>(2 * search_px + 3));
  for (int s = -search_px - 1; s <= search_px + 1; ++s) {
    const int ur = ur0 + s;
    double right_mean = 0.0;
    for (int dy = -kSadHalf; dy <= kSadHalf; ++dy) {
      const uchar* r = right.ptr<uchar>(row + dy);
      for (int dx = -kSadHalf; dx <= kSadHalf; ++dx) right_mean += r[ur + dx];
    }
    right_mean /= kSide * kSide;
    double sum = 0.0;
    for (int dy = -kSadHalf; dy <= kSadHalf; ++dy) {
      const uchar* l = left.ptr<uchar>(row + dy);
      const uchar* r = right.ptr<uchar>(row + dy);
      for (int dx = -kSadHalf; dx <= kSadHalf; ++dx) {
        sum += std::abs((l[ul + dx] - left_mean) - (r[ur + dx] - right_mean));
      }
    }
    sad[static_cast<std::size_t>(s + search_px + 1)] = sum;
  }
  std::size_t best = 1;
  for (std::size_t i = 1; i + 1 < sad.size(); ++i) {
    if (sad[i] < sad[best]) best = i;
  }
  if (best == 1 || best + 2 == sad.size()) return nan;  // at the edge of the search
  const double a = sad[best - 1], b = sad[best], c = sad[best + 1];
  const double denom = a - 2.0 * b + c;
  const double delta = denom > 0.0 ? 0.5 * (a - c) / denom : 0.0;
  if (std::abs(delta) > 1.0) return nan;
  const double ur_centre = ur0 + (static_cast<int>(best) - search_px - 1) + delta;
  // The window was centred on the rounded left position; keep the disparity, not the
  // rounding.
  return u_left - (ul - ur_centre);
}

// Best and second-best (a different corner) Hamming distance among candidates.
struct BestTwo {
  int best = -1;
  int best_distance = INT_MAX;
  int second_distance = INT_MAX;
};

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
  StereoRig rig;
  VoParams params;
  cv::Ptr<cv::ORB> orb;
  cv::Size size;  // set by the first frame
  double last_timestamp_s = -std::numeric_limits<double>::infinity();
  bool have_timestamp = false;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // The last estimate moved by the odometry given since: the pose itself after a tracked
  // frame, and where the camera is believed to be while tracking is lost.
  Eigen::Isometry3d predicted = Eigen::Isometry3d::Identity();
  bool initialized = false;
  int failures = 0;
  std::deque<Keyframe> window;
  std::map<int, Landmark> landmarks;  // ordered: iteration order never depends on hashing
  int next_landmark = 0;

  FrameFeatures extract(const cv::Mat& left, const cv::Mat& right) const;
  void add_keyframe(const FrameFeatures& frame, const Eigen::Isometry3d& T_world_camera,
                    const std::vector<int>& landmark_of_feature);
  void drop_oldest_keyframe();
  void window_bundle_adjustment();
  void forget(const Eigen::Isometry3d& pose_now);
  void restart(const FrameFeatures& frame, const Eigen::Isometry3d& T_world_camera);
};

FrameFeatures StereoVisualOdometry::State::extract(const cv::Mat& left,
                                                   const cv::Mat& right) const {
  FrameFeatures out;
  std::vector<cv::KeyPoint> kl, kr;
  cv::Mat dl, dr;
  orb->detectAndCompute(left, cv::noArray(), kl, dl);
  orb->detectAndCompute(right, cv::noArray(), kr, dr);
  // ORB reports a level-L corner at x_L s^L; the pyramid (cv::resize, pixel centres
  // aligned) puts that pixel's centre at (x_L + 1/2) s^L - 1/2. Without the correction every
  // coarse-level feature sits up to a third of a pixel up and left of its corner, and
  // which level finds a corner changes with distance: a bias that looks like motion.
  for (auto* kps : {&kl, &kr}) {
    for (cv::KeyPoint& k : *kps) {
      const float half =
          0.5f * (static_cast<float>(std::pow(params.orb_scale_factor, k.octave)) - 1.0f);
      k.pt.x += half;
      k.pt.y += half;
    }
  }
  out.keypoints = static_cast<int>(kl.size());
  out.descriptors = cv::Mat(0, kDescriptorBytes, CV_8U);
  if (kl.empty() || kr.empty()) return out;

  const VoParams& p = params;
  auto scale = [&](const cv::KeyPoint& k) { return std::pow(p.orb_scale_factor, k.octave); };
  // Right features by row: each listed on every row its tolerance band covers.
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(right.rows));
  for (int j = 0; j < static_cast<int>(kr.size()); ++j) {
    const double r = p.max_row_error_px * scale(kr[static_cast<std::size_t>(j)]);
    const double v = kr[static_cast<std::size_t>(j)].pt.y;
    const int lo = std::max(0, static_cast<int>(std::floor(v - r)));
    const int hi = std::min(right.rows - 1, static_cast<int>(std::ceil(v + r)));
    for (int y = lo; y <= hi; ++y) rows[static_cast<std::size_t>(y)].push_back(j);
  }

  // Left-right matches: best along the row band, ratio test against another corner.
  std::vector<BestTwo> match(kl.size());
  for (std::size_t i = 0; i < kl.size(); ++i) {
    const cv::KeyPoint& a = kl[i];
    const int y = std::clamp(static_cast<int>(std::lround(a.pt.y)), 0, right.rows - 1);
    const double sa = scale(a);
    BestTwo& m = match[i];
    const std::vector<int>& cand = rows[static_cast<std::size_t>(y)];
    auto admissible = [&](const cv::KeyPoint& b) {
      if (std::abs(a.octave - b.octave) > 1) return false;
      const double tol = p.max_row_error_px * std::max(sa, scale(b));
      if (std::abs(a.pt.y - b.pt.y) > tol) return false;
      const double d = a.pt.x - b.pt.x;
      // A little slack: the sub-pixel refinement below sets the final disparity.
      return d >= p.min_disparity_px - 2.0 * sa && d <= p.max_disparity_px + 2.0 * sa;
    };
    for (int j : cand) {
      const cv::KeyPoint& b = kr[static_cast<std::size_t>(j)];
      if (!admissible(b)) continue;
      const int dist = cv::hal::normHamming(dl.ptr<uchar>(static_cast<int>(i)), dr.ptr<uchar>(j),
                                            kDescriptorBytes);
      if (dist < m.best_distance) {
        m.best_distance = dist;
        m.best = j;
      }
    }
    if (m.best < 0) continue;
    const cv::KeyPoint& best = kr[static_cast<std::size_t>(m.best)];
    for (int j : cand) {
      const cv::KeyPoint& b = kr[static_cast<std::size_t>(j)];
      if (j == m.best || !admissible(b) || std::abs(b.pt.x - best.pt.x) <= kSameCornerPx) {
        continue;
      }
      const int dist = cv::hal::normHamming(dl.ptr<uchar>(static_cast<int>(i)), dr.ptr<uchar>(j),
                                            kDescriptorBytes);
      m.second_distance = std::min(m.second_distance, dist);
    }
  }
  // One left feature per right feature: the closest descriptor wins.
  std::vector<int> owner(kr.size(), -1);
  for (std::size_t i = 0; i < kl.size(); ++i) {
    const BestTwo& m = match[i];
    if (m.best < 0 || m.best_distance > p.max_stereo_hamming) continue;
    if (m.second_distance != INT_MAX && m.best_distance >= p.stereo_ratio * m.second_distance) {
      continue;
    }
    int& o = owner[static_cast<std::size_t>(m.best)];
    if (o < 0 || match[static_cast<std::size_t>(o)].best_distance > m.best_distance) {
      o = static_cast<int>(i);
    }
  }
  for (std::size_t i = 0; i < kl.size(); ++i) {
    const BestTwo& m = match[i];
    if (m.best < 0 || owner[static_cast<std::size_t>(m.best)] != static_cast<int>(i)) continue;
    const cv::KeyPoint& a = kl[i];
    const cv::KeyPoint& b = kr[static_cast<std::size_t>(m.best)];
    const double s = scale(a);
    const int search = std::max(2, static_cast<int>(std::ceil(2.0 * s)));
    const double ur = refine_right_u(left, right, a.pt.x, a.pt.y, b.pt.x, search);
    if (!std::isfinite(ur)) continue;
    const double d = a.pt.x - ur;
    if (d < p.min_disparity_px || d > p.max_disparity_px) continue;
    StereoFeature f;
    f.left = a.pt;
    f.u_right = ur;
    f.sigma_px = s;
    const double z = rig.fx * rig.baseline_m / d;
    f.p_camera = Eigen::Vector3d((a.pt.x - rig.cx) * z / rig.fx, (a.pt.y - rig.cy) * z / rig.fy, z);
    out.features.push_back(f);
    out.descriptors.push_back(dl.row(static_cast<int>(i)));
  }
  return out;
}

void StereoVisualOdometry::State::add_keyframe(const FrameFeatures& frame,
                                               const Eigen::Isometry3d& T_world_camera,
                                               const std::vector<int>& landmark_of_feature) {
  Keyframe kf;
  kf.T_world_camera = T_world_camera;
  kf.descriptors = cv::Mat(0, kDescriptorBytes, CV_8U);
  for (std::size_t i = 0; i < frame.features.size(); ++i) {
    const StereoFeature& f = frame.features[i];
    int id = landmark_of_feature.empty() ? -1 : landmark_of_feature[i];
    if (id < 0) {
      id = next_landmark++;
      landmarks[id].p_world = T_world_camera * f.p_camera;
    }
    ++landmarks[id].observations;
    kf.observations.push_back({id, f.left.x, f.left.y, f.u_right, f.sigma_px});
    kf.descriptors.push_back(frame.descriptors.row(static_cast<int>(i)));
  }
  window.push_back(std::move(kf));
  while (static_cast<int>(window.size()) > params.window_keyframes) drop_oldest_keyframe();
}

void StereoVisualOdometry::State::drop_oldest_keyframe() {
  for (const Observation& o : window.front().observations) {
    auto it = landmarks.find(o.landmark);
    if (it != landmarks.end() && --it->second.observations <= 0) landmarks.erase(it);
  }
  window.pop_front();
}

void StereoVisualOdometry::State::window_bundle_adjustment() {
  if (window.size() < 2) return;
  detail::BaProblem problem;
  const int n_fixed = std::min(params.fixed_keyframes, static_cast<int>(window.size()) - 1);
  for (std::size_t k = 0; k < window.size(); ++k) {
    problem.T_camera_world.push_back(window[k].T_world_camera.inverse());
    problem.pose_fixed.push_back(static_cast<int>(k) < n_fixed);
  }
  // Landmarks seen by one keyframe only cannot move any pose: leave them out.
  std::map<int, int> index;  // landmark id -> problem point
  for (const auto& [id, lm] : landmarks) {
    if (lm.observations < 2) continue;
    index[id] = static_cast<int>(problem.points_world.size());
    problem.points_world.push_back(lm.p_world);
    problem.point_fixed.push_back(false);
  }
  for (std::size_t k = 0; k < window.size(); ++k) {
    for (const Observation& o : window[k].observations) {
      const auto it = index.find(o.landmark);
      if (it == index.end()) continue;
      problem.observations.push_back(
          {static_cast<int>(k), it->second, o.u_left, o.v, o.u_right, o.sigma_px});
    }
  }
  if (problem.observations.empty()) return;
  detail::BaOptions options;
  options.huber_px = params.huber_px;
  options.max_iterations = params.ba_max_iterations;
  const detail::BaSummary summary = detail::bundle_adjust(rig, options, problem);
  if (!summary.usable) return;
  for (std::size_t k = 0; k < window.size(); ++k) {
    const Eigen::Isometry3d T_new = problem.T_camera_world[k].inverse();
    // A landmark seen by this keyframe alone is its stereo measurement: it moves with the
    // keyframe, or the next frame would track against a map that disagrees with it.
    const Eigen::Isometry3d moved = T_new * window[k].T_world_camera.inverse();
    for (const Observation& o : window[k].observations) {
      Landmark& lm = landmarks[o.landmark];
      if (lm.observations == 1) lm.p_world = moved * lm.p_world;
    }
    window[k].T_world_camera = T_new;
  }
  for (const auto& [id, i] : index) {
    landmarks[id].p_world = problem.points_world[static_cast<std::size_t>(i)];
  }
  // Drop the observations the adjusted geometry does not explain (wrong matches, points
  // behind a camera), and landmarks left with none.
  for (Keyframe& kf : window) {
    const Eigen::Isometry3d T_cw = kf.T_world_camera.inverse();
    std::vector<Observation> kept;
    cv::Mat kept_descriptors(0, kDescriptorBytes, CV_8U);
    for (std::size_t i = 0; i < kf.observations.size(); ++i) {
      const Observation& o = kf.observations[i];
      Landmark& lm = landmarks[o.landmark];
      const detail::BaObservation bo{0, 0, o.u_left, o.v, o.u_right, o.sigma_px};
      if (detail::stereo_residual(rig, T_cw, lm.p_world, bo).norm() > params.outlier_px) {
        --lm.observations;
        continue;
      }
      kept.push_back(o);
      kept_descriptors.push_back(kf.descriptors.row(static_cast<int>(i)));
    }
    kf.observations = std::move(kept);
    kf.descriptors = kept_descriptors;
  }
  for (auto it = landmarks.begin(); it != landmarks.end();) {
    it = it->second.observations <= 0 ? landmarks.erase(it) : std::next(it);
  }
}

void StereoVisualOdometry::State::forget(const Eigen::Isometry3d& pose_now) {
  window.clear();
  landmarks.clear();
  next_landmark = 0;
  initialized = false;
  failures = 0;
  have_timestamp = false;
  size = cv::Size();
  pose = pose_now;
  predicted = pose_now;
}

void StereoVisualOdometry::State::restart(const FrameFeatures& frame,
                                          const Eigen::Isometry3d& T_world_camera) {
  window.clear();
  landmarks.clear();
  add_keyframe(frame, T_world_camera, {});
  pose = T_world_camera;
  predicted = T_world_camera;
  failures = 0;
}

// ---------------------------------------------------------------------------------------
StereoVisualOdometry::StereoVisualOdometry(const StereoRig& rig, const VoParams& params)
    : state_(std::make_unique<State>()) {
  rig.validate();
  params.validate();
  state_->rig = rig;
  state_->params = params;
  state_->orb = cv::ORB::create(params.max_features, static_cast<float>(params.orb_scale_factor),
                                params.orb_levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                                params.fast_threshold);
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
int StereoVisualOdometry::num_keyframes() const { return static_cast<int>(state_->window.size()); }
int StereoVisualOdometry::num_landmarks() const {
  return static_cast<int>(state_->landmarks.size());
}
const StereoRig& StereoVisualOdometry::rig() const { return state_->rig; }
const VoParams& StereoVisualOdometry::params() const { return state_->params; }

VoFrameResult StereoVisualOdometry::track(const cv::Mat& left_rectified,
                                          const cv::Mat& right_rectified, double timestamp_s,
                                          const std::optional<Eigen::Isometry3d>& motion) {
  State& s = *state_;
  const VoParams& p = s.params;
  const cv::Mat left = to_grey(left_rectified, "left");
  const cv::Mat right = to_grey(right_rectified, "right");
  if (left.size() != right.size()) {
    throw InvalidArgument("vo: left and right images differ in size");
  }
  if (!s.size.empty() && left.size() != s.size) {
    throw InvalidArgument("vo: image size changed from " + std::to_string(s.size.width) + "x" +
                          std::to_string(s.size.height) + " to " + std::to_string(left.cols) + "x" +
                          std::to_string(left.rows));
  }
  if (!std::isfinite(timestamp_s)) throw InvalidArgument("vo: timestamp is not finite");
  if (s.have_timestamp && !(timestamp_s > s.last_timestamp_s)) {
    throw InvalidArgument("vo: timestamp " + std::to_string(timestamp_s) +
                          " s is not after the previous frame's " +
                          std::to_string(s.last_timestamp_s) + " s");
  }
  s.size = left.size();
  s.last_timestamp_s = timestamp_s;
  s.have_timestamp = true;

  // The prediction: the last estimate, moved by the odometry given since (untouched when
  // none is given: a camera without odometry predicts no motion).
  if (motion) {
    validate_pose(*motion, "vo: odometry motion");
    s.predicted = s.predicted * *motion;
  }

  VoFrameResult r;
  r.timestamp_s = timestamp_s;
  auto fail = [&](VoStatus status, const std::string& message) {
    ++s.failures;
    r.status = status;
    // Never a pose the tracker does not believe: the prediction (the held estimate when
    // there is no odometry), marked untracked.
    r.T_world_camera = s.predicted;
    r.failures_in_a_row = s.failures;
    r.message = message;
    return r;
  };

  const FrameFeatures frame = s.extract(left, right);
  r.keypoints = frame.keypoints;
  r.features = static_cast<int>(frame.features.size());
  if (r.features < p.min_features) {
    return fail(VoStatus::kTooFewFeatures, std::to_string(r.features) + " stereo features (" +
                                               std::to_string(r.keypoints) + " keypoints), need " +
                                               std::to_string(p.min_features));
  }

  if (!s.initialized) {
    s.add_keyframe(frame, s.pose, {});
    s.initialized = true;
    s.failures = 0;
    r.status = VoStatus::kInitialized;
    r.T_world_camera = s.pose;
    r.keyframe = true;
    r.message = "first keyframe, " + std::to_string(r.features) + " landmarks";
    return r;
  }

  // Tracking is lost (the frame has features, but they do not fit the map): after
  // restart_after_failures untracked frames in a row the map is restarted at the prediction
  // with this frame's features, so that the next frames can track again. The map the camera
  // left behind may never come back into view (it drove up to a wall, turned onto a blank
  // one): without a restart one loss would be for good. The restarted map's frame is only as
  // good as the prediction: the error of the odometry across the gap (or, without odometry,
  // the whole motion during it) stays in every later pose. The frame itself is not tracked.
  auto lost = [&](VoStatus status, const std::string& message) {
    fail(status, message);
    if (s.failures < p.restart_after_failures) return r;
    s.restart(frame, s.predicted);
    r.status = VoStatus::kRestarted;
    r.T_world_camera = s.predicted;
    r.keyframe = true;
    r.message = message + "; " + std::to_string(r.failures_in_a_row) +
                " untracked frames in a row: map restarted at the predicted pose";
    return r;
  };

  // --- Matches with the local map: every landmark of the window's keyframes ------------
  // (described as its newest keyframe saw it). The last keyframe alone is not enough: one
  // taken from a poor view (a wall close by) holds few landmarks, and the frames after it
  // lose track although the keyframes before it still see the same scene.
  std::vector<int> map_landmark;  // row -> landmark id
  cv::Mat map_descriptors(0, kDescriptorBytes, CV_8U);
  {
    std::vector<char> taken;
    const int n_ids = s.next_landmark;
    taken.assign(static_cast<std::size_t>(n_ids), 0);
    for (auto kf_it = s.window.rbegin(); kf_it != s.window.rend(); ++kf_it) {
      for (std::size_t i = 0; i < kf_it->observations.size(); ++i) {
        const int id = kf_it->observations[i].landmark;
        if (taken[static_cast<std::size_t>(id)] || !s.landmarks.contains(id)) continue;
        taken[static_cast<std::size_t>(id)] = 1;
        map_landmark.push_back(id);
        map_descriptors.push_back(kf_it->descriptors.row(static_cast<int>(i)));
      }
    }
  }
  const Keyframe& kf = s.window.back();
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  matcher.knnMatch(map_descriptors, frame.descriptors, knn, 3);
  std::vector<int> feature_match(frame.features.size(), -1);  // -> landmark id
  std::vector<int> feature_distance(frame.features.size(), INT_MAX);
  for (const auto& candidates : knn) {
    if (candidates.empty()) continue;
    const cv::DMatch& best = candidates[0];
    if (best.distance > p.max_track_hamming) continue;
    const cv::Point2f at = frame.features[static_cast<std::size_t>(best.trainIdx)].left;
    bool distinct = true;
    for (std::size_t c = 1; c < candidates.size(); ++c) {
      const cv::Point2f other =
          frame.features[static_cast<std::size_t>(candidates[c].trainIdx)].left;
      if (cv::norm(other - at) <= kSameCornerPx) continue;  // the same corner, another level
      distinct = best.distance < p.track_ratio * candidates[c].distance;
      break;
    }
    if (!distinct) continue;
    const auto f = static_cast<std::size_t>(best.trainIdx);
    if (static_cast<int>(best.distance) < feature_distance[f]) {
      feature_distance[f] = static_cast<int>(best.distance);
      feature_match[f] = map_landmark[static_cast<std::size_t>(best.queryIdx)];
    }
  }
  std::vector<int> matched_features;
  for (std::size_t f = 0; f < feature_match.size(); ++f) {
    if (feature_match[f] >= 0) matched_features.push_back(static_cast<int>(f));
  }
  r.matches = static_cast<int>(matched_features.size());
  if (r.matches < p.min_matches) {
    return lost(VoStatus::kTooFewMatches, std::to_string(r.matches) +
                                              " matches with the local map, need " +
                                              std::to_string(p.min_matches));
  }

  // --- Pose from 3D-2D correspondences, RANSAC (in the keyframe's frame) ----------------
  const Eigen::Isometry3d T_kf_world = kf.T_world_camera.inverse();
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (int f : matched_features) {
    const Eigen::Vector3d pk =
        T_kf_world * s.landmarks.at(feature_match[static_cast<std::size_t>(f)]).p_world;
    object.emplace_back(pk.x(), pk.y(), pk.z());
    const cv::Point2f& uv = frame.features[static_cast<std::size_t>(f)].left;
    image.emplace_back(uv.x, uv.y);
  }
  const cv::Mat k =
      (cv::Mat_<double>(3, 3) << s.rig.fx, 0.0, s.rig.cx, 0.0, s.rig.fy, s.rig.cy, 0.0, 0.0, 1.0);
  cv::Mat rvec, tvec;
  std::vector<int> ransac_inliers;
  cv::setRNGSeed(p.ransac_seed);
  bool ok = false;
  try {
    ok = cv::solvePnPRansac(object, image, k, cv::noArray(), rvec, tvec, false, p.ransac_iterations,
                            static_cast<float>(p.ransac_reprojection_px), p.ransac_confidence,
                            ransac_inliers, cv::SOLVEPNP_EPNP);
  } catch (const cv::Exception& e) {
    return lost(VoStatus::kRansacFailed, std::string("solvePnPRansac: ") + e.err);
  }
  if (!ok || static_cast<int>(ransac_inliers.size()) < p.min_inliers) {
    r.inliers = static_cast<int>(ransac_inliers.size());
    return lost(VoStatus::kRansacFailed, "RANSAC found " + std::to_string(ransac_inliers.size()) +
                                             " inliers of " + std::to_string(r.matches) +
                                             ", need " + std::to_string(p.min_inliers));
  }
  Eigen::Isometry3d T_cw = from_cv(rvec, tvec) * T_kf_world;
  if (!T_cw.matrix().allFinite()) {
    return lost(VoStatus::kRansacFailed, "RANSAC returned a non-finite pose");
  }

  // --- Motion-only refinement of the stereo reprojection error (Huber), twice: ----------
  // first over the RANSAC inliers, then over every match the refined pose explains.
  std::vector<char> inlier(matched_features.size(), 0);
  for (int i : ransac_inliers) inlier[static_cast<std::size_t>(i)] = 1;
  detail::BaOptions motion_options;
  motion_options.huber_px = p.huber_px;
  motion_options.max_iterations = p.motion_max_iterations;
  auto observation_of = [&](std::size_t m) {
    const StereoFeature& f = frame.features[static_cast<std::size_t>(matched_features[m])];
    return detail::BaObservation{0, static_cast<int>(m), f.left.x, f.left.y, f.u_right, f.sigma_px};
  };
  std::vector<Eigen::Vector3d> points_world(matched_features.size());
  for (std::size_t m = 0; m < matched_features.size(); ++m) {
    points_world[m] =
        s.landmarks.at(feature_match[static_cast<std::size_t>(matched_features[m])]).p_world;
  }
  int n_inliers = 0;
  for (int round = 0; round < 2; ++round) {
    detail::BaProblem problem;
    problem.T_camera_world = {T_cw};
    problem.pose_fixed = {false};
    problem.points_world = points_world;
    problem.point_fixed.assign(points_world.size(), true);
    for (std::size_t m = 0; m < matched_features.size(); ++m) {
      if (inlier[m]) problem.observations.push_back(observation_of(m));
    }
    const detail::BaSummary summary = detail::bundle_adjust(s.rig, motion_options, problem);
    if (!summary.usable) {
      return lost(VoStatus::kRansacFailed, "motion refinement failed: " + summary.message);
    }
    T_cw = problem.T_camera_world[0];
    n_inliers = 0;
    for (std::size_t m = 0; m < matched_features.size(); ++m) {
      inlier[m] = detail::stereo_residual(s.rig, T_cw, points_world[m], observation_of(m)).norm() <=
                  p.outlier_px;
      n_inliers += inlier[m];
    }
    if (n_inliers < p.min_inliers) break;
  }
  r.inliers = n_inliers;
  if (n_inliers < p.min_inliers) {
    return lost(VoStatus::kRansacFailed, std::to_string(n_inliers) +
                                             " inliers after refinement, need " +
                                             std::to_string(p.min_inliers));
  }
  const Eigen::Isometry3d T_wc = T_cw.inverse();

  // --- Plausibility against the prediction ---------------------------------------------
  const Eigen::Isometry3d step = s.predicted.inverse() * T_wc;
  const double step_m = step.translation().norm();
  const double step_deg = rotation_deg(step.linear());
  // With odometry the prediction is close (its noise over the frames since the last
  // tracked one): a pose that disagrees with it by more than the odometry limits is a
  // wrong one (a view whose features crowd into a corner, a fresh map's first frames).
  const double limit_m = motion ? p.odometry_max_error_m : p.max_translation_m;
  const double limit_deg = motion ? p.odometry_max_error_deg : p.max_rotation_deg;
  if (step_m > limit_m || step_deg > limit_deg) {
    return lost(VoStatus::kImplausibleJump,
                "moved " + std::to_string(step_m) + " m and " + std::to_string(step_deg) +
                    " deg from the predicted pose (limits " + std::to_string(limit_m) + " m, " +
                    std::to_string(limit_deg) + " deg)");
  }

  s.failures = 0;
  s.pose = T_wc;
  s.predicted = T_wc;
  r.status = VoStatus::kOk;
  r.T_world_camera = T_wc;

  // --- A new keyframe, and the window's bundle adjustment --------------------------------
  const Eigen::Isometry3d from_kf = kf.T_world_camera.inverse() * T_wc;
  const bool far = from_kf.translation().norm() > p.keyframe_translation_m ||
                   rotation_deg(from_kf.linear()) > p.keyframe_rotation_deg;
  const bool thin =
      n_inliers < p.keyframe_inlier_ratio * static_cast<double>(kf.observations.size());
  if (far || thin) {
    std::vector<int> landmark_of_feature(frame.features.size(), -1);
    for (std::size_t m = 0; m < matched_features.size(); ++m) {
      if (!inlier[m]) continue;
      const auto f = static_cast<std::size_t>(matched_features[m]);
      landmark_of_feature[f] = feature_match[f];
    }
    // kf refers into the window, which add_keyframe may shrink: nothing below reads it.
    s.add_keyframe(frame, T_wc, landmark_of_feature);
    // A window whose landmarks barely constrain it (a fresh map after a restart, a view
    // whose features crowd into a corner) can let the adjustment carry the newest keyframe
    // away from the pose this frame's own matches gave: past half the plausibility limits
    // the adjustment is undone and the motion-only pose kept.
    const std::deque<Keyframe> window_before = s.window;
    const std::map<int, Landmark> landmarks_before = s.landmarks;
    s.window_bundle_adjustment();
    const Eigen::Isometry3d moved = T_wc.inverse() * s.window.back().T_world_camera;
    if (moved.translation().norm() > 0.5 * limit_m ||
        rotation_deg(moved.linear()) > 0.5 * limit_deg) {
      s.window = window_before;
      s.landmarks = landmarks_before;
    }
    s.pose = s.window.back().T_world_camera;
    s.predicted = s.pose;
    r.T_world_camera = s.pose;
    r.keyframe = true;
  }
  r.message = std::to_string(n_inliers) + " inliers of " + std::to_string(r.matches) + " matches" +
              (r.keyframe ? ", keyframe" : "");
  return r;
}

}  // namespace harmex::sense
