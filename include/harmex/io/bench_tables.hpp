// The tables of a bench folder (`harmex bench`, the paper's section VII-A): each run's
// metrics.json read back, statistics over seeds, and the files
//
//   runs.csv   one row per run: world, planner, seed, status, exit code, wall time, then
//              every metric of metrics.json flattened (time_s.sense -> time_s_sense)
//   table.md   Table I's rows per world, one column per planner, mean +- std dev [min, max]
//              over seeds; beside paper_room the paper's own Table I
//   table.csv  the same numbers, one row per world x planner x metric
//   ratios.csv the planners' paired ratios (bench_ratios.hpp), also at table.md's end
//
// Nothing here starts a process: the bench runs them and hands over how each ended.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "harmex/io/metrics_keys.hpp"

namespace harmex::io {

/// A run's standing in the tables: ok (its metrics count), crashed (it ran but left no
/// readable metrics.json, or exited non-zero) or missing (nothing ran and no folder is there).
enum class RunStatus { kOk, kCrashed, kMissing };

const char* to_string(RunStatus status);

/// How a run's process ended.
struct RunExit {
  bool started = true;  ///< false: it could not be started (runs.csv shows no wall time)
  int exit_code = -1;   ///< -1: it did not exit normally
  int signal = 0;       ///< the signal that ended it, 0 if none
  double wall_s = 0.0;
};

/// "exit 3" or "killed by signal 9".
std::string describe(const RunExit& exit);

/// One run of a bench as the tables see it.
struct BenchRun {
  std::string world;  ///< the world's name (BenchWorld::name)
  std::string planner;
  int seed = 0;
  std::optional<RunExit> exit;  ///< unset: no process ran (tabulating earlier run folders)
  RunStatus status = RunStatus::kMissing;
  nlohmann::ordered_json metrics;  ///< metrics.json, a JSON object; null if none was read
  std::string why;                 ///< for a run that is not ok: what went wrong
};

/// Reads run_dir/metrics.json into run.metrics and sets run.status and run.why from it and
/// run.exit: ok if it reads as a JSON object and the process exited 0 (or none ran),
/// crashed if it is unreadable, missing after a process ran, or the process failed; missing
/// if no process ran and there is none. `log` (the run's output) is named in the reason.
void read_run_metrics(const std::filesystem::path& run_dir, const std::string& log, BenchRun& run);

/// The number at `key` in a run's metrics (nested keys: time_s.total), if there is one.
std::optional<double> metric_number(const nlohmann::ordered_json& metrics, const MetricsKey& key);

/// True if the run is ok and its termination is `complete`.
bool ended_complete(const BenchRun& run);

/// Sample statistics of one metric over seeds; n == 0 leaves the rest NaN.
struct Stats {
  std::size_t n = 0;
  double mean = NAN;
  double std = NAN;  ///< the sample standard deviation (n - 1); 0 for one value
  double min = NAN;
  double max = NAN;
};

Stats stats_of(const std::vector<double>& values);

/// A world of the bench, in the order the tables list them.
struct BenchWorld {
  std::string name;
  bool mode_2d = false;  ///< explored in its start plane (its world file or --2d says so)
};

/// What the tables are of: the bench's worlds, planners (one column each) and seeds.
struct BenchTableSpec {
  std::vector<BenchWorld> worlds;
  std::vector<std::string> planners;
  int seeds = 0;
  int starts = 0;                    ///< start poses drawn per world; 0: the world's own start
  bool count_missing = false;        ///< a "missing" count per planner (tabulating old folders)
  std::uint64_t bootstrap_seed = 0;  ///< the paired ratios' bootstrap (bench_ratios.hpp)
};

/// runs.csv's content, one row per run in the order given.
std::string runs_csv(const std::vector<BenchRun>& runs);

/// table.md's content: Table I per world.
std::string table_markdown(const BenchTableSpec& spec, const std::vector<BenchRun>& runs);

/// table.csv's content: world, planner, metric, n, mean, std, min, max.
std::string table_csv(const BenchTableSpec& spec, const std::vector<BenchRun>& runs);

/// Writes runs.csv, table.md (with the paired ratios), table.csv and ratios.csv into dir. Throws
/// IoError naming the file it failed on. Returns table.md's content (the bench prints it).
std::string write_bench_tables(const std::filesystem::path& dir, const BenchTableSpec& spec,
                               const std::vector<BenchRun>& runs);

}  // namespace harmex::io
