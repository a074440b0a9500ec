// `harmex bench`'s parts: the explore command lines it builds (the --config and --set it
// forwards), the process pool that runs them, and the command on hand-made run folders.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_command_line.hpp"
#include "cli_run.hpp"
#include "harmex/core/error.hpp"
#include "process_pool.hpp"
#include "test_files.hpp"

namespace harmex::cli {
namespace {

namespace fs = std::filesystem;
using harmex::testing::CliRun;
using harmex::testing::count_lines;
using harmex::testing::harmex;
using harmex::testing::read_text;
using harmex::testing::temp_dir;

const ExploreRun kRun{"/w/tiny.yaml", "frontier", 3, "/b/runs/tiny-frontier-3"};

TEST(BenchCommandLine, TheRunsOwnArgumentsOnly) {
  const std::vector<std::string> expected = {
      "/bin/harmex", "explore", "--world", "/w/tiny.yaml", "--planner",
      "frontier",    "--seed",  "3",       "--out",        "/b/runs/tiny-frontier-3",
      "--quiet"};
  EXPECT_EQ(explore_command_line("/bin/harmex", kRun, ExploreSettings{}), expected);
}

TEST(BenchCommandLine, PresetConfigAndEverySetComeLastVerbatimAndInOrder) {
  ExploreSettings s;
  s.max_scans = 40;
  s.mode_2d = true;
  s.preset = "paper";
  s.config = "rel/settings.yaml";
  s.sets = {"solver.omega=1.9", "camera.hfov_deg=90", "solver.omega=1.5", "note=a b=c"};
  // The run's own arguments (checked above), then the forwarded ones.
  std::vector<std::string> expected = explore_command_line("/bin/harmex", kRun, {});
  for (const char* a : {"--max-scans", "40", "--2d", "--preset", "paper", "--config",
                        "rel/settings.yaml", "--set", "solver.omega=1.9", "--set",
                        "camera.hfov_deg=90", "--set", "solver.omega=1.5", "--set", "note=a b=c"}) {
    expected.push_back(a);
  }
  EXPECT_EQ(explore_command_line("/bin/harmex", kRun, s), expected);
}

TEST(BenchCommandLine, ASetValueMustBeKeyEqualsValue) {
  ExploreSettings s;
  s.sets = {"a=1", "b="};
  EXPECT_NO_THROW(s.validate());
  for (const char* bad : {"omega", "=1.5", ""}) {
    s.sets = {"a=1", bad};
    EXPECT_THROW(s.validate(), InvalidArgument) << bad;
  }
}

// ------------------------------------------------------------- the process pool

ProcessCommand shell(const std::string& script, const fs::path& log) {
  return {{"/bin/sh", "-c", script}, log.string()};
}

TEST(ProcessPool, ReportsExitCodesSignalsAndWhatCouldNotStart) {
  const fs::path dir = temp_dir("bench_pool_exits");
  const std::vector<ProcessCommand> commands = {
      shell("echo out; echo err >&2; exit 0", dir / "0.log"),
      shell("exit 3", dir / "1.log"),
      shell("kill -9 $$", dir / "2.log"),
      {{(dir / "no_such_program").string()}, (dir / "3.log").string()},
  };
  std::vector<std::size_t> order;
  ProcessPool::Observer observer;
  observer.finished = [&](std::size_t i, const ProcessEnd&, std::size_t done, std::size_t) {
    order.push_back(i);
    EXPECT_EQ(done, order.size());
  };
  const std::vector<ProcessEnd> ends = ProcessPool({.max_running = 2}).run(commands, observer);
  ASSERT_EQ(ends.size(), 4u);
  EXPECT_TRUE(ends[0].started);
  EXPECT_EQ(ends[0].exit_code, 0);
  EXPECT_EQ(read_text(dir / "0.log"), "out\nerr\n");  // stdout and stderr, one log
  EXPECT_EQ(ends[1].exit_code, 3);
  EXPECT_EQ(ends[1].signal, 0);
  EXPECT_EQ(ends[2].exit_code, -1);
  EXPECT_EQ(ends[2].signal, 9);
  EXPECT_FALSE(ends[3].started);
  EXPECT_NE(ends[3].error.find("no_such_program"), std::string::npos) << ends[3].error;
  std::sort(order.begin(), order.end());
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3}));
}

TEST(ProcessPool, RunsAtMostTheGivenNumberAtATime) {
  const fs::path dir = temp_dir("bench_pool_parallel");
  const fs::path events = dir / "events";
  // Each child appends + when it starts and - when it ends; the running count never exceeds
  // the pool's limit, and with six children that each sleep it reaches it.
  std::vector<ProcessCommand> commands;
  for (int i = 0; i < 6; ++i) {
    commands.push_back(
        shell("echo + >> " + events.string() + "; sleep 0.3; echo - >> " + events.string(),
              dir / (std::to_string(i) + ".log")));
  }
  for (int limit : {1, 2}) {
    fs::remove(events);
    ProcessPool({.max_running = limit, .poll = std::chrono::milliseconds(5)}).run(commands);
    std::istringstream in(read_text(events));
    int now = 0, most = 0, starts = 0;
    for (std::string e; std::getline(in, e);) {
      now += e == "+" ? 1 : -1;
      starts += e == "+";
      most = std::max(most, now);
    }
    EXPECT_EQ(starts, 6) << limit;
    EXPECT_EQ(now, 0) << limit;
    EXPECT_EQ(most, limit);
  }
  EXPECT_THROW(ProcessPool({.max_running = 0}), InvalidArgument);
}

// ------------------------------------------------------------- the command

const std::string kTinyWorld = std::string(HARMEX_SOURCE_DIR) + "/tests/data/tiny_room.yaml";

TEST(CliBench, BadSetConfigOrPresetExitsTwoWithOneLineBeforeAnythingRuns) {
  const fs::path dir = temp_dir("bench_cli_bad");
  const std::vector<std::string> bad = {"--set omega", "--set =1",
                                        "--config " + (dir / "none.yaml").string(), "--set",
                                        "--preset no_such_preset"};
  for (const std::string& args : bad) {
    const CliRun r =
        harmex("bench --worlds " + kTinyWorld + " --out " + (dir / "b").string() + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << args << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir / "b" / "runs.csv")) << args;
  }
}

TEST(CliBench, NoRunTabulatesHandMadeRunFolders) {
  const fs::path dir = temp_dir("bench_cli_norun");
  const fs::path run = dir / "runs" / "tiny_room-harmonic-0";
  fs::create_directories(run);
  std::ofstream(run / "metrics.json")
      << R"({"termination": "complete", "path_length_m": 4.31, "scans": 9,
             "integration_ops": 2500000, "planning_ops": 1500000,
             "explored_surface_fraction": 0.995, "time_s": {"total": 0.5}})";
  const CliRun r = harmex("bench --no-run --worlds " + kTinyWorld +
                          " --planners harmonic --seeds 2 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;  // seed 1 is missing
  EXPECT_NE(r.output.find("tiny_room-harmonic-1 missing"), std::string::npos) << r.output;
  const std::string md = read_text(dir / "table.md");
  EXPECT_NE(md.find("## tiny_room (3d, 2 seeds)"), std::string::npos) << md;
  EXPECT_NE(md.find("| Path length (m) | 4.3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Explored (% of runs `complete`) | 100 (1/1) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Runs (ok / crashed / missing) | 1 / 0 / 1 |"), std::string::npos) << md;
  const std::string runs = read_text(dir / "runs.csv");
  EXPECT_NE(runs.find("\ntiny_room,harmonic,0,ok,,,,complete,,4.31,9,"), std::string::npos) << runs;
  EXPECT_NE(runs.find("\ntiny_room,harmonic,1,missing,"), std::string::npos) << runs;
}

}  // namespace
}  // namespace harmex::cli
