// The harmex tool as a user meets it: exit codes and one-line errors.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cli_run.hpp"
#include "test_files.hpp"

namespace {

using harmex::testing::CliRun;
using harmex::testing::count_lines;
using harmex::testing::harmex;

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("harmex_cli_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Cli, HelpAndVersionExitZero) {
  EXPECT_EQ(harmex("--help").exit_code, 0);
  EXPECT_EQ(harmex("--version").exit_code, 0);
  EXPECT_EQ(harmex("explore --help").exit_code, 0);
}

TEST(Cli, BadFlagsExitTwoWithOneLine) {
  for (const char* args :
       {"", "no-such-command", "explore --max-scans -3", "explore --no-such-flag",
        "explore --seed banana", "explore --2d --3d"}) {
    const CliRun r = harmex(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << args << ": " << r.output;
    EXPECT_NE(r.output.find("error"), std::string::npos) << r.output;
  }
}

TEST(Cli, BadWorldExitsTwoNamingTheProblem) {
  const CliRun missing = harmex("explore --world /nonexistent/world.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("/nonexistent/world.yaml"), std::string::npos);
  EXPECT_EQ(count_lines(missing.output), 1) << missing.output;

  const auto dir = temp_dir("badworld");
  const auto path = dir / "typo.yaml";
  std::ofstream(path) << "name: typo\nresolution_m: 0.2\nbounds: {min: [0,0,0], max: [2,2,2]}\n"
                         "solids: []\nstart: {position: [1,1,1]}\nscan_spacin_m: 0.5\n";
  const CliRun typo = harmex("explore --world " + path.string());
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
  EXPECT_NE(typo.output.find("scan_spacin_m"), std::string::npos) << typo.output;
  EXPECT_EQ(count_lines(typo.output), 1) << typo.output;

  const CliRun planner = harmex("explore --planner teleport --quiet --out " + (dir / "x").string());
  EXPECT_EQ(planner.exit_code, 2) << planner.output;
  EXPECT_NE(planner.output.find("teleport"), std::string::npos) << planner.output;
}

}  // namespace

namespace {

const std::string kTinyWorld = std::string(HARMEX_SOURCE_DIR) + "/tests/data/tiny_room.yaml";

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// Width and height from a PNG's IHDR chunk; {0, 0} if the file is not a PNG.
std::pair<int, int> png_size(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::array<unsigned char, 24> h{};
  in.read(reinterpret_cast<char*>(h.data()), h.size());
  const std::array<unsigned char, 8> magic = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(magic.begin(), magic.end(), h.begin())) return {0, 0};
  auto be32 = [&](int o) { return (h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3]; };
  return {be32(16), be32(20)};
}

TEST(CliExplore, ThreeDimensionalFlagOverridesAWorldFilesTwoDimensionalMode) {
  // office's world file says mode: 2d; --3d explores it in 3D, --2d (or nothing) in 2D.
  const auto dir = temp_dir("mode");
  for (const auto& [flag, mode] : {std::pair{"--3d", "3d"}, std::pair{"", "2d"}}) {
    const auto out = dir / mode;
    const CliRun r = harmex("explore --world office --max-scans 1 --snapshot-every 0 --quiet " +
                            std::string(flag) + " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(read_json(out / "metrics.json")["mode"], mode) << flag;
  }
}

TEST(CliExplore, RunFolderAndSameSeedSameMetrics) {
  const auto dir = temp_dir("explore");
  std::vector<nlohmann::json> metrics;
  for (const char* name : {"a", "b"}) {
    const CliRun r = harmex("explore --world " + kTinyWorld + " --seed 3 --quiet --out " +
                            (dir / name).string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* f : {"metrics.json", "path.csv", "trace.csv", "map.bt", "cloud.ply"}) {
      EXPECT_TRUE(std::filesystem::exists(dir / name / f)) << f;
    }
    metrics.push_back(read_json(dir / name / "metrics.json"));
  }
  EXPECT_EQ(metrics[0]["termination"], "complete");
  EXPECT_GE(metrics[0]["explored_surface_fraction"].get<double>(), 0.99);
  for (const char* key : {"time_s"}) {
    metrics[0].erase(key);
    metrics[1].erase(key);
  }
  EXPECT_EQ(metrics[0], metrics[1]);
}

TEST(CliExplore, TheGainFieldAndFrontierTourPlannersCompleteTheTinyRoom) {
  const auto dir = temp_dir("new_planners");
  for (const std::string planner : {"gain-field", "frontier-tour"}) {
    const auto out = dir / planner;
    const CliRun r = harmex("explore --world " + kTinyWorld + " --planner " + planner +
                            " --snapshot-every 0 --quiet --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << planner << ": " << r.output;
    const nlohmann::json m = read_json(out / "metrics.json");
    EXPECT_EQ(m["planner"], planner);
    EXPECT_EQ(m["termination"], "complete") << planner;
    EXPECT_GE(m["explored_surface_fraction"].get<double>(), 0.99) << planner;
  }
  // Their settings reach them: a kappa the planner refuses is an error naming the key.
  const CliRun bad = harmex("explore --world " + kTinyWorld +
                            " --planner gain-field --set planners.gain-field.kappa_per_m=0 --quiet"
                            " --out " +
                            (dir / "bad").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("planners.gain-field.kappa_per_m"), std::string::npos) << bad.output;
}

TEST(CliExplore, AReusedRunFolderKeepsNoSnapshotOfAnEarlierRun) {
  const auto dir = temp_dir("reused");
  const CliRun first =
      harmex("explore --world " + kTinyWorld + " --quiet --snapshot-every 1 --out " + dir.string());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_TRUE(std::filesystem::exists(dir / "snapshots" / "snapshot_002.json"));
  std::ofstream(dir / "field_002.png") << "an earlier run's figure";
  std::ofstream(dir / "field_notes.png") << "not ours";
  const CliRun second =
      harmex("explore --world " + kTinyWorld + " --quiet --snapshot-every 0 --out " + dir.string());
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "snapshots"));
  EXPECT_FALSE(std::filesystem::exists(dir / "field_002.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "field_notes.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "metrics.json"));
}

TEST(CliExplore, ReportDrawsThePngsOfARealRun) {
  const auto dir = temp_dir("report");
  const CliRun r = harmex("explore --world " + kTinyWorld +
                          " --quiet --report --snapshot-every 4 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"paths.png", "coverage.png"}) {
    const auto [w, h] = png_size(dir / f);
    EXPECT_GE(w, 400) << f;
    EXPECT_GE(h, 300) << f;
  }
  int fields = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("field_", 0) == 0 && e.path().extension() == ".png") {
      ++fields;
      EXPECT_GE(png_size(e.path()).first, 400) << n;
    }
  }
  EXPECT_GE(fields, 1);
}

TEST(Cli, StartOverridesTheWorldsAndABadOneExitsTwo) {
  const std::string dir = (std::filesystem::temp_directory_path() / "harmex_cli_start").string();
  const CliRun r =
      harmex("explore --quiet --max-scans 2 --start 1.1 1.3 1.5 --yaw 30 --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream path(dir + "/path.csv");
  std::string header, first;
  std::getline(path, header);
  std::getline(path, first);
  EXPECT_EQ(first.rfind("1.1,1.3,1.5,30,", 0), 0u) << first;
  for (const auto& [args, why] : std::vector<std::pair<std::string, std::string>>{
           {"--start 100 1 1", "outside the world's bounds"},
           {"--start 1 1 0.1", "inside a solid"},
           {"--start 1 1", "--start"}}) {
    const CliRun bad = harmex("explore --quiet " + args + " --out " + dir);
    EXPECT_EQ(bad.exit_code, 2) << args;
    EXPECT_NE(bad.output.find(why), std::string::npos) << args << ": " << bad.output;
    EXPECT_EQ(count_lines(bad.output), 1) << bad.output;
  }
  std::filesystem::remove_all(dir);
}

// A world far too large for memory is refused with one line before anything is allocated
// (here 5000^3 cells of 0.2 m, the ground truth alone would need 125 GB).
TEST(Cli, AnOversizeWorldExitsTwoBeforeAllocating) {
  const std::filesystem::path dir = harmex::testing::temp_dir("cli_oversize");
  const std::string world = (dir / "huge.yaml").string();
  std::ofstream(world) << "resolution_m: 0.2\nbounds: {min: [0, 0, 0], max: [1000, 1000, 1000]}\n"
                          "solids: []\nstart: {position: [1.1, 1.1, 1.1]}\n";
  for (const std::string& cmd :
       {"world check " + world, "explore --quiet --world " + world + " --out " + dir.string()}) {
    const CliRun r = harmex(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.output;
    EXPECT_NE(r.output.find("cells"), std::string::npos) << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << r.output;
  }
  std::filesystem::remove_all(dir);
}

// A start in free space walled off from the world's own start would explore a pocket and
// be scored against the whole world: an error, not a run.
TEST(Cli, StartInAClosedPocketExitsTwo) {
  const std::filesystem::path dir = harmex::testing::temp_dir("cli_pocket");
  std::string text = harmex::testing::read_text(kTinyWorld);
  // Close tiny_room's doorway: the partition's two parts become one wall.
  const std::string door = "max: [2.2, 1.8, 2.4]";
  ASSERT_NE(text.find(door), std::string::npos);
  text.replace(text.find(door), door.size(), "max: [2.2, 3.4, 2.4]");
  const std::string world = (dir / "closed.yaml").string();
  std::ofstream(world) << text;
  const std::string base = "explore --quiet --max-scans 1 --world " + world + " --out " +
                           (dir / "run").string() + " --start ";
  const CliRun bad = harmex(base + "3.1 1.1 1.1");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("not connected to the world's start"), std::string::npos) << bad.output;
  EXPECT_EQ(count_lines(bad.output), 1) << bad.output;
  // The same world from a start in the start's own room runs.
  EXPECT_EQ(harmex(base + "1.5 2.1 1.1").exit_code, 0);
  std::filesystem::remove_all(dir);
}

// SIGINT stops a run between scans: it writes the run folder with termination
// `interrupted` (every file readable) and exits 130, as a shell reports SIGINT.
TEST(Cli, SigintWritesTheRunSoFarAsInterrupted) {
  const std::filesystem::path dir = harmex::testing::temp_dir("cli_sigint");
  const std::string exe = std::string(HARMEX_BINARY_DIR) + "/bin/harmex";
  const std::string out = (dir / "run").string();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // paper_room_51 takes many seconds: the signal comes long before the end.
    execl(exe.c_str(), exe.c_str(), "explore", "--world", "paper_room_51", "--quiet", "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Signal once the run catches SIGINT (its handler shows in /proc's caught-signal mask),
  // then give it a moment to be exploring.
  const auto catches_sigint = [child] {
    std::ifstream status("/proc/" + std::to_string(child) + "/status");
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("SigCgt:", 0) == 0) {
        return ((std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1) != 0;
      }
    }
    return false;
  };
  for (int i = 0; i < 3000 && !catches_sigint(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto m = nlohmann::json::parse(harmex::testing::read_text(out + "/metrics.json"));
  EXPECT_EQ(m.at("termination"), "interrupted");
  EXPECT_GT(m.at("scans").get<int>(), 0);
  for (const char* f : {"path.csv", "trace.csv", "map.bt", "cloud.ply", "config.yaml"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(out + "/" + f)) << f;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
