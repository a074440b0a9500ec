// `harmex view` as a user meets it: the page of a run, one line and exit 2 for a folder it
// cannot draw, and the bench report's overlay page per world.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"
#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;
using harmex::testing::CliRun;
using harmex::testing::count_lines;
using harmex::testing::harmex;
using harmex::testing::read_text;
using harmex::testing::temp_dir;

const std::string kTinyWorld = std::string(HARMEX_SOURCE_DIR) + "/tests/data/tiny_room.yaml";

// The runs the page carries (its #harmex-data element).
nlohmann::json page_runs(const fs::path& page) {
  const std::string text = read_text(page);
  const std::string open = "<script id=\"harmex-data\" type=\"application/json\">\n";
  const std::size_t from = text.find(open);
  const std::size_t to = text.find("\n</script>", from);
  if (from == std::string::npos || to == std::string::npos) return {};
  return nlohmann::json::parse(text.substr(from + open.size(), to - from - open.size()))["runs"];
}

nlohmann::json metrics_without_time(const fs::path& dir) {
  nlohmann::json m = nlohmann::json::parse(read_text(dir / "metrics.json"));
  m.erase("time_s");
  return m;
}

TEST(CliView, AFolderThatIsNoRunExitsTwoWithOneLineNamingItsMetrics) {
  const fs::path dir = temp_dir("view_cli_none");
  const CliRun r = harmex("view " + (dir / "nope").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find((dir / "nope" / "metrics.json").string()), std::string::npos) << r.output;
  const CliRun none = harmex("view");
  EXPECT_EQ(none.exit_code, 2) << none.output;
}

TEST(CliView, WritesTheRunsPageAndARunThatRecordedNoScansSaysSo) {
  const fs::path dir = temp_dir("view_cli");
  const std::string explore = "explore --world " + kTinyWorld + " --max-scans 6 --quiet --out ";
  ASSERT_EQ(harmex(explore + (dir / "on").string()).exit_code, 0);
  const CliRun off =
      harmex(explore + (dir / "off").string() + " --set explorer.record_scans=false");
  ASSERT_EQ(off.exit_code, 0) << off.output;
  EXPECT_TRUE(fs::exists(dir / "on" / "scans.bin"));
  EXPECT_FALSE(fs::exists(dir / "off" / "scans.bin"));
  EXPECT_EQ(metrics_without_time(dir / "on"), metrics_without_time(dir / "off"));
  EXPECT_NE(read_text(dir / "off" / "config.yaml").find("record_scans: false"), std::string::npos);

  const CliRun view = harmex("view " + (dir / "on").string());
  ASSERT_EQ(view.exit_code, 0) << view.output;
  EXPECT_NE(view.output.find("wrote " + (dir / "on" / "view.html").string()), std::string::npos)
      << view.output;
  const nlohmann::json runs = page_runs(dir / "on" / "view.html");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["metrics"]["scans"], 6);

  const CliRun bad = harmex("view " + (dir / "off").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_EQ(count_lines(bad.output), 1) << bad.output;
  EXPECT_NE(bad.output.find((dir / "off" / "scans.bin").string()), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "off" / "view.html"));
}

TEST(CliView, BenchReportWritesOnePagePerWorldWithTheFirstRunOfEveryPlanner) {
  const fs::path dir = temp_dir("view_cli_bench");
  const CliRun r = harmex("bench --worlds " + kTinyWorld +
                          " --planners nearest-frontier,harmonic --seeds 2 --max-scans 4 "
                          "--jobs 2 --report --out " +
                          dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("wrote " + (dir / "view_tiny_room.html").string()), std::string::npos)
      << r.output;
  const nlohmann::json runs = page_runs(dir / "view_tiny_room.html");
  ASSERT_EQ(runs.size(), 2u);
  // In the tool's order of planners, each its first seed.
  EXPECT_EQ(runs[0]["name"], "tiny_room-harmonic-0");
  EXPECT_EQ(runs[1]["name"], "tiny_room-nearest-frontier-0");
  EXPECT_EQ(runs[1]["metrics"]["planner"], "nearest-frontier");
}

}  // namespace
