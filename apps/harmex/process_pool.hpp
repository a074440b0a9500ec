// A pool of child processes, for `harmex bench`: runs command lines at most a given number
// at a time, each with stdin from /dev/null and stdout and stderr in its own log file, and
// reports how each ended. It knows nothing of what the commands are.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace harmex::cli {

/// One command line to run.
struct ProcessCommand {
  std::vector<std::string> argv;  ///< argv[0] is the program's path (no PATH search)
  std::string log;                ///< stdout and stderr go here (truncated first)
};

/// How a command ended.
struct ProcessEnd {
  bool started = false;  ///< false: it could not be started; `error` says why
  int exit_code = -1;    ///< -1: it did not exit normally
  int signal = 0;        ///< the signal that ended it, 0 if none
  double wall_s = 0.0;   ///< from start to being reaped
  std::string error;
};

class ProcessPool {
 public:
  struct Params {
    int max_running = 1;                  ///< at most this many at a time (>= 1)
    std::chrono::milliseconds poll{50};   ///< how often to look for finished children
    std::chrono::milliseconds tick{500};  ///< how often Observer::tick is called meanwhile
  };

  /// What the caller hears while the pool runs; either may be empty.
  struct Observer {
    /// A command ended (or could not start): its index, how, and the counts after it.
    std::function<void(std::size_t index, const ProcessEnd& end, std::size_t done,
                       std::size_t running)>
        finished;
    /// Nothing ended for a while (a progress display redraws its clock).
    std::function<void(std::size_t done, std::size_t running)> tick;
  };

  /// Throws InvalidArgument if max_running < 1.
  explicit ProcessPool(const Params& params);

  /// Runs every command, in order as slots free up; returns how each ended, by index.
  std::vector<ProcessEnd> run(const std::vector<ProcessCommand>& commands,
                              const Observer& observer = {}) const;

 private:
  Params params_;
};

}  // namespace harmex::cli
