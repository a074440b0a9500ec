#include "bench_command_line.hpp"

#include "harmex/core/error.hpp"

namespace harmex::cli {

void ExploreSettings::validate() const {
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InvalidArgument("bench: --set: expected KEY=VALUE, got '" + s + "'");
    }
  }
}

std::vector<std::string> explore_command_line(const std::string& exe, const ExploreRun& run,
                                              const ExploreSettings& settings) {
  std::vector<std::string> args = {exe,         "explore",   "--world", run.world_file,
                                   "--planner", run.planner, "--seed",  std::to_string(run.seed),
                                   "--out",     run.out_dir, "--quiet"};
  if (settings.max_scans > 0) {
    args.push_back("--max-scans");
    args.push_back(std::to_string(settings.max_scans));
  }
  if (settings.mode_2d) args.push_back("--2d");
  if (!settings.preset.empty()) {
    args.push_back("--preset");
    args.push_back(settings.preset);
  }
  if (!settings.config.empty()) {
    args.push_back("--config");
    args.push_back(settings.config);
  }
  for (const std::string& s : settings.sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return args;
}

}  // namespace harmex::cli
