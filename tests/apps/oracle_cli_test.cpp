// `harmex oracle` as a user runs it: the JSON it prints, the summary, and one-line errors
// with exit code 2 for bad flags and files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"
#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;
using harmex::testing::CliRun;
using harmex::testing::count_lines;
using harmex::testing::harmex;

/// The straight closed corridor of tests/oracle (inside 2.2 x 0.6 x 0.6 m), as a world file.
std::string corridor_file(const fs::path& dir) {
  const fs::path path = dir / "corridor.yaml";
  std::ofstream(path) << R"(name: corridor
resolution_m: 0.2
bounds: {min: [0, 0, 0], max: [2.6, 1.0, 1.0]}
solids:
  - box: {min: [0, 0, 0], max: [2.6, 1.0, 0.2]}
  - box: {min: [0, 0, 0.8], max: [2.6, 1.0, 1.0]}
  - box: {min: [0, 0, 0], max: [2.6, 0.2, 1.0]}
  - box: {min: [0, 0.8, 0], max: [2.6, 1.0, 1.0]}
  - box: {min: [0, 0, 0], max: [0.2, 1.0, 1.0]}
  - box: {min: [2.4, 0, 0], max: [2.6, 1.0, 1.0]}
start: {position: [0.5, 0.5, 0.5], yaw_deg: 90, pitch_deg: 0}
)";
  return path.string();
}

TEST(OracleCli, JsonHasEveryFieldAndTheTourInOrder) {
  const fs::path dir = harmex::testing::temp_dir("oracle_cli_json");
  const std::string world = corridor_file(dir);
  const CliRun r = harmex("oracle --world " + world + " --view-spacing 1.6 --no-start-scan --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  for (const char* key : {"world", "start", "candidates", "surface_cells", "unobservable_cells",
                          "views", "lp_bound_views", "ilp_status", "ilp_gap", "tour_length_m",
                          "tour_lower_bound_m", "tour", "time_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["world"], "corridor");
  EXPECT_EQ(j["candidates"], 72);
  EXPECT_EQ(j["surface_cells"], 150);
  EXPECT_EQ(j["unobservable_cells"], 0);
  EXPECT_EQ(j["views"], 2);
  EXPECT_EQ(j["ilp_status"], "optimal");
  EXPECT_EQ(j["ilp_gap"], 0.0);
  EXPECT_LE(j["lp_bound_views"].get<double>(), 2.0 + 1e-9);
  EXPECT_NEAR(j["tour_length_m"].get<double>(), 1.6, 1e-9);
  ASSERT_EQ(j["tour"].size(), 2u);
  for (const char* key : {"x", "y", "z", "yaw", "pitch"}) EXPECT_TRUE(j["tour"][0].contains(key));
  EXPECT_NEAR(j["tour"][0]["x"].get<double>(), 0.5, 1e-9);  // from the start's end first
  EXPECT_NEAR(j["tour"][1]["x"].get<double>(), 2.1, 1e-9);
  EXPECT_GE(j["time_s"].get<double>(), 0.0);
  // The same command, the same views and tour (timings aside).
  const nlohmann::json again = nlohmann::json::parse(
      harmex("oracle --world " + world + " --view-spacing 1.6 --no-start-scan --json").output);
  EXPECT_EQ(again["tour"], j["tour"]);
  fs::remove_all(dir);
}

TEST(OracleCli, TheSummaryNamesTheCountsAndBounds) {
  const fs::path dir = harmex::testing::temp_dir("oracle_cli_summary");
  const CliRun r = harmex("oracle --world " + corridor_file(dir) + " --view-spacing 1.6");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* word : {"candidates", "unobservable", "LP bound", "tour", "lower bound"}) {
    EXPECT_NE(r.output.find(word), std::string::npos) << word << " in\n" << r.output;
  }
  fs::remove_all(dir);
}

TEST(OracleCli, BadFlagsAndFilesExitTwoWithOneLineNamingThem) {
  const fs::path dir = harmex::testing::temp_dir("oracle_cli_bad");
  const std::string world = corridor_file(dir);
  const std::pair<std::string, std::string> cases[] = {
      {"oracle", "--world"},
      {"oracle --world " + (dir / "nope.yaml").string(), "nope.yaml"},
      {"oracle --world " + world + " --coverage 1.5", "--coverage"},
      {"oracle --world " + world + " --coverage 0", "--coverage"},
      {"oracle --world " + world + " --view-spacing 0", "--view-spacing"},
      {"oracle --world " + world + " --time-limit 0", "--time-limit"},
      {"oracle --world " + world + " --lp-time-limit 0", "--lp-time-limit"},
      {"oracle --world " + world + " --ray-stride 0", "--ray-stride"},
      {"oracle --world " + world + " --pitch 120", "--pitch"},
      {"oracle --world " + world + " --start 9 9 9", "--start"},
      {"oracle --world " + world + " --start 0.1 0.1 0.1", "--start"},
      {"oracle --world " + world + " --no-such-flag", "--no-such-flag"},
  };
  for (const auto& [args, named] : cases) {
    const CliRun r = harmex(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << args << ": " << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << args << ": " << r.output;
  }
  fs::remove_all(dir);
}

}  // namespace
