// io::bench_tables on hand-made runs: statistics on known numbers, the status a run folder
// earns, and the exact runs.csv, table.md and table.csv of small benches. Also that the run
// folder writer writes exactly the keys metrics_keys lists.
#include "harmex/io/bench_tables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/io/metrics_keys.hpp"
#include "harmex/io/run_folder.hpp"
#include "test_files.hpp"

namespace harmex::io {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using harmex::testing::read_text;
using harmex::testing::temp_dir;

// A run that ran and exited 0 with these metrics, as read_run_metrics leaves it.
BenchRun ok_run(const std::string& world, const std::string& planner, int seed, Json metrics) {
  BenchRun r;
  r.world = world;
  r.planner = planner;
  r.seed = seed;
  r.exit = RunExit{true, 0, 0, 1.5};
  r.status = RunStatus::kOk;
  r.metrics = std::move(metrics);
  return r;
}

Json metrics(double path_m, int scans, double integration_ops, double planning_ops,
             const std::string& termination, double surface, double total_s) {
  return {{"termination", termination},
          {"path_length_m", path_m},
          {"scans", scans},
          {"integration_ops", integration_ops},
          {"planning_ops", planning_ops},
          {"explored_surface_fraction", surface},
          {"time_s", {{"total", total_s}}}};
}

// Two harmonic runs of paper_room: seed 0 complete, seed 1 stopped by the scan limit.
std::vector<BenchRun> two_runs() {
  return {ok_run("paper_room", "harmonic", 0, metrics(10, 5, 1e6, 2e6, "complete", 0.5, 1)),
          ok_run("paper_room", "harmonic", 1, metrics(12, 7, 3e6, 2e6, "max_scans", 0.7, 3))};
}

BenchTableSpec spec_of(const std::string& world, bool mode_2d, int seeds) {
  BenchTableSpec spec;
  spec.worlds = {{world, mode_2d}};
  spec.planners = {"harmonic"};
  spec.seeds = seeds;
  return spec;
}

const std::string kPreamble =
    "# harmex bench\n\n"
    "Each cell: mean ± sample std dev [min, max] over the seeds that ran. Explored: 100 x the "
    "fraction of runs that ended `complete` (no reachable frontier left). Ops as in the paper's "
    "Table I: integration ops are the cells the beams step through; planning ops are solver "
    "voxel updates (harmonic) or ray-cell visits plus A* expansions (frontier, "
    "nearest-frontier).\n";

TEST(BenchStats, KnownNumbers) {
  // 2 4 4 4 5 5 7 9: mean 5, squares about it sum to 32, sample variance 32 / 7.
  const Stats s = stats_of({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(32.0 / 7.0));
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
}

TEST(BenchStats, OneValueHasNoSpreadAndNoneHasNoNumbers) {
  const Stats one = stats_of({3.25});
  EXPECT_EQ(one.n, 1u);
  EXPECT_EQ(one.mean, 3.25);
  EXPECT_EQ(one.std, 0.0);
  EXPECT_EQ(one.min, 3.25);
  EXPECT_EQ(one.max, 3.25);
  const Stats none = stats_of({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.std));
  EXPECT_TRUE(std::isnan(none.min) && std::isnan(none.max));
}

TEST(BenchTables, MarkdownOfTwoHandMadeRunsBesideThePapersTableOne) {
  const std::string expected =
      kPreamble +
      "\n## paper_room (3d, 2 seeds)\n\n"
      "|  | harmonic | paper: frontier | paper: harmonic |\n"
      "|---|---|---|---|\n"
      "| Path length (m) | 11.0 ± 1.4 [10.0, 12.0] | 62.1 | 40.4 |\n"
      "| Scans taken | 6.0 ± 1.4 [5.0, 7.0] | 130 | 90 |\n"
      "| Integration ops (10^6) | 2.0 ± 1.4 [1.0, 3.0] | 25 | 18 |\n"
      "| Planning ops (10^6) | 2.0 ± 0.0 [2.0, 2.0] | 51 | 99 |\n"
      "| Explored (% of runs `complete`) | 50 (1/2) | 100 | 100 |\n"
      "| Surface coverage (%) | 60.0 ± 14.1 [50.0, 70.0] | - | - |\n"
      "| Wall time (s) | 2.00 ± 1.41 [1.00, 3.00] | - | - |\n"
      "| Runs (ok / crashed) | 2 / 0 | 1 | 1 |\n"
      "\nThe paper's columns are its Table I (Shade & Newman 2011, one run each): \"paper: "
      "harmonic\" is \"This Method\".\n";
  EXPECT_EQ(table_markdown(spec_of("paper_room", false, 2), two_runs()), expected);
}

TEST(BenchTables, AMetricMissingFromOneRunIsCountedOverTheOthers) {
  std::vector<BenchRun> runs = two_runs();
  runs[1].metrics.erase("path_length_m");
  runs[1].metrics["time_s"].erase("total");
  const std::string md = table_markdown(spec_of("paper_room", false, 2), runs);
  EXPECT_NE(md.find("| Path length (m) | 10.0 (n=1) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Wall time (s) | 1.00 (n=1) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Scans taken | 6.0 ± 1.4 [5.0, 7.0] |"), std::string::npos) << md;
  const std::string csv = table_csv(spec_of("paper_room", false, 2), runs);
  EXPECT_NE(csv.find("paper_room,harmonic,path_length_m,1,10,0,10,10\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("paper_room,harmonic,wall_time_s,1,1,0,1,1\n"), std::string::npos) << csv;
}

TEST(BenchTables, CsvHasOneRowPerMetricWithTenDigits) {
  const std::string expected =
      "world,planner,metric,n,mean,std,min,max\n"
      "paper_room,harmonic,path_length_m,2,11,1.414213562,10,12\n"
      "paper_room,harmonic,scans,2,6,1.414213562,5,7\n"
      "paper_room,harmonic,integration_ops_1e6,2,2,1.414213562,1,3\n"
      "paper_room,harmonic,planning_ops_1e6,2,2,0,2,2\n"
      "paper_room,harmonic,explored_percent,2,50,70.71067812,0,100\n"
      "paper_room,harmonic,surface_coverage_percent,2,60,14.14213562,50,70\n"
      "paper_room,harmonic,wall_time_s,2,2,1.414213562,1,3\n";
  EXPECT_EQ(table_csv(spec_of("paper_room", false, 2), two_runs()), expected);
}

TEST(BenchTables, NoPaperColumnsForATwoDimensionalRunOrAnotherWorld) {
  std::vector<BenchRun> runs = two_runs();
  const std::string flat = table_markdown(spec_of("paper_room", true, 2), runs);
  EXPECT_NE(flat.find("## paper_room (2d, 2 seeds)\n\n|  | harmonic |\n|---|---|\n"),
            std::string::npos)
      << flat;
  EXPECT_EQ(flat.find("62.1"), std::string::npos);
  for (BenchRun& r : runs) r.world = "office";
  const std::string office = table_markdown(spec_of("office", false, 2), runs);
  EXPECT_EQ(office.find("paper:"), std::string::npos) << office;
  EXPECT_EQ(office.find("The paper's columns"), std::string::npos);
}

TEST(BenchTables, CrashedAndMissingRunsAreCountedNotAveraged) {
  std::vector<BenchRun> runs = two_runs();
  BenchRun crashed;
  crashed.world = "paper_room";
  crashed.planner = "harmonic";
  crashed.seed = 2;
  crashed.exit = RunExit{true, 2, 0, 0.1};
  crashed.status = RunStatus::kCrashed;
  BenchRun missing = crashed;
  missing.seed = 3;
  missing.exit.reset();
  missing.status = RunStatus::kMissing;
  runs.push_back(crashed);
  runs.push_back(missing);
  BenchTableSpec spec = spec_of("paper_room", false, 4);
  spec.count_missing = true;
  const std::string md = table_markdown(spec, runs);
  // Explored counts the crashed run as not complete; the missing one not at all.
  EXPECT_NE(md.find("| Explored (% of runs `complete`) | 33 (1/3) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Path length (m) | 11.0 ± 1.4 [10.0, 12.0] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Runs (ok / crashed / missing) | 2 / 1 / 1 | 1 | 1 |"), std::string::npos)
      << md;
}

TEST(BenchTables, SmallOpsKeepThreeSignificantDigits) {
  std::vector<BenchRun> runs = two_runs();
  runs[0].metrics["planning_ops"] = 964;
  runs[1].metrics["planning_ops"] = 964;
  const std::string md = table_markdown(spec_of("paper_room", false, 2), runs);
  EXPECT_NE(md.find("| Planning ops (10^6) | 0.000964 ± 0.000000 [0.000964, 0.000964] |"),
            std::string::npos)
      << md;
}

TEST(BenchTables, RunsCsvLeadsWithTheKnownColumnsThenTheRestInFileOrder) {
  std::vector<BenchRun> runs = two_runs();
  runs[0].metrics["world"] = "ignored: the bench names the run";
  runs[0].metrics["note"] = "a, \"quoted\" note";
  runs[0].metrics["bounds"] = {{"min", {0, 0.5, 0}}};
  BenchRun never;
  never.world = "paper_room";
  never.planner = "harmonic";
  never.seed = 2;
  runs.push_back(never);
  const std::string csv = runs_csv(runs);
  const std::string header =
      "world,planner,seed,status,exit_code,bench_wall_s,start_x,start_y,start_z,start_yaw_deg,"
      "start_pitch_deg,mode,termination,termination_message,"
      "path_length_m,scans,integration_ops,planning_ops,explored_surface_fraction,"
      "explored_volume_fraction,frontier_cells_left,unreachable_frontier_cells,fallbacks,replans,"
      "resolution_m,time_s_sense,time_s_integrate,time_s_grid,time_s_solve,time_s_plan,"
      "time_s_total,note,bounds_min_0,bounds_min_1,bounds_min_2\n";
  ASSERT_EQ(csv.substr(0, header.size()), header);
  std::istringstream rows(csv.substr(header.size()));
  std::string first, second, third;
  std::getline(rows, first);
  std::getline(rows, second);
  std::getline(rows, third);
  EXPECT_EQ(
      first,
      "paper_room,harmonic,0,ok,0,1.500,,,,,,,complete,,10,5,1000000,2000000,0.5,,,,,,,,,,,,1,"
      "\"a, \"\"quoted\"\" note\",0,0.5,0");
  EXPECT_EQ(second,
            "paper_room,harmonic,1,ok,0,1.500,,,,,,,max_scans,,12,7,3000000,2000000,0.7,,,,,,,"
            ",,,,,3,,,,");
  // Nothing ran for it: no exit code, no wall time, no metrics.
  EXPECT_EQ(third, "paper_room,harmonic,2,missing,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,");
}

TEST(BenchTables, WritesTheThreeFilesOrSaysWhichItCouldNot) {
  const fs::path dir = temp_dir("bench_tables_write");
  const BenchTableSpec spec = spec_of("paper_room", false, 2);
  const std::string md = write_bench_tables(dir, spec, two_runs());
  EXPECT_EQ(read_text(dir / "table.md"), md);
  EXPECT_EQ(read_text(dir / "table.csv"), table_csv(spec, two_runs()));
  EXPECT_EQ(read_text(dir / "runs.csv"), runs_csv(two_runs()));
  try {
    write_bench_tables(dir / "no" / "such" / "folder", spec, two_runs());
    FAIL() << "expected an IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("runs.csv"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------- a run folder's status

struct ReadCase {
  std::string metrics_json;  // empty: no metrics.json
  std::optional<RunExit> exit;
  RunStatus status;
  std::string why;  // a part of the reason, for a run that is not ok
};

TEST(BenchRunFolder, StatusFromTheMetricsAndHowTheProcessEnded) {
  const std::string good = R"({"termination": "complete", "scans": 3})";
  const std::vector<ReadCase> cases = {
      {good, RunExit{true, 0, 0, 1.0}, RunStatus::kOk, ""},
      {good, std::nullopt, RunStatus::kOk, ""},
      {good, RunExit{true, 3, 0, 1.0}, RunStatus::kCrashed, "exit 3, see LOG"},
      {good, RunExit{true, -1, 9, 1.0}, RunStatus::kCrashed, "killed by signal 9, see LOG"},
      {"", std::nullopt, RunStatus::kMissing, "metrics.json: no such file"},
      {"", RunExit{true, 0, 0, 1.0}, RunStatus::kCrashed, "exit 0 but no metrics.json, see LOG"},
      {"", RunExit{true, 2, 0, 1.0}, RunStatus::kCrashed, "exit 2, see LOG"},
      {"{broken", RunExit{true, 0, 0, 1.0}, RunStatus::kCrashed, "metrics.json: unreadable ("},
      {"[1, 2]", std::nullopt, RunStatus::kCrashed, "unreadable (not a JSON object)"},
  };
  const fs::path root = temp_dir("bench_tables_status");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const ReadCase& c = cases[i];
    SCOPED_TRACE("case " + std::to_string(i));
    const fs::path dir = root / std::to_string(i);
    fs::create_directories(dir);
    if (!c.metrics_json.empty()) std::ofstream(dir / "metrics.json") << c.metrics_json;
    BenchRun run;
    run.exit = c.exit;
    read_run_metrics(dir, "LOG", run);
    EXPECT_EQ(run.status, c.status) << to_string(run.status) << ": " << run.why;
    if (c.why.empty()) {
      EXPECT_EQ(run.why, "");
    } else {
      EXPECT_NE(run.why.find(c.why), std::string::npos) << run.why;
    }
    // Only a readable JSON object is kept, also for a crashed run.
    EXPECT_EQ(run.metrics.is_object(), c.metrics_json == good);
  }
}

// ------------------------------------------------------------- one list of keys

std::string dotted(const MetricsKey& k) {
  return k.parent.empty() ? std::string(k.name) : std::string(k.parent) + "." + std::string(k.name);
}

TEST(MetricsKeys, TheRunFolderWriterWritesExactlyTheListedKeys) {
  const explore::ExplorationResult result;
  const nlohmann::json m = metrics_json(RunInfo{}, result);
  std::set<std::string> written;
  for (auto it = m.begin(); it != m.end(); ++it) {
    if (!it.value().is_object()) {
      written.insert(it.key());
      continue;
    }
    for (auto sub = it.value().begin(); sub != it.value().end(); ++sub) {
      written.insert(it.key() + "." + sub.key());
    }
  }
  std::set<std::string> listed;
  for (const MetricsKey& k : metrics_keys::kAll) {
    EXPECT_TRUE(listed.insert(dotted(k)).second) << dotted(k) << " is listed twice";
  }
  EXPECT_EQ(written, listed);
  for (const MetricsKey& k : metrics_keys::kRunsCsvLeading) {
    EXPECT_TRUE(listed.count(dotted(k))) << k.column() << " leads runs.csv but is not written";
  }
  EXPECT_EQ(metrics_keys::kTimeTotal.column(), "time_s_total");
  EXPECT_EQ(metrics_keys::kScans.column(), "scans");
}

}  // namespace
}  // namespace harmex::io
