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

const ExploreRun kRun{"/w/tiny.yaml", "frontier", 3, "/b/runs/tiny-frontier-3", std::nullopt};

TEST(BenchCommandLine, TheRunsOwnArgumentsOnly) {
  const std::vector<std::string> expected = {
      "/bin/harmex", "explore", "--world", "/w/tiny.yaml", "--planner",
      "frontier",    "--seed",  "3",       "--out",        "/b/runs/tiny-frontier-3",
      "--quiet"};
  EXPECT_EQ(explore_command_line("/bin/harmex", kRun, ExploreSettings{}), expected);
}

TEST(BenchCommandLine, ConfigAndEverySetComeLastVerbatimAndInOrder) {
  ExploreSettings s;
  s.max_scans = 40;
  s.mode_2d = true;
  s.config = "rel/settings.yaml";
  s.sets = {"solver.omega=1.9", "camera.hfov_deg=90", "solver.omega=1.5", "note=a b=c"};
  // The run's own arguments (checked above), then the forwarded ones.
  std::vector<std::string> expected = explore_command_line("/bin/harmex", kRun, {});
  for (const char* a :
       {"--max-scans", "40", "--2d", "--config", "rel/settings.yaml", "--set", "solver.omega=1.9",
        "--set", "camera.hfov_deg=90", "--set", "solver.omega=1.5", "--set", "note=a b=c"}) {
    expected.push_back(a);
  }
  EXPECT_EQ(explore_command_line("/bin/harmex", kRun, s), expected);
}

TEST(BenchCommandLine, AStartComesRightAfterTheRunsOwnArgumentsAndReadsBackExactly) {
  ExploreRun run = kRun;
  sim::StartPose start;
  start.position = Eigen::Vector3d(1.1, 0.1 + 0.2, -2.5);  // 0.30000000000000004
  start.yaw_deg = 123.45;
  run.start = start;
  std::vector<std::string> expected = explore_command_line("/bin/harmex", kRun, {});
  for (const char* a :
       {"--start", "1.1", "0.30000000000000004", "-2.5", "--yaw", "123.45", "--pitch", "0"}) {
    expected.push_back(a);
  }
  EXPECT_EQ(explore_command_line("/bin/harmex", run, {}), expected);
  EXPECT_EQ(std::stod(exact_number(0.1 + 0.2)), 0.1 + 0.2);
}

TEST(BenchCommandLine, ShellLinesQuoteWhatTheShellWouldSplitOrExpand) {
  EXPECT_EQ(shell_quote("/a/b-c_d.yaml"), "/a/b-c_d.yaml");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("$HOME"), "'$HOME'");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_line({"/bin/harmex", "--set", "note=a b"}, "/l og"),
            "/bin/harmex --set 'note=a b' > '/l og' 2>&1");
  // The shell reads the quoted words back as they were.
  const fs::path dir = temp_dir("bench_shell_line");
  const std::string line =
      shell_line({"/usr/bin/printf", "%s|", "it's", "a b", "$HOME"}, (dir / "out").string());
  ASSERT_EQ(std::system(line.c_str()), 0);
  EXPECT_EQ(read_text(dir / "out"), "it's|a b|$HOME|");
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

TEST(CliBench, BadSetOrConfigExitsTwoWithOneLineBeforeAnythingRuns) {
  const fs::path dir = temp_dir("bench_cli_bad");
  const std::vector<std::string> bad = {"--set omega", "--set =1",
                                        "--config " + (dir / "none.yaml").string(), "--set"};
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
  EXPECT_NE(runs.find("\ntiny_room,harmonic,0,ok,,,,,,,,,complete,,4.31,9,"), std::string::npos)
      << runs;
  EXPECT_NE(runs.find("\ntiny_room,harmonic,1,missing,"), std::string::npos) << runs;
}

// The lines of a CSV file from the header on, each cut to its first `fields` fields.
std::vector<std::string> csv_head(const fs::path& file, std::size_t fields) {
  std::vector<std::string> out;
  std::istringstream in(read_text(file));
  for (std::string line; std::getline(in, line);) {
    std::size_t at = 0;
    for (std::size_t f = 0; f < fields && at != std::string::npos; ++f) at = line.find(',', at + 1);
    out.push_back(line.substr(0, at));
  }
  return out;
}

// --starts K: the runs start from K drawn poses, the same for both planners, so the table
// pairs them; the same bench written as job lines, run by GNU parallel and collected, gives
// the same runs and ratios.
TEST(CliBench, StartsPairThePlannersAndEmittedJobsCollectToTheSameTables) {
  const fs::path dir = temp_dir("bench_cli_starts");
  const std::string bench = "bench --worlds " + kTinyWorld +
                            " --planners harmonic,nearest-frontier --starts 2 --jobs 2 --seed 5";
  const CliRun ran = harmex(bench + " --out " + (dir / "ran").string());
  ASSERT_EQ(ran.exit_code, 0) << ran.output;
  EXPECT_NE(ran.output.find("4 runs (1 world x 2 planners x 2 starts x 1 seed)"), std::string::npos)
      << ran.output;
  const std::string md = read_text(dir / "ran" / "table.md");
  EXPECT_NE(md.find("## tiny_room (3d, 2 starts x 1 seed)"), std::string::npos) << md;
  EXPECT_NE(md.find("| tiny_room | harmonic / nearest-frontier | path_length_m | 2 |"),
            std::string::npos)
      << md;

  const fs::path jobs = dir / "jobs.txt";
  const CliRun emitted =
      harmex(bench + " --out " + (dir / "emitted").string() + " --emit-jobs " + jobs.string());
  ASSERT_EQ(emitted.exit_code, 0) << emitted.output;
  EXPECT_NE(read_text(jobs.string() + ".sbatch").find("#SBATCH --array=1-4\n"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "emitted" / "runs.csv"));  // nothing ran
  ASSERT_EQ(std::system(("parallel --will-cite --jobs 2 < " + jobs.string()).c_str()), 0)
      << "GNU parallel (scripts/install-deps installs it)";
  const CliRun collected = harmex("bench --collect " + (dir / "emitted").string() + " --seed 5");
  ASSERT_EQ(collected.exit_code, 0) << collected.output;

  // world, planner, seed, status; then (past exit code and wall time) the start and the
  // metrics up to the path length and scans: the same runs.
  const auto a = csv_head(dir / "ran" / "runs.csv", 16);
  const auto b = csv_head(dir / "emitted" / "runs.csv", 16);
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a[0], b[0]);  // the header
  for (std::size_t i = 1; i < a.size(); ++i) {
    EXPECT_EQ(a[i].substr(0, a[i].find(",ok,")), b[i].substr(0, b[i].find(",ok,")));
    EXPECT_EQ(a[i].substr(a[i].find(",3d,")), b[i].substr(b[i].find(",3d,")));
  }
  EXPECT_EQ(read_text(dir / "ran" / "ratios.csv"), read_text(dir / "emitted" / "ratios.csv"));

  // A start clearance no cell of the world meets is an error before anything runs.
  const CliRun bad = harmex(bench + " --start-clearance 5 --out " + (dir / "bad").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--starts: world 'tiny_room'"), std::string::npos) << bad.output;
  EXPECT_EQ(count_lines(bad.output), 1) << bad.output;
}

// --resume runs only what the bench folder lacks: a run folder removed, or one whose run
// SIGINT stopped; the finished runs are kept as they are.
TEST(CliBench, ResumeRunsOnlyTheMissingAndInterruptedRuns) {
  const fs::path dir = temp_dir("bench_cli_resume");
  const std::string bench = "bench --worlds " + kTinyWorld +
                            " --planners harmonic,nearest-frontier --starts 2 --jobs 2 --out " +
                            dir.string();
  ASSERT_EQ(harmex(bench).exit_code, 0);
  const fs::path runs = dir / "runs";
  const fs::path kept = runs / "tiny_room-harmonic-start0-0" / "metrics.json";
  const std::string kept_text = read_text(kept);
  fs::remove_all(runs / "tiny_room-harmonic-start1-0");
  // A run stopped by SIGINT wrote its folder with termination `interrupted`.
  const fs::path stopped = runs / "tiny_room-nearest-frontier-start0-0" / "metrics.json";
  std::string text = read_text(stopped);
  const std::string complete = "\"termination\": \"complete\"";
  ASSERT_NE(text.find(complete), std::string::npos) << text;
  text.replace(text.find(complete), complete.size(), "\"termination\": \"interrupted\"");
  std::ofstream(stopped) << text;
  const CliRun resumed = harmex(bench + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming: 2 to run"), std::string::npos) << resumed.output;
  EXPECT_EQ(read_text(kept), kept_text);  // not run again
  EXPECT_NE(read_text(stopped).find(complete), std::string::npos);
  const std::string md = read_text(dir / "table.md");
  EXPECT_NE(md.find("| Runs (ok / crashed) | 2 / 0 | 2 / 0 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace harmex::cli
