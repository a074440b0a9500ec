#include "harmex/sense/trajectory.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <istream>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::sense {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

void check_increasing(const Trajectory& t, const char* what) {
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i].timestamp_s > t[i - 1].timestamp_s)) {
      throw InvalidArgument(std::string(what) + " trajectory: timestamps must strictly increase (" +
                            std::to_string(t[i - 1].timestamp_s) + " then " +
                            std::to_string(t[i].timestamp_s) + " at index " + std::to_string(i) +
                            ")");
    }
  }
}

double rotation_angle_rad(const Eigen::Matrix3d& r) { return Eigen::AngleAxisd(r).angle(); }

}  // namespace

void write_tum(std::ostream& out, const Trajectory& trajectory) {
  const auto flags = out.flags();
  const auto precision = out.precision();
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  for (const StampedPose& p : trajectory) {
    Eigen::Quaterniond q(p.T_world_camera.linear());
    q.normalize();
    // q and -q are the same rotation; a fixed sign keeps the files comparable.
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    const Eigen::Vector3d t = p.T_world_camera.translation();
    out << std::fixed << std::setprecision(9) << p.timestamp_s << ' ' << std::defaultfloat
        << std::setprecision(std::numeric_limits<double>::max_digits10) << t.x() << ' ' << t.y()
        << ' ' << t.z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
  out.flags(flags);
  out.precision(precision);
  if (!out) throw IoError("write_tum: the output stream failed");
}

void write_tum(const std::string& path, const Trajectory& trajectory) {
  std::ofstream out(path);
  if (!out) throw IoError(path + ": cannot be opened for writing");
  try {
    write_tum(out, trajectory);
  } catch (const IoError&) {
    throw IoError(path + ": write failed");
  }
  out.close();
  if (!out) throw IoError(path + ": write failed");
}

Trajectory read_tum(std::istream& in, const std::string& name) {
  Trajectory t;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!(s >> v[i]) || !std::isfinite(v[i])) {
        throw ParseError(name + ":" + std::to_string(line_no) +
                         ": expected 8 finite numbers 'timestamp tx ty tz qx qy qz qw'");
      }
    }
    std::string rest;
    if (s >> rest) {
      throw ParseError(name + ":" + std::to_string(line_no) +
                       ": more than 8 numbers (expected 'timestamp tx ty tz qx qy qz qw')");
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    const double norm = q.norm();
    if (std::abs(norm - 1.0) > 0.01) {
      throw ParseError(name + ":" + std::to_string(line_no) +
                       ": quaternion (qx qy qz qw) is not unit (norm " + std::to_string(norm) +
                       ")");
    }
    q.normalize();
    StampedPose p;
    p.timestamp_s = v[0];
    p.T_world_camera = Eigen::Isometry3d::Identity();
    p.T_world_camera.linear() = q.toRotationMatrix();
    p.T_world_camera.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    t.push_back(p);
  }
  if (in.bad()) throw ParseError(name + ": read failed");
  return t;
}

Trajectory read_tum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot be opened");
  return read_tum(in, path);
}

double path_length_m(const Trajectory& trajectory) {
  double length = 0.0;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    length += (trajectory[i].T_world_camera.translation() -
               trajectory[i - 1].T_world_camera.translation())
                  .norm();
  }
  return length;
}

std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& estimate,
                                                           const Trajectory& reference,
                                                           double max_time_difference_s) {
  if (!(max_time_difference_s >= 0.0) || !std::isfinite(max_time_difference_s)) {
    throw InvalidArgument("associate: max_time_difference_s must be finite and >= 0");
  }
  check_increasing(estimate, "estimate");
  check_increasing(reference, "reference");
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::size_t next_free = 0;  // reference poses before this are used or passed
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const double t = estimate[i].timestamp_s;
    const auto it = std::lower_bound(
        reference.begin() + static_cast<std::ptrdiff_t>(next_free), reference.end(), t,
        [](const StampedPose& p, double time) { return p.timestamp_s < time; });
    std::size_t best = reference.size();
    double best_dt = std::numeric_limits<double>::infinity();
    const auto j = static_cast<std::size_t>(it - reference.begin());
    if (j < reference.size()) {
      best = j;
      best_dt = std::abs(reference[j].timestamp_s - t);
    }
    if (j > next_free && std::abs(reference[j - 1].timestamp_s - t) < best_dt) {
      best = j - 1;
      best_dt = std::abs(reference[j - 1].timestamp_s - t);
    }
    if (best < reference.size() && best_dt <= max_time_difference_s) {
      pairs.emplace_back(i, best);
      next_free = best + 1;
    }
  }
  return pairs;
}

const char* to_string(TrajectoryErrorStatus status) {
  switch (status) {
    case TrajectoryErrorStatus::kOk:
      return "ok";
    case TrajectoryErrorStatus::kTooFewPairs:
      return "too few associated poses";
    case TrajectoryErrorStatus::kPathTooShort:
      return "reference path shorter than one segment";
  }
  return "unknown";
}

void AteParams::validate() const {
  if (!(max_time_difference_s >= 0.0) || !std::isfinite(max_time_difference_s)) {
    throw InvalidArgument("ate: max_time_difference_s must be finite and >= 0");
  }
}

AteResult absolute_trajectory_error(const Trajectory& estimate, const Trajectory& reference,
                                    const AteParams& params) {
  params.validate();
  const auto pairs = associate(estimate, reference, params.max_time_difference_s);
  AteResult r;
  r.pairs = pairs.size();
  if (pairs.size() < 3) {
    r.status = TrajectoryErrorStatus::kTooFewPairs;
    r.message = "ate: " + std::to_string(pairs.size()) + " poses associated within " +
                std::to_string(params.max_time_difference_s) + " s; need at least 3";
    return r;
  }
  const auto n = static_cast<Eigen::Index>(pairs.size());
  Eigen::Matrix3Xd est(3, n), ref(3, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    est.col(k) = estimate[pairs[static_cast<std::size_t>(k)].first].T_world_camera.translation();
    ref.col(k) = reference[pairs[static_cast<std::size_t>(k)].second].T_world_camera.translation();
  }
  if (params.align) {
    const Eigen::Vector3d mean = est.rowwise().mean();
    const double spread = (est.colwise() - mean).squaredNorm() / static_cast<double>(n);
    // A (near) stationary estimate has no shape to scale; fit the rigid motion instead
    // of dividing by a zero variance.
    const bool scale = params.with_scale && spread > 1e-18;
    r.T_reference_estimate.matrix() = Eigen::umeyama(est, ref, scale);
    r.scale = scale ? std::cbrt(r.T_reference_estimate.linear().determinant()) : 1.0;
  }
  std::vector<double> errors(pairs.size());
  double sum = 0.0, sum_sq = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double e = (ref.col(k) - r.T_reference_estimate * Eigen::Vector3d(est.col(k))).norm();
    errors[static_cast<std::size_t>(k)] = e;
    sum += e;
    sum_sq += e * e;
  }
  r.rmse_m = std::sqrt(sum_sq / static_cast<double>(n));
  r.mean_m = sum / static_cast<double>(n);
  r.max_m = *std::max_element(errors.begin(), errors.end());
  std::sort(errors.begin(), errors.end());
  r.median_m = (errors.size() % 2 == 1)
                   ? errors[errors.size() / 2]
                   : 0.5 * (errors[errors.size() / 2 - 1] + errors[errors.size() / 2]);
  r.status = TrajectoryErrorStatus::kOk;
  r.message =
      "ate: rmse " + std::to_string(r.rmse_m) + " m over " + std::to_string(r.pairs) + " poses";
  return r;
}

void RpeParams::validate() const {
  if (!(segment_length_m > 0.0) || !std::isfinite(segment_length_m)) {
    throw InvalidArgument("rpe: segment_length_m must be positive and finite");
  }
  if (!(max_time_difference_s >= 0.0) || !std::isfinite(max_time_difference_s)) {
    throw InvalidArgument("rpe: max_time_difference_s must be finite and >= 0");
  }
}

RpeResult relative_pose_error(const Trajectory& estimate, const Trajectory& reference,
                              const RpeParams& params) {
  params.validate();
  const auto pairs = associate(estimate, reference, params.max_time_difference_s);
  RpeResult r;
  if (pairs.size() < 2) {
    r.status = TrajectoryErrorStatus::kTooFewPairs;
    r.message = "rpe: " + std::to_string(pairs.size()) + " poses associated; need at least 2";
    return r;
  }
  // Cumulative reference path length over the associated poses.
  std::vector<double> along(pairs.size(), 0.0);
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    along[k] = along[k - 1] + (reference[pairs[k].second].T_world_camera.translation() -
                               reference[pairs[k - 1].second].T_world_camera.translation())
                                  .norm();
  }
  double t_sum = 0.0, t_sq = 0.0, r_sum = 0.0, r_sq = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < pairs.size() && along[j] - along[i] < params.segment_length_m) ++j;
    if (j >= pairs.size()) break;
    const double length = along[j] - along[i];
    const Eigen::Isometry3d& ri = reference[pairs[i].second].T_world_camera;
    const Eigen::Isometry3d& rj = reference[pairs[j].second].T_world_camera;
    const Eigen::Isometry3d& ei = estimate[pairs[i].first].T_world_camera;
    const Eigen::Isometry3d& ej = estimate[pairs[j].first].T_world_camera;
    const Eigen::Isometry3d e = (ri.inverse() * rj).inverse() * (ei.inverse() * ej);
    const double te = e.translation().norm() / length;
    const double re = rotation_angle_rad(e.linear()) * kRadToDeg / length;
    t_sum += te;
    t_sq += te * te;
    r_sum += re;
    r_sq += re * re;
    ++r.segments;
  }
  if (r.segments == 0) {
    r.status = TrajectoryErrorStatus::kPathTooShort;
    r.message = "rpe: the reference path (" + std::to_string(along.back()) +
                " m) is shorter than one segment (" + std::to_string(params.segment_length_m) +
                " m)";
    return r;
  }
  const auto n = static_cast<double>(r.segments);
  r.translation_mean_per_m = t_sum / n;
  r.translation_rmse_per_m = std::sqrt(t_sq / n);
  r.rotation_mean_deg_per_m = r_sum / n;
  r.rotation_rmse_deg_per_m = std::sqrt(r_sq / n);
  r.status = TrajectoryErrorStatus::kOk;
  r.message = "rpe: " + std::to_string(r.segments) + " segments of " +
              std::to_string(params.segment_length_m) + " m";
  return r;
}

}  // namespace harmex::sense
