#include "bench_command_line.hpp"

#include <charconv>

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
  if (run.start) {
    const Eigen::Vector3d& p = run.start->position;
    for (const std::string& a :
         {std::string("--start"), exact_number(p.x()), exact_number(p.y()), exact_number(p.z()),
          std::string("--yaw"), exact_number(run.start->yaw_deg), std::string("--pitch"),
          exact_number(run.start->pitch_deg)}) {
      args.push_back(a);
    }
  }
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

std::string exact_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string shell_quote(const std::string& word) {
  const bool safe = !word.empty() && word.find_first_not_of(
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                         "0123456789_./=:,+-@%") == std::string::npos;
  if (safe) return word;
  std::string q = "'";
  for (char c : word) {
    if (c == '\'') {
      q += "'\\''";  // close the quote, an escaped quote, reopen
    } else {
      q += c;
    }
  }
  q += '\'';
  return q;
}

std::string shell_line(const std::vector<std::string>& argv, const std::string& log) {
  std::string line;
  for (const std::string& a : argv) {
    if (!line.empty()) line += ' ';
    line += shell_quote(a);
  }
  line += " > ";
  line += shell_quote(log);
  line += " 2>&1";
  return line;
}

}  // namespace harmex::cli
