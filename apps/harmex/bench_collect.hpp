// `harmex bench --collect DIR`: the bench's tables from run folders that any machine wrote
// (the lines of `--emit-jobs`, run by GNU parallel or a Slurm array). Everything the tables
// need is read from the folders' metrics.json: world, mode, planner, seed and start.
#pragma once

#include <cstdint>
#include <string>

namespace harmex::cli {

/// Tabulates DIR/runs/*/metrics.json into DIR's runs.csv, table.md, table.csv and
/// ratios.csv, and draws the figures if `report`. Returns the exit status: 0, or 1 if a
/// folder held no readable metrics.json. Throws IoError if DIR/runs holds no run folder.
int collect_bench(const std::string& dir, std::uint64_t bootstrap_seed, bool report);

/// Runs scripts/plot_bench.py on a bench folder (a message, not an error, if it fails).
void draw_bench_report(const std::string& bench_dir);

}  // namespace harmex::cli
