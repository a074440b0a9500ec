// io::SimulatedRun: one run on a simulated world set up as `harmex explore` sets it up (the
// CLI and the Python module both go through it): the start checks, the setup's checks, the
// sensor with its faults, and a run that is the same twice.
#include "harmex/io/simulated_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/io/config.hpp"
#include "harmex/io/data_dirs.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/plan/make_planner.hpp"

namespace harmex::io {
namespace {

const std::string kTinyWorld = std::string(HARMEX_SOURCE_DIR) + "/tests/data/tiny_room.yaml";

RunConfig world_config(const sim::WorldSpec& spec) {
  RunConfig c;
  apply_world(c, spec);
  return c;
}

/// The message of the InvalidArgument f throws, or "" if it throws none.
template <typename F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(SimulatedRun, TakesTheWorldsCameraResolutionBoundsAndSeed) {
  const sim::WorldSpec spec = load_world(kTinyWorld);
  SimulatedRun run(spec, world_config(spec), {"nearest-frontier", 7, "depth", "true"});
  EXPECT_EQ(run.planner_config().intrinsics.width, 128);
  EXPECT_DOUBLE_EQ(run.planner_config().max_range_m, 4.0);  // the world's camera: section
  EXPECT_EQ(run.planner_config().seed, 7u);
  const explore::ExplorerParams p = run.explorer_params();
  EXPECT_DOUBLE_EQ(p.map.resolution_m, 0.2);
  EXPECT_TRUE(p.bounds.isApprox(spec.bounds));
  EXPECT_EQ(run.vo_source(), nullptr);
  const RunInfo info = run.info("tiny.yaml");
  EXPECT_EQ(info.world, "tiny_room");
  EXPECT_EQ(info.world_file, "tiny.yaml");
  EXPECT_EQ(info.planner, "nearest-frontier");
  EXPECT_EQ(info.mode, "3d");
  EXPECT_EQ(info.seed, 7u);
}

TEST(SimulatedRun, RefusesStartsOutsideInsideASolidOrCutOff) {
  const sim::WorldSpec spec = load_world(kTinyWorld);
  SimulatedRun run(spec, world_config(spec), {});
  EXPECT_NE(invalid_argument_message([&] {
              run.set_start(Eigen::Vector3d(9, 1, 1), std::nullopt, std::nullopt, "--start");
            }).find("--start: (9, 1, 1) is outside the world's bounds"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] {
              run.set_start(Eigen::Vector3d(2.1, 0.5, 1.0), std::nullopt, std::nullopt);
            }).find("start: (2.1, 0.5, 1) is inside a solid"),
            std::string::npos);
  run.set_start(Eigen::Vector3d(3.0, 1.0, 1.1), 90.0, std::nullopt);
  EXPECT_TRUE(run.spec().start.position.isApprox(Eigen::Vector3d(3.0, 1.0, 1.1)));
  EXPECT_DOUBLE_EQ(run.spec().start.yaw_deg, 90.0);
  EXPECT_DOUBLE_EQ(run.info("").start_yaw_deg, 90.0);
}

TEST(SimulatedRun, RefusesABadSetup) {
  const sim::WorldSpec spec = load_world(kTinyWorld);
  const RunConfig c = world_config(spec);
  EXPECT_NE(invalid_argument_message([&] {
              SimulatedRun r(spec, c, {"harmonic", 0, "lidar"});
            }).find("sensor: expected depth or stereo"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] {
              SimulatedRun r(spec, c, {"harmonic", 0, "depth", "vo"});
            }).find("pose vo: needs sensor stereo"),
            std::string::npos);
}

TEST(SimulatedRun, FaultsWrapTheSensorAndTheSameRunIsTheSame) {
  const sim::WorldSpec spec = load_world(kTinyWorld);
  RunConfig c = world_config(spec);
  c.explorer.max_scans = 6;
  c.faults.depth_dropout = 0.5;
  const auto explore_once = [&] {
    SimulatedRun run(spec, c, {"harmonic", 3});
    EXPECT_EQ(run.source().intrinsics().width, 128);
    const auto planner = plan::make_planner("harmonic", run.planner_config(), c.planners);
    return run.run(*planner);
  };
  const explore::ExplorationResult a = explore_once();
  const explore::ExplorationResult b = explore_once();
  EXPECT_EQ(a.scans, 6);
  EXPECT_DOUBLE_EQ(a.path_length_m, b.path_length_m);
  EXPECT_EQ(a.integration_ops, b.integration_ops);
  // Half the pixels return nothing: fewer rays than 6 full images.
  EXPECT_LT(a.integration_ops, 6u * 128u * 96u * 3u / 4u);
  EXPECT_GT(a.integration_ops, 6u * 128u * 96u / 4u);
}

TEST(DataDirs, ResolvesShippedWorldsAndPresetsByName) {
  EXPECT_EQ(resolve_world("paper_room"), worlds_dir() + "/paper_room.yaml");
  EXPECT_EQ(resolve_world(kTinyWorld), kTinyWorld);
  EXPECT_THROW((void)resolve_world("no_such_world"), IoError);
  EXPECT_EQ(resolve_preset("paper"), configs_dir() + "/paper.yaml");
  EXPECT_THROW((void)resolve_preset("no_such_preset"), InvalidArgument);
  const std::vector<std::string> presets = preset_names();
  EXPECT_NE(std::find(presets.begin(), presets.end(), "paper"), presets.end());
}

}  // namespace
}  // namespace harmex::io
