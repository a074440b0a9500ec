// `harmex explore --sensor stereo [--pose vo]` as a user runs it: a few scans of the tiny
// room through the whole stereo pipeline, the run folder says which sensor and pose, and
// bad sensor flags exit 2 with one line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"

namespace {

using harmex::testing::CliRun;
using harmex::testing::count_lines;
using harmex::testing::harmex;

const std::string kTinyRoom = std::string(HARMEX_SOURCE_DIR) + "/tests/data/tiny_room.yaml";

std::filesystem::path out_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("harmex_sensor_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

nlohmann::json metrics(const std::filesystem::path& dir) {
  std::ifstream in(dir / "metrics.json");
  return nlohmann::json::parse(in);
}

TEST(ExploreSensor, StereoRunsTheTinyRoom) {
  const auto dir = out_dir("stereo");
  const CliRun r = harmex("explore --world " + kTinyRoom + " --sensor stereo --max-scans 3 --out " +
                          dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sensor stereo, pose true"), std::string::npos) << r.output;
  const nlohmann::json m = metrics(dir);
  EXPECT_EQ(m.value("sensor", ""), "stereo") << m.dump();
  EXPECT_EQ(m.value("pose", ""), "true") << m.dump();
  EXPECT_EQ(m.value("scans", 0), 3) << m.dump();
  EXPECT_GT(m.value("explored_surface_fraction", 0.0), 0.05) << m.dump();
}

TEST(ExploreSensor, StereoOnABlankWallEndsSayingWhatItCouldNotClear) {
  // The far wall has no texture: stereo gives no depth there (never false depth), the
  // frontier before it cannot be cleared, and the run must end by giving it up, not loop.
  const auto dir = out_dir("blank");
  const CliRun r =
      harmex("explore --world " + std::string(HARMEX_SOURCE_DIR) +
             "/tests/data/blank_wall_room.yaml --sensor stereo --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = metrics(dir);
  EXPECT_EQ(m.value("termination", ""), "unreachable_frontiers") << m.dump();
  EXPECT_GT(m.value("unreachable_frontier_cells", 0), 0) << m.dump();
  EXPECT_NE(m.value("termination_message", "").find("given up"), std::string::npos) << m.dump();
  // The rest of the room is explored; only the blank wall's side stays unknown.
  EXPECT_GT(m.value("explored_surface_fraction", 0.0), 0.8) << m.dump();
  EXPECT_LT(m.value("explored_surface_fraction", 1.0), 0.99) << m.dump();
}

TEST(ExploreSensor, VoReportsTrajectoryError) {
  const auto dir = out_dir("vo");
  const CliRun r = harmex("explore --world " + kTinyRoom +
                          " --sensor stereo --pose vo --max-scans 2 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("trajectory error (ATE)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vo frames"), std::string::npos) << r.output;
  const nlohmann::json m = metrics(dir);
  EXPECT_EQ(m.value("pose", ""), "vo") << m.dump();
  EXPECT_GE(m.value("ate_m", -1.0), 0.0) << m.dump();
  EXPECT_LT(m.value("ate_m", 1.0), 0.1) << m.dump();
}

TEST(ExploreSensor, BadSensorFlagsExitTwoWithOneLine) {
  for (const char* args : {"--pose vo --sensor depth", "--pose vo", "--sensor lidar",
                           "--sensor stereo --matcher census", "--sensor stereo --pose gps"}) {
    const CliRun r = harmex("explore --world " + kTinyRoom + " --max-scans 1 --quiet " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << args << ": " << r.output;
  }
  const CliRun r = harmex("explore --world " + kTinyRoom + " --pose vo --sensor depth");
  EXPECT_NE(r.output.find("--pose vo: needs --sensor stereo"), std::string::npos) << r.output;
}

}  // namespace
