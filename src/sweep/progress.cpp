#include "sweep/progress.hpp"

#include <cmath>

namespace tandem::sweep {

std::string clock_text(double s) {
  char b[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  return b;
}

void Progress::start(int total) {
  std::lock_guard lock(mutex_);
  total_ = total;
  start_ = std::chrono::steady_clock::now();
  if (!quiet_ && tty_) draw_bar();
}

void Progress::finished(const SweepRow& r) {
  std::lock_guard lock(mutex_);
  ++done_;
  ok_ += r.exit_code == 0;
  if (quiet_) return;
  if (tty_) return draw_bar();
  char timed[48] = "";
  if (std::isfinite(r.timed_final_time_s)) std::snprintf(timed, sizeof timed, ", re-timed T = %.3f s", r.timed_final_time_s);
  std::fprintf(out_, "run %d/%d: task %d %s, %s timing: %s (exit %d, T = %.3f s%s, %.2f s compute)\n", done_, total_,
               r.task, r.method.c_str(), r.timing.c_str(), r.status.c_str(), r.exit_code, r.final_time_s, timed,
               r.compute_time_s);
  std::fflush(out_);
}

void Progress::note(const std::string& line) {
  if (!quiet_) std::fprintf(out_, "%s\n", line.c_str());
}

void Progress::end() {
  if (!quiet_ && tty_) std::fprintf(out_, "\n");
}

void Progress::draw_bar() const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int width = 30, filled = total_ > 0 ? width * done_ / total_ : 0;
  std::string left = "?";
  if (done_ > 0) left = '~' + clock_text(elapsed / done_ * (total_ - done_));
  std::fprintf(out_, "\r[%.*s%*s] %d/%d runs, %d ok, %d failed, %s elapsed, %s left   ", filled,
               "##############################", width - filled, "", done_, total_, ok_, done_ - ok_,
               clock_text(elapsed).c_str(), left.c_str());
  std::fflush(out_);
}

}  // namespace tandem::sweep
