#pragma once
// The progress display of `tandem sweep`: a bar redrawn in place on a terminal (runs done,
// succeeded, failed, elapsed, estimated time left), one line per finished run otherwise.

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include <tandem/sweep/sweep.hpp>

namespace tandem::sweep {

class Progress {
 public:
  /// Writes to `out` (stderr for the CLI); `tty`: draw the bar, else one line per run; `quiet`:
  /// nothing.
  Progress(std::FILE* out, bool tty, bool quiet) : out_(out), tty_(tty), quiet_(quiet) {}

  /// The runs begin: `total` of them (the bar is drawn at 0).
  void start(int total);
  /// A run finished (thread-safe).
  void finished(const SweepRow& r);
  /// A line of its own (not with quiet).
  void note(const std::string& line);
  /// The runs are over (ends the bar's line).
  void end();

 private:
  void draw_bar() const;

  std::FILE* out_;
  bool tty_, quiet_;
  std::mutex mutex_;
  int total_ = 0, done_ = 0, ok_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// "m:ss" of `s` seconds, rounded.
std::string clock_text(double s);

}  // namespace tandem::sweep
