// One exploration run on a simulated world, set up the way `harmex explore` sets it up: the
// world built with the run's camera and mode, its ground truth (the coverage the loop
// reports), the sensor (the depth camera, rendered stereo, or stereo with visual odometry,
// with the injected faults of RunConfig::faults around it), the planners' camera and seed,
// and the loop's parameters with the world's resolution and bounds. The CLI and the Python
// bindings both run through it, so a run means the same in each.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "harmex/explore/depth_source.hpp"
#include "harmex/explore/explorer.hpp"
#include "harmex/io/config.hpp"
#include "harmex/io/run_folder.hpp"
#include "harmex/plan/planner.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/stereo_camera.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sim/world_spec.hpp"
#include "harmex/sources/faulty_depth_source.hpp"
#include "harmex/sources/vo_stereo_source.hpp"

namespace harmex::io {

/// What a run is, beside its settings (the CLI's --planner, --seed, --sensor, --pose).
struct RunSetup {
  std::string planner = "frontier-tour";  ///< the planner's name (RunInfo::planner)
  std::uint64_t seed = 0;                 ///< every random choice: the camera's noise, the faults,
                                          ///< the frontier planner's draws
  std::string sensor = "depth";           ///< depth (the simulator's depth camera) or stereo
  std::string pose = "true";              ///< true (the simulator's) or vo (visual odometry)

  /// Throws InvalidArgument naming the bad field ("sensor: expected depth or stereo, ...").
  void validate() const;
};

class SimulatedRun {
 public:
  /// Builds the world from `spec` with config's camera and mode (config holds the world's
  /// own values already: apply_world, then the settings), its ground truth, flood-filled
  /// from the spec's start, and the sensor. Throws what World, GroundTruth and the sources
  /// throw (IoError, ParseError, InvalidArgument), and InvalidArgument for a bad setup or
  /// config.
  SimulatedRun(sim::WorldSpec spec, const RunConfig& config, const RunSetup& setup);
  ~SimulatedRun();
  SimulatedRun(const SimulatedRun&) = delete;
  SimulatedRun& operator=(const SimulatedRun&) = delete;

  /// Starts the run elsewhere than the world's start: inside the bounds, not inside a solid
  /// and in the free space reachable from the world's own start (the ground truth is the
  /// world's as its file gives it), or an InvalidArgument that begins with `what` and says
  /// which; a start in a closed pocket would explore the pocket and be scored against the
  /// world. nullopt keeps the world's value.
  void set_start(const std::optional<Eigen::Vector3d>& position,
                 const std::optional<double>& yaw_deg, const std::optional<double>& pitch_deg,
                 const std::string& what = "start");

  /// The camera, range and seed every planner is made with (plan::make_planner).
  plan::PlannerConfig planner_config() const;
  /// The loop's parameters: config.explorer with the world's resolution and bounds.
  explore::ExplorerParams explorer_params() const;
  /// What the run was, for metrics.json; world_file names the world's file.
  RunInfo info(const std::string& world_file) const;

  /// Runs the loop from the start with `planner` (which may be any plan::Planner).
  explore::ExplorationResult run(plan::Planner& planner,
                                 const explore::ProgressCallback& progress = {},
                                 explore::StopRequest stop = {});

  const sim::WorldSpec& spec() const { return spec_; }
  const RunConfig& config() const { return config_; }
  const RunSetup& setup() const { return setup_; }
  const sim::World& world() const { return *world_; }
  const sim::GroundTruth& truth() const { return *truth_; }
  explore::DepthSource& source() { return faulty_source_ ? *faulty_source_ : *clean_source_; }
  /// The visual-odometry source (pose vo), for its statistics; null otherwise.
  const sources::VoStereoSource* vo_source() const { return vo_source_; }

 private:
  sim::WorldSpec spec_;
  RunConfig config_;
  RunSetup setup_;
  // Held by pointer: the cameras keep a pointer to the world, the sources to the cameras.
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::GroundTruth> truth_;
  std::unique_ptr<sim::DepthCamera> camera_;
  std::unique_ptr<sim::StereoCamera> stereo_camera_;
  std::unique_ptr<explore::DepthSource> clean_source_;
  std::unique_ptr<sources::FaultyDepthSource> faulty_source_;  ///< around clean_source_, if any
  sources::VoStereoSource* vo_source_ = nullptr;
};

}  // namespace harmex::io
