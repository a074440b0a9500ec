#include "progress_line.hpp"

#include <unistd.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace harmex::cli {

ProgressLine::ProgressLine(std::size_t total)
    : total_(total), tty_(isatty(STDOUT_FILENO) != 0), t0_(std::chrono::steady_clock::now()) {}

void ProgressLine::finished(std::size_t done, std::size_t running, const std::string& what) {
  last_ = what;
  if (tty_) {
    redraw(done, running);
  } else {
    std::cout << head(done) << "  " << last_ << "\n" << std::flush;
  }
}

void ProgressLine::tick(std::size_t done, std::size_t running) {
  if (tty_) redraw(done, running);
}

void ProgressLine::end() {
  if (tty_ && drawn_) std::cout << "\n" << std::flush;
}

double ProgressLine::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

std::string ProgressLine::head(std::size_t done) const {
  std::ostringstream s;
  s << "[" << done << "/" << total_ << "] " << std::fixed << std::setprecision(1) << elapsed_s()
    << " s";
  return s.str();
}

void ProgressLine::redraw(std::size_t done, std::size_t running) {
  std::string line = head(done) + "  running " + std::to_string(running);
  if (!last_.empty()) line += "  last " + last_;
  // Pad over what the previous, longer line left on screen.
  const std::size_t width = std::max(line.size(), last_width_);
  last_width_ = line.size();
  std::cout << "\r" << std::left << std::setw(static_cast<int>(width)) << line << std::flush;
  drawn_ = true;
}

}  // namespace harmex::cli
