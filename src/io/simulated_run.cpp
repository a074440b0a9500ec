#include "harmex/io/simulated_run.hpp"

#include <sstream>
#include <utility>

#include "harmex/core/error.hpp"
#include "harmex/core/seeded_random.hpp"
#include "harmex/sources/sim_depth_source.hpp"
#include "harmex/sources/stereo_depth_source.hpp"

namespace harmex::io {

void RunSetup::validate() const {
  if (sensor != "depth" && sensor != "stereo") {
    throw InvalidArgument("sensor: expected depth or stereo, got '" + sensor + "'");
  }
  if (pose != "true" && pose != "vo") {
    throw InvalidArgument("pose: expected true or vo, got '" + pose + "'");
  }
  if (pose == "vo" && sensor != "stereo") {
    throw InvalidArgument(
        "pose vo: needs sensor stereo (visual odometry runs on the stereo images)");
  }
  if (planner.empty()) throw InvalidArgument("planner: expected a name, got ''");
}

SimulatedRun::SimulatedRun(sim::WorldSpec spec, const RunConfig& config, const RunSetup& setup)
    : spec_(std::move(spec)), config_(config), setup_(setup) {
  setup_.validate();
  config_.validate();
  spec_.mode_2d = config_.explorer.mode_2d;
  spec_.camera = config_.camera;
  world_ = std::make_unique<sim::World>(spec_);
  // The ground truth is the world's as its file gives it: flood-filled from its own start.
  truth_ = std::make_unique<sim::GroundTruth>(*world_);

  // The sensor: the depth camera, or rendered stereo with true or VO poses. Stereo depth is
  // integrated at the camera's width x height (downsampled from the stereo images).
  if (setup_.sensor == "depth") {
    camera_ = std::make_unique<sim::DepthCamera>(*world_, spec_.camera, setup_.seed);
    clean_source_ = std::make_unique<sources::SimDepthSource>(*camera_);
  } else {
    stereo_camera_ = std::make_unique<sim::StereoCamera>(*world_, spec_.camera, setup_.seed);
    const sim::CameraParams& c = config_.camera;
    if (setup_.pose == "true") {
      clean_source_ = std::make_unique<sources::StereoDepthSource>(
          *stereo_camera_, c.width, c.height, c.max_range_m, config_.stereo);
    } else {
      sources::VoStereoParams vp = config_.vo;
      vp.depth = config_.stereo;
      auto vo = std::make_unique<sources::VoStereoSource>(*stereo_camera_, c.width, c.height,
                                                          c.max_range_m, vp);
      vo_source_ = vo.get();
      clean_source_ = std::move(vo);
    }
  }
  // The injected faults, if any are on; their draws take the run's seed plus faults.seed.
  if (config_.faults.any()) {
    sources::SensorFaultParams f = config_.faults;
    f.seed = stream_seed(setup_.seed + config_.faults.seed, "faults");
    faulty_source_ = std::make_unique<sources::FaultyDepthSource>(*clean_source_, f);
  }
}

SimulatedRun::~SimulatedRun() = default;

void SimulatedRun::set_start(const std::optional<Eigen::Vector3d>& position,
                             const std::optional<double>& yaw_deg,
                             const std::optional<double>& pitch_deg, const std::string& what) {
  if (yaw_deg) spec_.start.yaw_deg = *yaw_deg;
  if (pitch_deg) spec_.start.pitch_deg = *pitch_deg;
  if (!position) return;
  const Eigen::Vector3d& p = *position;
  std::ostringstream at;
  at << what << ": (" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  if (!p.allFinite() || !spec_.bounds.contains(p)) {
    throw InvalidArgument(at.str() + " is outside the world's bounds");
  }
  if (world_->is_inside_solid(p)) throw InvalidArgument(at.str() + " is inside a solid");
  if ((truth_->flags(truth_->index_of(p)) & sim::GroundTruth::kReachable) == 0) {
    throw InvalidArgument(at.str() + " is in free space not connected to the world's start");
  }
  spec_.start.position = p;
}

plan::PlannerConfig SimulatedRun::planner_config() const {
  plan::PlannerConfig pc;
  pc.intrinsics = spec_.camera.intrinsics();
  pc.max_range_m = spec_.camera.max_range_m;
  pc.seed = setup_.seed;
  return pc;
}

explore::ExplorerParams SimulatedRun::explorer_params() const {
  explore::ExplorerParams params = config_.explorer;
  params.map.resolution_m = spec_.resolution_m;
  params.bounds = spec_.bounds;
  return params;
}

RunInfo SimulatedRun::info(const std::string& world_file) const {
  RunInfo info;
  info.world = spec_.name;
  info.world_file = world_file;
  info.planner = setup_.planner;
  info.mode = spec_.mode_2d ? "2d" : "3d";
  info.seed = setup_.seed;
  info.sensor = setup_.sensor;
  info.pose = setup_.pose;
  info.resolution_m = spec_.resolution_m;
  info.bounds = spec_.bounds;
  info.start_position = spec_.start.position;
  info.start_yaw_deg = spec_.start.yaw_deg;
  info.start_pitch_deg = spec_.start.pitch_deg;
  return info;
}

explore::ExplorationResult SimulatedRun::run(plan::Planner& planner,
                                             const explore::ProgressCallback& progress,
                                             explore::StopRequest stop) {
  const sim::GroundTruth& truth = *truth_;
  explore::Explorer explorer(
      explorer_params(), source(), planner, [&truth](const map::OccupancyMap& m) {
        const sim::Coverage c = truth.coverage(m);
        return explore::CoverageSample{c.surface_fraction, c.volume_fraction};
      });
  if (stop) explorer.set_stop_request(std::move(stop));
  return explorer.run(spec_.start.position, spec_.start.yaw_deg, spec_.start.pitch_deg, progress);
}

}  // namespace harmex::io
