// Sensor faults injected into any depth source, to test that exploration survives what a
// real stereo camera and odometry do (`harmex explore --depth-dropout P --depth-noise S
// --spurious P --pose-noise M D`): pixels that return nothing, extra range noise, returns at
// random ranges (mismatches), and a pose estimate that drifts with the distance travelled.
// The wrapped source's depth and pose are altered after it produces them; every draw comes
// from the seed, the same on every machine.
#pragma once

#include <cstdint>
#include <random>

#include "harmex/explore/depth_source.hpp"

namespace harmex::sources {

struct SensorFaultParams {
  double depth_dropout = 0.0;         ///< probability a valid pixel returns nothing, [0, 1]
  double depth_noise_m = 0.0;         ///< std dev of Gaussian noise added to each range (m), >= 0
  double spurious = 0.0;              ///< probability a pixel returns a uniform random range in
                                      ///< (0, max range), [0, 1]
  double pose_drift_m_per_m = 0.0;    ///< std dev of the position error added per metre
                                      ///< travelled (a random walk), >= 0
  double pose_drift_deg_per_m = 0.0;  ///< the same for yaw (deg per metre), >= 0
  std::uint64_t seed = 0;

  /// True if any fault is on.
  bool any() const;
  /// Throws InvalidArgument naming the field.
  void validate() const;
};

class FaultyDepthSource : public explore::DepthSource {
 public:
  FaultyDepthSource(explore::DepthSource& inner, const SensorFaultParams& params);

  PinholeIntrinsics intrinsics() const override { return inner_.intrinsics(); }
  double max_range_m() const override { return inner_.max_range_m(); }
  explore::Scan capture(const Eigen::Isometry3d& T_world_camera) override;
  void pass_through(const Eigen::Isometry3d& T_world_camera) override;
  double pass_spacing_m() const override { return inner_.pass_spacing_m(); }
  double pass_spacing_deg() const override { return inner_.pass_spacing_deg(); }

  /// The pose error the estimate carries now: estimate = drift * truth-based estimate.
  const Eigen::Isometry3d& drift() const { return drift_; }

 private:
  void corrupt_depth(DepthImage& depth);
  void accumulate_drift(const Eigen::Isometry3d& T_world_camera);
  double gaussian();

  explore::DepthSource& inner_;
  SensorFaultParams params_;
  std::mt19937_64 rng_;
  Eigen::Isometry3d drift_ = Eigen::Isometry3d::Identity();
  bool have_last_ = false;
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
};

}  // namespace harmex::sources
