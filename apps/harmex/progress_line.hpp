// The progress display of `harmex bench`: "[done/total] elapsed  running N  last <what>".
// In a terminal one line is redrawn in place; otherwise each finished item prints a plain
// line, so a log file holds one line per run.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace harmex::cli {

class ProgressLine {
 public:
  explicit ProgressLine(std::size_t total);

  /// An item finished; `what` describes it ("office-harmonic-0: complete").
  void finished(std::size_t done, std::size_t running, const std::string& what);
  /// Nothing finished for a while: in a terminal, redraw the clock.
  void tick(std::size_t done, std::size_t running);
  /// Ends the redrawn line, if one was drawn.
  void end();

 private:
  double elapsed_s() const;
  std::string head(std::size_t done) const;
  void redraw(std::size_t done, std::size_t running);

  std::size_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point t0_;
  std::string last_;
  std::size_t last_width_ = 0;
  bool drawn_ = false;
};

}  // namespace harmex::cli
