#pragma once
// The plan service without HTTP: a table of jobs, a bounded queue, a pool of worker threads each
// of which runs one plan at a time in a worker process (worker_process.hpp), and the finished
// results, of which the most recently used are kept. Thread-safe; every public function may be
// called from any thread.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/service/service.hpp>

#include "service/plan_request.hpp"
#include "service/worker_process.hpp"

namespace tandem::service {

enum class JobState { kQueued, kRunning, kDone, kFailed, kCancelled };
const char* state_name(JobState state);

/// What a finished plan leaves behind (immutable once published).
struct JobOutcome {
  std::shared_ptr<const SceneModel> scene;
  PlanResult result;
  std::optional<ClearanceReport> clearance;  ///< when the scene has a collision world
};

/// A consistent copy of one job's state, taken under the lock.
struct JobSnapshot {
  std::string id;
  JobState state = JobState::kQueued;
  std::shared_ptr<const SceneModel> scene;
  double progress_t_s = 0.0;              ///< motion time reached so far
  double goal_distance_m = 0.0;           ///< ||f_1 - p_f|| at progress_t_s (NaN before the first step)
  bool cancel_requested = false;
  double queued_s = 0.0, running_s = 0.0; ///< wall-clock time spent waiting, running
  std::string error_code, error_message;  ///< for kFailed
  std::shared_ptr<const JobOutcome> outcome;  ///< for kDone
};

class PlanService {
 public:
  /// Makes the private spool folder (under config.spool_dir, or the temp folder) and starts
  /// config.workers worker threads. @throws Error when the spool folder cannot be made.
  explicit PlanService(const ServiceConfig& config);
  ~PlanService();
  PlanService(const PlanService&) = delete;
  PlanService& operator=(const PlanService&) = delete;

  /// Queues a plan; returns its id. @throws RequestError 429 when the queue is full, 503 when stopping.
  std::string submit(PlanRequest request);
  /// The job `id` (and marks its result as recently used); nullopt when unknown or dropped.
  std::optional<JobSnapshot> find(const std::string& id);
  /// Cancels a queued job at once, or asks a running one to stop (it ends as kCancelled).
  /// @throws RequestError 404 for an unknown id, 409 for a finished job.
  JobSnapshot cancel(const std::string& id);

  struct Counts {
    int queued = 0, running = 0, finished = 0;
    long worker_peak_rss_kb = 0;  ///< the largest peak resident set of a worker process so far
    long workers_crashed = 0;     ///< worker processes that ended without a report
  };
  Counts counts() const;
  /// Cancels everything and joins the workers. Idempotent.
  void stop();

 private:
  using Clock = std::chrono::steady_clock;
  struct Job;

  void worker_loop();
  void run(Job& job);
  JobState classify_locked(Job& job, WorkerOutcome& worker);
  void finish_locked(const std::shared_ptr<Job>& job, JobState state);
  void touch_locked(Job& job);
  JobSnapshot snapshot_locked(const Job& job) const;
  std::string new_id_locked();

  const ServiceConfig config_;
  std::string spool_;  ///< private folder (mode 0700) of the workers' reports
  std::string worker_executable_;  ///< the tandem program each plan runs in (ServiceConfig::worker_executable)
  mutable std::mutex mutex_;
  std::condition_variable work_available_;
  std::unordered_map<std::string, std::shared_ptr<Job>> jobs_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::list<std::string> finished_;  ///< most recently used first
  int running_ = 0;
  long worker_peak_rss_kb_ = 0, workers_crashed_ = 0;
  bool stopping_ = false;
  std::mt19937_64 id_generator_;
  std::vector<std::thread> workers_;
};

}  // namespace tandem::service
