#include "vo_local_map.hpp"

#include <algorithm>
#include <iterator>
#include <utility>

#include "bundle_adjustment.hpp"

namespace harmex::sense::detail {

namespace {

using Window = std::deque<Keyframe>;
using Landmarks = std::map<int, Landmark>;

// The window as a bundle-adjustment problem; index maps a landmark id to its point.
struct WindowProblem {
  BaProblem problem;
  std::map<int, int> index;
};

WindowProblem window_problem(const Window& window, const Landmarks& landmarks,
                             int fixed_keyframes) {
  WindowProblem out;
  BaProblem& problem = out.problem;
  const int n_fixed = std::min(fixed_keyframes, static_cast<int>(window.size()) - 1);
  for (std::size_t k = 0; k < window.size(); ++k) {
    problem.T_camera_world.push_back(window[k].T_world_camera.inverse());
    problem.pose_fixed.push_back(static_cast<int>(k) < n_fixed);
  }
  // Landmarks seen by one keyframe only cannot move any pose: leave them out.
  for (const auto& [id, lm] : landmarks) {
    if (lm.observations < 2) continue;
    out.index[id] = static_cast<int>(problem.points_world.size());
    problem.points_world.push_back(lm.p_world);
    problem.point_fixed.push_back(false);
  }
  for (std::size_t k = 0; k < window.size(); ++k) {
    for (const Observation& o : window[k].observations) {
      const auto it = out.index.find(o.landmark);
      if (it == out.index.end()) continue;
      problem.observations.push_back(
          {static_cast<int>(k), it->second, o.u_left, o.v, o.u_right, o.sigma_px});
    }
  }
  return out;
}

// Moves the keyframes and landmarks to the adjusted solution.
void apply_solution(const WindowProblem& solved, Window& window, Landmarks& landmarks) {
  for (std::size_t k = 0; k < window.size(); ++k) {
    const Eigen::Isometry3d T_new = solved.problem.T_camera_world[k].inverse();
    // A landmark seen by this keyframe alone is its stereo measurement: it moves with the
    // keyframe, or the next frame would track against a map that disagrees with it.
    const Eigen::Isometry3d moved = T_new * window[k].T_world_camera.inverse();
    for (const Observation& o : window[k].observations) {
      Landmark& lm = landmarks[o.landmark];
      if (lm.observations == 1) lm.p_world = moved * lm.p_world;
    }
    window[k].T_world_camera = T_new;
  }
  for (const auto& [id, i] : solved.index) {
    landmarks[id].p_world = solved.problem.points_world[static_cast<std::size_t>(i)];
  }
}

// Drops the observations the adjusted geometry does not explain (wrong matches, points
// behind a camera), and landmarks left with none.
void drop_unexplained(const StereoRig& rig, double outlier_px, Window& window,
                      Landmarks& landmarks) {
  for (Keyframe& kf : window) {
    const Eigen::Isometry3d T_cw = kf.T_world_camera.inverse();
    std::vector<Observation> kept;
    cv::Mat kept_descriptors(0, kDescriptorBytes, CV_8U);
    for (std::size_t i = 0; i < kf.observations.size(); ++i) {
      const Observation& o = kf.observations[i];
      Landmark& lm = landmarks[o.landmark];
      const BaObservation bo{0, 0, o.u_left, o.v, o.u_right, o.sigma_px};
      if (stereo_residual(rig, T_cw, lm.p_world, bo).norm() > outlier_px) {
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

}  // namespace

LocalMap::LocalMap(const StereoRig& rig, const VoParams& params) : rig_(rig), params_(params) {}

LandmarkDescriptors LocalMap::landmark_descriptors() const {
  LandmarkDescriptors out;
  out.descriptors = cv::Mat(0, kDescriptorBytes, CV_8U);
  std::vector<char> taken(static_cast<std::size_t>(next_landmark_), 0);
  for (auto kf_it = window_.rbegin(); kf_it != window_.rend(); ++kf_it) {
    for (std::size_t i = 0; i < kf_it->observations.size(); ++i) {
      const int id = kf_it->observations[i].landmark;
      if (taken[static_cast<std::size_t>(id)] || !landmarks_.contains(id)) continue;
      taken[static_cast<std::size_t>(id)] = 1;
      out.landmarks.push_back(id);
      out.descriptors.push_back(kf_it->descriptors.row(static_cast<int>(i)));
    }
  }
  return out;
}

void LocalMap::add_keyframe(const FrameFeatures& frame, const Eigen::Isometry3d& T_world_camera,
                            const std::vector<int>& landmark_of_feature) {
  Keyframe kf;
  kf.T_world_camera = T_world_camera;
  kf.descriptors = cv::Mat(0, kDescriptorBytes, CV_8U);
  for (std::size_t i = 0; i < frame.features.size(); ++i) {
    const StereoFeature& f = frame.features[i];
    int id = landmark_of_feature.empty() ? -1 : landmark_of_feature[i];
    if (id < 0) {
      id = next_landmark_++;
      landmarks_[id].p_world = T_world_camera * f.p_camera;
    }
    ++landmarks_[id].observations;
    kf.observations.push_back({id, f.left.x, f.left.y, f.u_right, f.sigma_px});
    kf.descriptors.push_back(frame.descriptors.row(static_cast<int>(i)));
  }
  window_.push_back(std::move(kf));
  while (static_cast<int>(window_.size()) > params_.window_keyframes) drop_oldest_keyframe();
}

void LocalMap::drop_oldest_keyframe() {
  for (const Observation& o : window_.front().observations) {
    auto it = landmarks_.find(o.landmark);
    if (it != landmarks_.end() && --it->second.observations <= 0) landmarks_.erase(it);
  }
  window_.pop_front();
}

void LocalMap::bundle_adjust_window() {
  if (window_.size() < 2) return;
  WindowProblem wp = window_problem(window_, landmarks_, params_.fixed_keyframes);
  if (wp.problem.observations.empty()) return;
  BaOptions options;
  options.huber_px = params_.huber_px;
  options.max_iterations = params_.ba_max_iterations;
  const BaSummary summary = bundle_adjust(rig_, options, wp.problem);
  if (!summary.usable) return;
  apply_solution(wp, window_, landmarks_);
  drop_unexplained(rig_, params_.outlier_px, window_, landmarks_);
}

void LocalMap::restart(const FrameFeatures& frame, const Eigen::Isometry3d& T_world_camera) {
  window_.clear();
  landmarks_.clear();
  add_keyframe(frame, T_world_camera, {});
}

void LocalMap::clear() {
  window_.clear();
  landmarks_.clear();
  next_landmark_ = 0;
}

}  // namespace harmex::sense::detail
