#include "harmex/sources/faulty_depth_source.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/core/seeded_random.hpp"

namespace harmex::sources {

namespace {
constexpr float kNoReturn = std::numeric_limits<float>::quiet_NaN();  // DepthImage's "none"
}  // namespace

bool SensorFaultParams::any() const {
  return depth_dropout > 0.0 || depth_noise_m > 0.0 || spurious > 0.0 || pose_drift_m_per_m > 0.0 ||
         pose_drift_deg_per_m > 0.0;
}

void SensorFaultParams::validate() const {
  auto probability = [](double p, const char* name) {
    if (!(p >= 0.0 && p <= 1.0)) {
      throw InvalidArgument(std::string("faults.") + name + ": expected a probability in [0, 1]");
    }
  };
  auto non_negative = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      throw InvalidArgument(std::string("faults.") + name + ": expected a finite number >= 0");
    }
  };
  probability(depth_dropout, "depth_dropout");
  probability(spurious, "spurious");
  non_negative(depth_noise_m, "depth_noise_m");
  non_negative(pose_drift_m_per_m, "pose_drift_m_per_m");
  non_negative(pose_drift_deg_per_m, "pose_drift_deg_per_m");
}

FaultyDepthSource::FaultyDepthSource(explore::DepthSource& inner, const SensorFaultParams& params)
    : inner_(inner), params_(params), rng_(params.seed) {
  params_.validate();
}

double FaultyDepthSource::gaussian() {
  // Box-Muller from the machine-independent uniform draw (std::normal_distribution is not).
  const double u1 = 1.0 - uniform_unit(rng_);  // (0, 1]: the log stays finite
  const double u2 = uniform_unit(rng_);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

void FaultyDepthSource::corrupt_depth(DepthImage& depth) {
  const double range = inner_.max_range_m();
  for (float& z : depth.depth_m) {
    // One draw per fault per pixel whatever happens, so one fault's level does not shift
    // another's draws.
    const double drop = uniform_unit(rng_);
    const double spur = uniform_unit(rng_);
    const double spur_range = uniform_unit(rng_);
    const double noise = params_.depth_noise_m > 0.0 ? gaussian() : 0.0;
    if (spur < params_.spurious) {
      z = static_cast<float>(std::max(1e-3, spur_range * range));
      continue;
    }
    if (!DepthImage::is_valid(z)) continue;
    if (drop < params_.depth_dropout) {
      z = kNoReturn;
      continue;
    }
    // A range pushed to or below zero returns nothing, as a real sensor's would.
    const double noisy = z + params_.depth_noise_m * noise;
    z = noisy > 0.0 ? static_cast<float>(noisy) : kNoReturn;
  }
}

void FaultyDepthSource::accumulate_drift(const Eigen::Isometry3d& T_world_camera) {
  const Eigen::Vector3d p = T_world_camera.translation();
  const double travelled = have_last_ ? (p - last_position_).norm() : 0.0;
  have_last_ = true;
  last_position_ = p;
  if (travelled <= 0.0) return;
  // A random walk: the error's variance grows with the distance, its std dev per step with
  // the step's length (so the drift does not depend on how often it is sampled).
  const double s = std::sqrt(travelled);
  const Eigen::Vector3d dt(gaussian(), gaussian(), gaussian());
  const double dyaw = params_.pose_drift_deg_per_m * s * gaussian() * M_PI / 180.0;
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.translation() = params_.pose_drift_m_per_m * s * dt;
  step.linear() = Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  drift_ = step * drift_;
}

explore::Scan FaultyDepthSource::capture(const Eigen::Isometry3d& T_world_camera) {
  accumulate_drift(T_world_camera);
  explore::Scan scan = inner_.capture(T_world_camera);
  if (params_.depth_dropout > 0.0 || params_.depth_noise_m > 0.0 || params_.spurious > 0.0) {
    corrupt_depth(scan.depth);
  }
  scan.T_world_camera = drift_ * scan.T_world_camera;
  return scan;
}

void FaultyDepthSource::pass_through(const Eigen::Isometry3d& T_world_camera) {
  accumulate_drift(T_world_camera);
  inner_.pass_through(T_world_camera);
}

}  // namespace harmex::sources
