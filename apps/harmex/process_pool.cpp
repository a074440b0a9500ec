#include "process_pool.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "harmex/core/error.hpp"

extern char** environ;

namespace harmex::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  std::size_t index = 0;
  pid_t pid = -1;
  Clock::time_point started;
};

// Starts one command; on failure fills `end` and returns -1.
pid_t spawn(const ProcessCommand& c, ProcessEnd& end) {
  if (c.argv.empty()) {
    end.error = "empty command line";
    return -1;
  }
  std::vector<std::string> args = c.argv;  // posix_spawn wants char*, not const char*
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, c.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0].c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    end.error = "could not start " + args[0] + ": " + std::strerror(rc);
    return -1;
  }
  end.started = true;
  return pid;
}

// Reaps the child if it has ended; false while it runs.
bool reap(const Running& r, ProcessEnd& end) {
  int status = 0;
  const pid_t got = waitpid(r.pid, &status, WNOHANG);
  if (got == 0 || (got < 0 && errno == EINTR)) return false;
  end.wall_s = std::chrono::duration<double>(Clock::now() - r.started).count();
  if (got > 0 && WIFEXITED(status)) end.exit_code = WEXITSTATUS(status);
  if (got > 0 && WIFSIGNALED(status)) end.signal = WTERMSIG(status);
  return true;
}

}  // namespace

ProcessPool::ProcessPool(const Params& params) : params_(params) {
  if (params_.max_running < 1) {
    throw InvalidArgument("process pool: max_running must be at least 1, got " +
                          std::to_string(params_.max_running));
  }
}

std::vector<ProcessEnd> ProcessPool::run(const std::vector<ProcessCommand>& commands,
                                         const Observer& observer) const {
  std::vector<ProcessEnd> ends(commands.size());
  auto finished = [&](std::size_t index, std::size_t done, std::size_t running) {
    if (observer.finished) observer.finished(index, ends[index], done, running);
  };
  std::vector<Running> running;
  std::size_t next = 0, done = 0;
  auto last_tick = Clock::now();
  while (done < commands.size()) {
    while (running.size() < static_cast<std::size_t>(params_.max_running) &&
           next < commands.size()) {
      const auto started = Clock::now();
      const pid_t pid = spawn(commands[next], ends[next]);
      if (pid < 0) {
        finished(next, ++done, running.size());
      } else {
        running.push_back({next, pid, started});
      }
      ++next;
    }
    bool reaped = false;
    for (std::size_t k = 0; k < running.size();) {
      const std::size_t index = running[k].index;
      if (!reap(running[k], ends[index])) {
        ++k;
        continue;
      }
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      reaped = true;
      finished(index, ++done, running.size());
    }
    if (!reaped && done < commands.size()) {
      std::this_thread::sleep_for(params_.poll);
      const auto now = Clock::now();
      if (now - last_tick > params_.tick) {
        if (observer.tick) observer.tick(done, running.size());
        last_tick = now;
      }
    }
  }
  return ends;
}

}  // namespace harmex::cli
