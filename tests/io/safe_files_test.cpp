// Files that are whole or absent (io/atomic_file.hpp): a commit replaces the file, a write
// abandoned before its commit leaves the old one, and a process killed with SIGKILL at any
// moment while it writes run folders leaves only complete files, and a metrics.json only
// beside the other files of its own run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/io/atomic_file.hpp"
#include "harmex/io/run_folder.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "test_files.hpp"

namespace harmex::io {
namespace {

namespace fs = std::filesystem;
using harmex::testing::read_text;
using harmex::testing::temp_dir;

// Files in dir whose name starts with '.': the temporary files of unfinished writes.
std::vector<std::string> hidden_files(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string()[0] == '.') out.push_back(e.path().filename().string());
  }
  return out;
}

TEST(AtomicFile, CommitReplacesAndAnAbandonedWriteLeavesTheOldFile) {
  const fs::path dir = temp_dir("atomic_file");
  const fs::path f = dir / "table.md";
  write_file_atomically(f, "one\n");
  EXPECT_EQ(read_text(f), "one\n");
  write_file_atomically(f, "two\n");
  EXPECT_EQ(read_text(f), "two\n");
  try {
    AtomicFile file(f);
    file.stream() << "half of thr";
    throw std::runtime_error("the writer fails before its commit");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read_text(f), "two\n");
  EXPECT_TRUE(hidden_files(dir).empty());
  // The temporary file keeps the target's extension (OctoMap picks its format by it).
  AtomicFile bt(dir / "map.bt");
  EXPECT_EQ(bt.temp_path().extension(), ".bt");
  EXPECT_THROW(write_file_atomically(dir / "no_such_folder" / "x", "x"), IoError);
}

// A run's result with a map big enough that writing the folder takes milliseconds, and a
// path and trace whose rows all carry the run's number, so a file from another write shows.
explore::ExplorationResult result_of(int run) {
  explore::ExplorationResult r;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 4000; ++i) {
    points.emplace_back(4.0 + 0.01 * (i % 200), -2.0 + 0.02 * (i / 200), 0.5 * (run % 3));
  }
  r.map.integrate_cloud(points, Eigen::Vector3d::Zero(), 10.0);
  for (int i = 0; i < 2000; ++i) {
    explore::PathPose p;
    p.position = Eigen::Vector3d(run, i, 0);
    r.path.push_back(p);
    explore::TraceRow t;
    t.scan = run;
    r.trace.push_back(t);
  }
  r.scans = run;
  return r;
}

// Every file of the folder that exists is complete; a metrics.json names the run that the
// path and trace beside it come from.
void expect_consistent(const fs::path& dir) {
  for (const char* csv : {"path.csv", "trace.csv", "cloud.ply"}) {
    if (!fs::exists(dir / csv)) continue;
    const std::string text = read_text(dir / csv);
    ASSERT_FALSE(text.empty()) << csv;
    EXPECT_EQ(text.back(), '\n') << csv << " is cut short";
  }
  if (fs::exists(dir / "map.bt")) {
    EXPECT_NO_THROW(map::OccupancyMap::load((dir / "map.bt").string()));
  }
  if (!fs::exists(dir / "metrics.json")) return;
  const auto m = nlohmann::json::parse(read_text(dir / "metrics.json"));
  const int run = m.at("scans").get<int>();
  std::istringstream path(read_text(dir / "path.csv"));
  std::string line;
  std::getline(path, line);  // header
  int rows = 0;
  while (std::getline(path, line)) {
    ASSERT_EQ(std::stoi(line.substr(0, line.find(','))), run) << "path.csv of another run";
    ++rows;
  }
  EXPECT_EQ(rows, 2000);
}

TEST(SafeFiles, ARunFolderWriterKilledAtAnyMomentLeavesOnlyCompleteFiles) {
  const fs::path dir = temp_dir("safe_files_kill");
  const fs::path run_dir = dir / "run";
  write_run_folder(run_dir.string(), RunInfo{}, result_of(1));
  for (int trial = 0; trial < 12; ++trial) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      // Rewrite the folder until killed, each time from another run.
      for (int run = 2;; ++run) write_run_folder(run_dir.string(), RunInfo{}, result_of(run));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5 + 7 * trial));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer ended on its own";
    expect_consistent(run_dir);
  }
  // The next write clears what the killed ones left behind.
  write_run_folder(run_dir.string(), RunInfo{}, result_of(1));
  EXPECT_TRUE(hidden_files(run_dir).empty());
  expect_consistent(run_dir);
}

}  // namespace
}  // namespace harmex::io
