// The `harmex explore` command line of one bench run: what `harmex bench` spawns for each
// world x planner x seed. A pure function, so tests check the lines without running them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "harmex/sim/world_spec.hpp"

namespace harmex::cli {

/// What the bench passes to every explore run, besides the run's own world, planner, seed
/// and folder.
struct ExploreSettings {
  int max_scans = 0;              ///< --max-scans; 0: explore's default
  bool mode_2d = false;           ///< --2d
  std::string preset;             ///< --preset NAME or FILE, verbatim; empty: none
  std::string config;             ///< --config FILE, verbatim; empty: none
  std::vector<std::string> sets;  ///< one --set KEY=VALUE each, verbatim, in this order

  /// Throws InvalidArgument (exit 2, before anything runs) for a --set value that is not
  /// KEY=VALUE with a non-empty KEY.
  void validate() const;
};

/// One run of the bench.
struct ExploreRun {
  std::string world_file;
  std::string planner;
  int seed = 0;
  std::string out_dir;
  std::optional<sim::StartPose> start;  ///< unset: the world's own start
};

/// argv of the run: exe explore --world ... --quiet, then --start X Y Z --yaw D --pitch D
/// if the run has a start (numbers that read back to the same doubles), then --max-scans
/// and --2d if set, then --preset, --config FILE and the --set values last, in the order
/// explore applies them.
std::vector<std::string> explore_command_line(const std::string& exe, const ExploreRun& run,
                                              const ExploreSettings& settings);

/// The shortest text that reads back to exactly v ("1.1", not "1.1000000000000001").
std::string exact_number(double v);

/// One POSIX shell word: bare if it is made of safe characters, else single-quoted.
std::string shell_quote(const std::string& word);

/// argv as one shell command line, its output to `log` (the line `--emit-jobs` writes).
std::string shell_line(const std::vector<std::string>& argv, const std::string& log);

}  // namespace harmex::cli
