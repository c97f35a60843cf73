#pragma once
// One plan in a worker process: the service forks a child per plan, the child builds the
// collision world, plans, computes the clearance report and writes a WorkerReport into the
// service's private spool folder, then exits. Whatever happens inside the child (an FCL
// assertion, a segmentation fault, running out of memory) ends that child only: the service
// sees how it ended and fails that plan with `worker_crashed`.
//
// The child inherits the parsed scene (fork copies the memory), so nothing is parsed twice and
// the plan is the one an in-process tandem::plan() computes, bit for bit. Progress and the
// cancel request travel through one shared memory page; the child stops itself at the plan's
// deadline (the plan and its clearance report check it) and is killed if it has not ended a
// grace period later.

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

/// A WorkerPage in shared memory (mmap MAP_SHARED | MAP_ANONYMOUS), unmapped on destruction.
class SharedWorkerPage {
 public:
  SharedWorkerPage();
  ~SharedWorkerPage();
  SharedWorkerPage(const SharedWorkerPage&) = delete;
  SharedWorkerPage& operator=(const SharedWorkerPage&) = delete;
  WorkerPage& operator*() const { return *page_; }
  WorkerPage* operator->() const { return page_; }

 private:
  WorkerPage* page_;
};

struct WorkerTask {
  std::shared_ptr<const SceneModel> scene;
  std::chrono::steady_clock::time_point deadline;  ///< the plan's time limit (--max-plan-time)
  std::string report_file;                          ///< in the spool folder
  bool abort_at_start = false;                      ///< test only: the worker aborts (SIGABRT)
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
/// @throws Error when no process can be started (fork, pipe, mmap failed).
WorkerOutcome run_in_worker_process(const WorkerTask& task, SharedWorkerPage& page,
                                    const std::atomic<bool>& cancel_requested,
                                    std::chrono::steady_clock::duration grace);

}  // namespace tandem::service
