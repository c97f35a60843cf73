#include "service/worker_process.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <poll.h>
#include <sstream>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/checked_plan.hpp>
#include <tandem/planning/plan.hpp>

#include "io/scene_json.hpp"

namespace tandem::service {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kOutputTailBytes = 4096;  ///< of the worker's stdout/stderr, kept for crash messages
constexpr int kPollMs = 20;
constexpr int kPageFd = 3;  ///< the worker finds the shared page here

// ---- in the worker process ---------------------------------------------------------------------

/// The plan, its clearance report and how they ended; never throws.
WorkerReport plan_in_worker(const WorkerTask& task, WorkerPage& page) {
  WorkerReport report;
  try {
    if (task.abort_at_start) std::abort();  // test only: a real crash of the worker process
    const SceneModel& scene = *task.scene;
    bool timed_out = false;
    const auto stop = [&] {
      timed_out = timed_out || Clock::now() > task.deadline;
      return timed_out || page.cancel.load();
    };
    CheckedPlanOptions options;
    options.progress = [&](double t_s, double distance_m) {
      page.progress_t_s = t_s;
      page.goal_distance_m = distance_m;
      return !stop();
    };
    options.clearance_limits = {task.deadline, [&] { return page.cancel.load(); }};
    CheckedPlan checked = plan_checked(scene, options);
    report.result = std::move(checked.result);
    if (checked.clearance) {
      timed_out = timed_out || checked.clearance->status == ClearanceStatus::kTimeLimit;
      if (checked.clearance->status == ClearanceStatus::kComplete) report.clearance = std::move(checked.clearance);
    }
    report.end = page.cancel ? WorkerReport::End::kCancelled
                             : (timed_out ? WorkerReport::End::kTimeLimit : WorkerReport::End::kDone);
  } catch (const Error& e) {
    report = {};
    report.error_code = "invalid_scene";
    report.error_message = e.what();
  } catch (const std::exception& e) {
    report = {};
    report.error_code = "internal_error";
    report.error_message = e.what();
  }
  return report;
}

/// Writes `bytes` to `file` (through a temporary name: the service reads whole reports only).
bool write_report_file(const std::string& file, const std::string& bytes) {
  const std::string temp = file + ".tmp";
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) return false;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  return ::close(fd) == 0 && done == bytes.size() && ::rename(temp.c_str(), file.c_str()) == 0;
}

std::string read_whole_file(const std::string& file);

/// The task file: the scene's echo and what the worker needs besides (written by the service).
std::string task_text(const WorkerTask& task, pid_t service) {
  nlohmann::json t;
  t["format"] = "tandem-worker-task/1";
  t["service_pid"] = service;
  t["source_file"] = task.scene->source_file;
  t["scene"] = io::scene_to_json(*task.scene);
  t["deadline_ns"] = std::chrono::duration_cast<std::chrono::nanoseconds>(task.deadline.time_since_epoch()).count();
  t["report_file"] = task.report_file;
  t["abort_at_start"] = task.abort_at_start;
  return t.dump();
}

/// The task as the worker reads it back; the scene parsed from its echo.
WorkerTask read_task(const nlohmann::json& t) {
  WorkerTask task;
  task.scene = std::make_shared<SceneModel>(parse_scene(t.at("scene").dump(), t.at("source_file").get<std::string>(), "/"));
  task.deadline = Clock::time_point(std::chrono::duration_cast<Clock::duration>(
      std::chrono::nanoseconds(t.at("deadline_ns").get<std::int64_t>())));
  task.report_file = t.at("report_file").get<std::string>();
  task.abort_at_start = t.at("abort_at_start").get<bool>();
  return task;
}

// ---- in the service --------------------------------------------------------------------------

std::string describe_status(int status) {
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    const char* name = ::sigabbrev_np(signal);
    return "was killed by signal " + std::to_string(signal) + " (SIG" + (name ? name : "?") + ", " + ::strsignal(signal) + ")";
  }
  return "exited with status " + std::to_string(WEXITSTATUS(status)) + " without a report";
}

/// The last few lines of the worker's output, for a crash message.
std::string last_lines(const std::string& tail) {
  std::istringstream in(tail);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line.size() > 200 ? line.substr(0, 200) + "..." : line);
  std::string text;
  for (std::size_t i = lines.size() > 3 ? lines.size() - 3 : 0; i < lines.size(); ++i) text += (text.empty() ? "" : " | ") + lines[i];
  return text;
}

/// Appends what can be read from `fd` now to `tail` (keeping its last kOutputTailBytes);
/// false at the end of the output.
bool read_output(int fd, std::string& tail) {
  char buffer[4096];
  const ssize_t n = ::read(fd, buffer, sizeof buffer);
  if (n < 0) return errno == EINTR || errno == EAGAIN;
  if (n == 0) return false;
  tail.append(buffer, static_cast<std::size_t>(n));
  if (tail.size() > kOutputTailBytes) tail.erase(0, tail.size() - kOutputTailBytes);
  return true;
}

std::string read_whole_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Supervision {
  pid_t pid = -1;
  int output_fd = -1;
  bool killed = false;
  WorkerOutcome::End kill_reason = WorkerOutcome::End::kKilledAtDeadline;
  Clock::time_point cancel_passed{};
  std::string tail;
};

/// Passes the cancel request on, kills a worker past its deadline (or that ignores the cancel)
/// a grace period later, and collects its output until it ends; returns its wait status.
int supervise(Supervision& s, const WorkerTask& task, WorkerPage& page, const std::atomic<bool>& cancel_requested,
              Clock::duration grace, rusage& usage) {
  int status = 0;
  for (;;) {
    if (::wait4(s.pid, &status, WNOHANG, &usage) == s.pid) break;
    const Clock::time_point now = Clock::now();
    if (!s.killed) {
      if (cancel_requested && !page.cancel) {
        page.cancel = true;
        s.cancel_passed = now;
      }
      const bool late = now > task.deadline + grace;
      if (late || (page.cancel && now > s.cancel_passed + grace)) {
        ::kill(s.pid, SIGKILL);
        s.killed = true;
        s.kill_reason = late ? WorkerOutcome::End::kKilledAtDeadline : WorkerOutcome::End::kKilledAfterCancel;
      }
    }
    pollfd output{s.output_fd, POLLIN, 0};
    ::poll(&output, s.output_fd >= 0 ? 1 : 0, kPollMs);  // wakes at once when the worker ends (its pipe closes)
    if (s.output_fd >= 0 && (output.revents & (POLLIN | POLLHUP | POLLERR)) && !read_output(s.output_fd, s.tail)) {
      ::close(s.output_fd);
      s.output_fd = -1;
    }
  }
  if (s.output_fd >= 0) {
    ::fcntl(s.output_fd, F_SETFL, O_NONBLOCK);  // the worker has ended: take what is left
    char buffer[4096];
    for (ssize_t n; (n = ::read(s.output_fd, buffer, sizeof buffer)) > 0;) {
      s.tail.append(buffer, static_cast<std::size_t>(n));
      if (s.tail.size() > kOutputTailBytes) s.tail.erase(0, s.tail.size() - kOutputTailBytes);
    }
    ::close(s.output_fd);
  }
  return status;
}

}  // namespace

SharedWorkerPage::SharedWorkerPage() : fd_(::memfd_create("tandem-worker-page", MFD_CLOEXEC)) {
  throw_unless(fd_ >= 0, std::string("cannot make a page for a worker process (memfd): ") + std::strerror(errno));
  void* memory = ::ftruncate(fd_, sizeof(WorkerPage)) == 0
                     ? ::mmap(nullptr, sizeof(WorkerPage), PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0)
                     : MAP_FAILED;
  if (memory == MAP_FAILED) {
    const int error = errno;
    ::close(fd_);
    throw Error(std::string("cannot map a page for a worker process: ") + std::strerror(error));
  }
  page_ = new (memory) WorkerPage();
}

SharedWorkerPage::~SharedWorkerPage() {
  page_->~WorkerPage();
  ::munmap(page_, sizeof(WorkerPage));
  ::close(fd_);
}

namespace {

/// In the child between fork and exec: async-signal-safe calls only (no allocation, no locks).
[[noreturn]] void exec_worker(char* const* argv, int output_fd, int page_fd) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the service gone (even by SIGKILL): the worker goes too
  ::dup2(output_fd, STDOUT_FILENO);
  ::dup2(output_fd, STDERR_FILENO);
  if (page_fd == kPageFd) ::fcntl(kPageFd, F_SETFD, 0);  // keep it across exec
  else ::dup2(page_fd, kPageFd);                         // (dup2's copy is not close-on-exec)
  // Sockets of the service (listener, connections) and other workers' pipes: none stays open.
  ::close_range(kPageFd + 1, ~0U, 0);
  sigset_t all;
  sigfillset(&all);
  ::sigprocmask(SIG_UNBLOCK, &all, nullptr);  // tandem serve blocks SIGINT/SIGTERM in its threads
  ::execv(argv[0], argv);
  ::_exit(127);
}

}  // namespace

void run_worker_program(const char* task_file) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  try {
    const nlohmann::json t = nlohmann::json::parse(read_whole_file(task_file));
    if (::getppid() != t.at("service_pid").get<pid_t>()) ::_exit(70);  // the service ended before the exec
    void* memory = ::mmap(nullptr, sizeof(WorkerPage), PROT_READ | PROT_WRITE, MAP_SHARED, kPageFd, 0);
    if (memory == MAP_FAILED) ::_exit(72);
    WorkerTask task;
    WorkerReport report;
    try {
      task = read_task(t);
    } catch (const std::exception& e) {  // the service parsed this scene: reading it back must not fail
      report.error_code = "internal_error";
      report.error_message = std::string("the worker cannot read its task back: ") + e.what();
      task.report_file = t.at("report_file").get<std::string>();
      ::_exit(write_report_file(task.report_file, encode_report(report)) ? 0 : 71);
    }
    report = plan_in_worker(task, *static_cast<WorkerPage*>(memory));
    ::_exit(write_report_file(task.report_file, encode_report(report)) ? 0 : 71);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tandem __worker %s: %s\n", task_file, e.what());
    ::_exit(73);
  }
}

WorkerOutcome run_in_worker_process(const WorkerTask& task, SharedWorkerPage& page, const std::atomic<bool>& cancel_requested,
                                    Clock::duration grace) {
  const pid_t service = ::getpid();
  const std::string task_file = task.report_file + ".task";
  throw_unless(write_report_file(task_file, task_text(task, service)),
               "cannot write a worker's task file " + task_file + ": " + std::strerror(errno));
  // Everything the child needs is made before the fork: it must not allocate.
  std::string program = task.worker_executable, mode = "__worker", task_arg = task_file;
  char* argv[] = {program.data(), mode.data(), task_arg.data(), nullptr};
  int output[2];
  throw_unless(::pipe2(output, O_CLOEXEC) == 0, std::string("cannot start a worker process (pipe): ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid == 0) exec_worker(argv, output[1], page.fd());
  ::close(output[1]);
  if (pid < 0) {
    ::close(output[0]);
    ::unlink(task_file.c_str());
    throw Error(std::string("cannot start a worker process (fork): ") + std::strerror(errno));
  }
  Supervision s;
  s.pid = pid;
  s.output_fd = output[0];
  rusage usage{};
  const int status = supervise(s, task, *page, cancel_requested, grace, usage);
  WorkerOutcome outcome;
  outcome.peak_rss_kb = usage.ru_maxrss;
  const std::string bytes = read_whole_file(task.report_file);
  ::unlink(task.report_file.c_str());
  ::unlink((task.report_file + ".tmp").c_str());
  ::unlink(task_file.c_str());
  if (s.killed) {
    outcome.end = s.kill_reason;
    return outcome;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    try {
      outcome.report = decode_report(bytes);
      outcome.end = WorkerOutcome::End::kReported;
      return outcome;
    } catch (const std::exception& e) {
      outcome.crash = std::string("exited without a readable report (") + e.what() + ")";
    }
  } else {
    outcome.crash = describe_status(status);
  }
  const std::string lines = last_lines(s.tail);
  if (!lines.empty()) outcome.crash += "; its last output: " + lines;
  return outcome;
}

}  // namespace tandem::service
