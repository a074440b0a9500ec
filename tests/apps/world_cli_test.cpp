// `harmex world check`, `harmex world render` and `harmex world generate` as a user runs
// them: exit codes, what they print, and the PNG and world files they write.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "cli_run.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "harmex/sim/world_generator.hpp"
#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;

using harmex::testing::CliRun;
using harmex::testing::count_lines;
using harmex::testing::harmex;

class WorldCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(std::string(HARMEX_BINARY_DIR) + "/bin/harmex"))
        << "build the harmex CLI first";
    dir_ = fs::temp_directory_path() /
           ("harmex_world_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  fs::path dir_;
};

TEST_F(WorldCli, CheckPrintsTheSizesOfEveryShippedWorld) {
  CliRun r = harmex("world check paper_room");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("23 x 23 x 23 = 12167"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reachable free      8532 cells"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("observable surface"), std::string::npos) << r.output;
  r = harmex("world check paper_room_51");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("51 x 51 x 51 = 132651"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reachable free      113140 cells"), std::string::npos) << r.output;
  for (const auto& entry : fs::directory_iterator(fs::path(HARMEX_SOURCE_DIR) / "worlds")) {
    if (entry.path().extension() != ".yaml") continue;
    const CliRun w = harmex("world check " + entry.path().string());
    EXPECT_EQ(w.exit_code, 0) << entry.path() << ": " << w.output;
    EXPECT_EQ(w.output.find("Reading"), std::string::npos) << "OctoMap chatter: " << w.output;
  }
}

TEST_F(WorldCli, BadWorldsExitTwoWithOneLineNamingTheKey) {
  const std::string base =
      "resolution_m: 0.2\nbounds: {min: [0, 0, 0], max: [4, 4, 4]}\nsolids: []\n";
  struct Case {
    std::string text, expected;
  };
  for (const Case& c :
       {Case{base + "start: {position: [1.1, 1.1, 1.1]}\ncamera: {hfov_deg: -3}\n",
             "camera.hfov_deg: expected a number in (0, 180), got -3"},
        Case{base + "start: {position: [1.1, 1.1, 1.1]}\nstrat: 1\n", "strat: unknown key"},
        Case{base + "start: {position: [9, 1.1, 1.1]}\n", "start.position"},
        Case{"resolution_m: -1\nbounds: {min: [0, 0, 0], max: [4, 4, 4]}\nsolids: []\n"
             "start: {position: [1.1, 1.1, 1.1]}\n",
             "resolution_m: expected a positive number"},
        Case{base + "start: {position: [1.1, .nan, 1.1]}\n", "start.position[1]"},
        Case{"resolution_m: 0.2\nbounds: {min: [0, 0, 0], max: [4, 0, 4]}\nsolids: []\n"
             "start: {position: [1.1, 1.1, 1.1]}\n",
             "bounds: expected min < max"},
        Case{"resolution_m: 0.2\nbounds: {min: [0, 0, 0], max: [4, 4, 4]}\n"
             "solids:\n  - octomap: {file: none.bt}\nstart: {position: [1.1, 1.1, 1.1]}\n",
             "solids[0].octomap.file: no such file"},
        // OctoMap prints while it reads; the error must still be one line.
        Case{"resolution_m: 0.16\nbounds: {min: [-6.72, -1.6, -0.16], max: [28.16, 1.44, 2.88]}\n"
             "solids:\n  - octomap: {file: " +
                 (fs::path(HARMEX_SOURCE_DIR) / "data" / "octomap" / "geb079.bt").string() +
                 "}\nstart: {position: [0.4, -0.08, -0.1]}\n",
             "start.position"}}) {
    const std::string path = write("bad.yaml", c.text);
    const CliRun r = harmex("world check " + path);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << r.output;
    EXPECT_NE(r.output.find(path + ": " + c.expected), std::string::npos) << r.output;
  }
  const CliRun missing = harmex("world check no_such_world");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(count_lines(missing.output), 1) << missing.output;
}

TEST_F(WorldCli, RenderWritesTheDepthImage) {
  // In paper_room_51, from (2.1, 1.1, 1.1) looking along +x, the lower wall's face x = 5.0
  // is 2.9 m ahead:
  // z-depth is the same for every pixel on it.
  const std::string grey = (dir_ / "grey.png").string();
  CliRun r = harmex("world render paper_room_51 --pose 2.1 1.1 1.1 0 0 --out " + grey);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat g = cv::imread(grey, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(g.cols, 128);
  ASSERT_EQ(g.rows, 96);
  ASSERT_EQ(g.type(), CV_8UC1);
  EXPECT_NEAR(g.at<std::uint8_t>(48, 64), 255.0 * (1.0 - 2.901 / 5.0), 1.0);

  const std::string mm = (dir_ / "mm.png").string();
  r = harmex("world render paper_room_51 --pose 2.1 1.1 1.1 0 0 --mm --out " + mm);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat m = cv::imread(mm, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.type(), CV_16UC1);
  EXPECT_EQ(m.at<std::uint16_t>(48, 64), 2901);
  EXPECT_EQ(m.at<std::uint16_t>(60, 70), 2901);
  // Up and to the left the ray goes through the doorway to the far wall x = 10.0, beyond
  // max range: reported all the same.
  EXPECT_EQ(m.at<std::uint16_t>(10, 10), 7901);
}

TEST_F(WorldCli, RenderRejectsBadPoses) {
  for (const char* args :
       {"world render paper_room --pose 1 2 3", "world render paper_room --pose 1 1 1 0 100",
        "world render paper_room --pose 1 1 1 0 nan", "world render paper_room", "world",
        "world frobnicate paper_room"}) {
    const CliRun r = harmex(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << args << ": " << r.output;
  }
}

TEST(WorldGenerateCli, WritesAWorldThatChecksCleanAndTheSameTwice) {
  const fs::path dir = harmex::testing::temp_dir("world_generate_one");
  const std::string file = (dir / "rooms-7.yaml").string();
  CliRun r = harmex("world generate --kind rooms --seed 7 --out " + file);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("wrote " + file + ": rooms, seed 7, "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" reachable cells"), std::string::npos) << r.output;
  const std::string first = harmex::testing::read_text(file);
  ASSERT_FALSE(first.empty());

  const CliRun check = harmex("world check " + file);
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("world rooms-7 ("), std::string::npos) << check.output;
  EXPECT_EQ(check.output.find("note:"), std::string::npos) << "off the grid: " << check.output;

  r = harmex("world generate --kind rooms --seed 7 --out " + file);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(harmex::testing::read_text(file), first);

  // An asked size is the bounds'.
  const std::string sized = (dir / "maze.yaml").string();
  r = harmex("world generate --kind maze --seed 3 --size 6 5 2.6 --out " + sized);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(harmex::testing::read_text(sized).find("bounds: {min: [0, 0, 0], max: [6, 5, 2.6]}"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(WorldGenerateCli, EveryKindAndSeedChecksCleanAndIsTheSameFileTwice) {
  const fs::path dir = harmex::testing::temp_dir("world_generate_kinds");
  for (harmex::sim::WorldKind kind : harmex::sim::world_kinds()) {
    for (const char* seed : {"1", "2"}) {
      const std::string name = std::string(harmex::sim::to_string(kind)) + "-" + seed;
      SCOPED_TRACE(name);
      const std::string a = (dir / (name + "-a.yaml")).string();
      const std::string b = (dir / (name + "-b.yaml")).string();
      const std::string args =
          std::string("world generate --kind ") + harmex::sim::to_string(kind) + " --seed " + seed;
      ASSERT_EQ(harmex(args + " --out " + a).exit_code, 0);
      ASSERT_EQ(harmex(args + " --out " + b).exit_code, 0);
      const std::string bytes = harmex::testing::read_text(a);
      EXPECT_FALSE(bytes.empty());
      EXPECT_EQ(harmex::testing::read_text(b), bytes);
      const CliRun check = harmex("world check " + a);
      EXPECT_EQ(check.exit_code, 0) << check.output;
      EXPECT_EQ(check.output.find("note:"), std::string::npos) << check.output;
    }
  }
  fs::remove_all(dir);
}

TEST(WorldGenerateCli, WritesEveryKindOfASet) {
  const fs::path dir = harmex::testing::temp_dir("world_generate_set");
  const CliRun r = harmex("world generate --set test --out-dir " + (dir / "test").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(count_lines(r.output), 6 * 20) << r.output;
  int files = 0;
  for (harmex::sim::WorldKind kind : harmex::sim::world_kinds()) {
    for (std::uint64_t seed : harmex::sim::world_set_seeds("test")) {
      const std::string name =
          std::string(harmex::sim::to_string(kind)) + "-" + std::to_string(seed) + ".yaml";
      EXPECT_TRUE(fs::is_regular_file(dir / "test" / name)) << name;
      ++files;
    }
  }
  EXPECT_EQ(files, 120);
  fs::remove_all(dir);
}

TEST(WorldGenerateCli, BadInputExitsTwoNamingTheFlag) {
  const fs::path dir = harmex::testing::temp_dir("world_generate_bad");
  const std::string out = " --out " + (dir / "w.yaml").string();
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : {
           Case{"--kind castle --seed 1" + out, "--kind: expected one of rooms, maze, cave"},
           Case{"--kind rooms --seed 1 --size -1 8 3" + out, "--size X: expected 0"},
           Case{"--kind rooms --seed -1" + out, "--seed: expected a whole number >= 0"},
           Case{"--kind rooms" + out, "--seed: expected"},
           Case{"--kind rooms --seed 1", "--out: expected"},
           Case{"--set tuning --kind rooms --out-dir " + dir.string(), "--kind: not with --set"},
           Case{"--set train --out-dir " + dir.string(),
                "--set: expected tuning or test, got 'train'"},
           Case{"--set test", "--out-dir: expected"},
           Case{"--set test" + out, "--out: not with --set"},
           Case{"--kind rooms --seed 1 --out-dir " + dir.string(), "--out-dir: only with --set"},
           Case{"--kind rooms --seed 1 --out " + (dir / "no" / "w.yaml").string(),
                (dir / "no" / "w.yaml").string() + ": cannot write world file"},
       }) {
    const CliRun r = harmex("world generate " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << ": " << r.output;
  }
  fs::remove_all(dir);
}

}  // namespace
