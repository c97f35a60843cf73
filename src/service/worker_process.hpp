#pragma once
// One plan in a worker process: the service starts a fresh `tandem` program per plan
// (fork, then at once exec of ServiceConfig::worker_executable in its internal mode
// `tandem __worker TASKFILE`). A child of a multithreaded process may only make
// async-signal-safe calls until it execs (POSIX): a lock another thread held at the fork (the
// locale's, a static's guard, the sanitizers' allocator) would stay locked in the child
// forever, so the child only rearranges its file descriptors and execs. The worker reads its
// task (the scene as the echo, a complete tandem-scene/1 document that parse_scene reads back
// to the same model, so the plan is the one an in-process tandem::plan() computes, bit for
// bit), builds the collision world, plans, computes the clearance report and writes a
// WorkerReport into the service's private spool folder, then exits. Whatever happens inside
// it (an FCL assertion, a segmentation fault, running out of memory) ends that process only:
// the service sees how it ended and fails that plan with `worker_crashed`.
//
// Progress and the cancel request travel through one shared memory page (a memfd the worker
// finds as its file descriptor 3); the worker stops itself at the plan's deadline (the plan and
// its clearance report check it) and is killed if it has not ended a grace period later.
#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include <tandem/model/system_model.hpp>

#include "service/outcome_spool.hpp"

namespace tandem::service {

/// The page shared by the service and one worker process (lock-free atomics work across
/// processes on a MAP_SHARED mapping).
struct WorkerPage {
  std::atomic<bool> cancel{false};  ///< service -> worker
  std::atomic<double> progress_t_s{0.0};
  std::atomic<double> goal_distance_m{0.0};
};
static_assert(std::atomic<double>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

/// A WorkerPage in shared memory (a memfd mapped MAP_SHARED), unmapped and closed on destruction.
class SharedWorkerPage {
 public:
  SharedWorkerPage();
  ~SharedWorkerPage();
  SharedWorkerPage(const SharedWorkerPage&) = delete;
  SharedWorkerPage& operator=(const SharedWorkerPage&) = delete;
  WorkerPage& operator*() const { return *page_; }
  WorkerPage* operator->() const { return page_; }
  int fd() const { return fd_; }  ///< the memfd, passed to the worker as its descriptor 3

 private:
  WorkerPage* page_;
  int fd_;
};

struct WorkerTask {
  std::shared_ptr<const SceneModel> scene;
  std::chrono::steady_clock::time_point deadline;  ///< the plan's time limit (--max-plan-time)
  std::string report_file;                          ///< in the spool folder
  bool abort_at_start = false;                      ///< test only: the worker aborts (SIGABRT)
  std::string worker_executable;                    ///< the tandem program started per plan
};

/// How the worker process ended, as the service saw it.
struct WorkerOutcome {
  enum class End { kReported, kKilledAtDeadline, kKilledAfterCancel, kCrashed };
  End end = End::kCrashed;
  WorkerReport report;   ///< kReported
  std::string crash;     ///< kCrashed: how it ended (signal or exit status) and its last output
  long peak_rss_kb = 0;  ///< the worker's peak resident set (getrusage), kB
};

/// Runs `task` in a child process and waits for it; `cancel_requested` is polled every 20 ms
/// and passed on. Called from one of the service's worker threads. A child still running
/// `grace` after the deadline (or after the cancel was passed on) is killed (SIGKILL).
/// @throws Error when no process can be started (fork, pipe, mmap failed) or the task file
///         cannot be written.
WorkerOutcome run_in_worker_process(const WorkerTask& task, SharedWorkerPage& page,
                                    const std::atomic<bool>& cancel_requested,
                                    std::chrono::steady_clock::duration grace);

/// The worker program: `tandem __worker TASKFILE` (src/cli/main.cpp) runs this and exits with
/// its result. Not for users: the service starts it.
[[noreturn]] void run_worker_program(const char* task_file);

}  // namespace tandem::service
