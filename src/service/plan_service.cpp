#include "service/plan_service.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>

#include "service/request_error.hpp"
#include <tandem/core/error.hpp>

namespace tandem::service {

const char* state_name(JobState state) {
  switch (state) {
    case JobState::kQueued: return "queued";
    case JobState::kRunning: return "running";
    case JobState::kDone: return "done";
    case JobState::kFailed: return "failed";
    case JobState::kCancelled: return "cancelled";
  }
  return "unknown";
}

namespace {

/// How long a worker process may run past its deadline, or after a cancel, before it is killed:
/// the plan and its clearance report check both every step, so this is only reached when a
/// step cannot stop (a world being built from huge meshes, a library stuck).
constexpr std::chrono::seconds kWorkerGrace{2};

/// The program workers run: the configured one, or this process's executable.
std::string worker_program(const ServiceConfig& config) {
  if (!config.worker_executable.empty()) return config.worker_executable;
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  throw_unless(!error, "cannot find the program to run plans in (/proc/self/exe): " + error.message());
  return self.string();
}

std::string make_spool(const ServiceConfig& config) {
  const std::filesystem::path parent = config.spool_dir.empty() ? std::filesystem::temp_directory_path()
                                                                : std::filesystem::path(config.spool_dir);
  std::string name = (parent / "tandem-spool-XXXXXX").string();
  throw_unless(::mkdtemp(name.data()) != nullptr,
               "--spool-dir: cannot make a private spool folder under " + parent.string() + ": " + std::strerror(errno));
  return name;
}

}  // namespace

struct PlanService::Job {
  std::string id;
  JobState state = JobState::kQueued;
  PlanRequest request;
  std::atomic<bool> cancel_requested{false};
  SharedWorkerPage* page = nullptr;  // while running: the worker's progress
  double progress_t_s = 0.0;
  double goal_distance_m = std::numeric_limits<double>::quiet_NaN();
  Clock::time_point submitted, started, ended;
  std::string error_code, error_message;
  std::shared_ptr<const JobOutcome> outcome;
  std::list<std::string>::iterator lru;  // position in finished_, once finished
};

PlanService::PlanService(const ServiceConfig& config)
    : config_(config), spool_(make_spool(config)), worker_executable_(worker_program(config)),
      id_generator_(std::random_device{}()) {
  for (int i = 0; i < config_.workers; ++i) workers_.emplace_back([this] { worker_loop(); });
}

PlanService::~PlanService() {
  stop();
  std::error_code ignored;
  std::filesystem::remove_all(spool_, ignored);
}

std::string PlanService::new_id_locked() {
  for (;;) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(id_generator_()));
    if (!jobs_.count(text)) return text;
  }
}

std::string PlanService::submit(PlanRequest request) {
  auto job = std::make_shared<Job>();
  job->request = std::move(request);
  job->submitted = Clock::now();
  {
    std::lock_guard lock(mutex_);
    if (stopping_) throw RequestError(503, "shutting_down", "the service is shutting down");
    if (static_cast<int>(queue_.size()) >= config_.max_queue)
      throw RequestError(429, "queue_full", std::to_string(queue_.size()) + " plans are waiting (limit " +
                                                std::to_string(config_.max_queue) + ", --max-queue); retry later");
    job->id = new_id_locked();
    jobs_[job->id] = job;
    queue_.push_back(job);
  }
  work_available_.notify_one();
  return job->id;
}

void PlanService::worker_loop() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      work_available_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = queue_.front();
      queue_.pop_front();
      job->state = JobState::kRunning;
      job->started = Clock::now();
      ++running_;
    }
    run(*job);
  }
}

void PlanService::run(Job& job) {
  const auto limit = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.max_plan_time_s));
  WorkerTask task;
  task.scene = job.request.scene;
  task.deadline = job.started + limit;
  task.report_file = spool_ + "/" + job.id + ".report";
  task.abort_at_start = !config_.abort_worker_for_scene.empty() && task.scene->name == config_.abort_worker_for_scene;
  task.worker_executable = worker_executable_;
  WorkerOutcome worker;
  std::unique_ptr<SharedWorkerPage> page;
  try {
    page = std::make_unique<SharedWorkerPage>();
    {
      std::lock_guard lock(mutex_);
      job.page = page.get();
    }
    worker = run_in_worker_process(task, *page, job.cancel_requested, kWorkerGrace);
  } catch (const Error& e) {
    worker.end = WorkerOutcome::End::kCrashed;
    worker.crash = e.what();
  }
  std::lock_guard lock(mutex_);
  --running_;
  if (page) {
    job.progress_t_s = (*page)->progress_t_s;
    job.goal_distance_m = (*page)->goal_distance_m;
  }
  job.page = nullptr;
  worker_peak_rss_kb_ = std::max(worker_peak_rss_kb_, worker.peak_rss_kb);
  finish_locked(jobs_.at(job.id), classify_locked(job, worker));
}

JobState PlanService::classify_locked(Job& job, WorkerOutcome& worker) {
  using End = WorkerOutcome::End;
  using Report = WorkerReport::End;
  const bool reported = worker.end == End::kReported;
  if (job.cancel_requested) return JobState::kCancelled;
  if (worker.end == End::kKilledAtDeadline || (reported && worker.report.end == Report::kTimeLimit)) {
    job.error_code = "plan_time_limit";
    job.error_message = "the plan exceeded the service's plan time limit of " + std::to_string(config_.max_plan_time_s) +
                        " s (--max-plan-time; the clearance report counts too)";
    return JobState::kFailed;
  }
  if (worker.end == End::kCrashed || worker.end == End::kKilledAfterCancel || (reported && worker.report.end == Report::kCancelled)) {
    ++workers_crashed_;
    job.error_code = "worker_crashed";
    job.error_message = "the plan's worker process " + (worker.crash.empty() ? std::string("ended unexpectedly") : worker.crash) +
                        "; only this plan is lost, the service goes on";
    return JobState::kFailed;
  }
  if (worker.report.end == Report::kError) {
    job.error_code = worker.report.error_code;
    job.error_message = worker.report.error_message;
    return JobState::kFailed;
  }
  auto outcome = std::make_shared<JobOutcome>();
  outcome->scene = job.request.scene;
  outcome->result = std::move(worker.report.result);
  outcome->clearance = std::move(worker.report.clearance);
  job.outcome = std::move(outcome);
  return JobState::kDone;
}

void PlanService::finish_locked(const std::shared_ptr<Job>& job, JobState state) {
  job->state = state;
  job->ended = Clock::now();
  finished_.push_front(job->id);
  job->lru = finished_.begin();
  while (static_cast<int>(finished_.size()) > config_.max_results) {
    jobs_.erase(finished_.back());
    finished_.pop_back();
  }
}

void PlanService::touch_locked(Job& job) {
  if (job.state == JobState::kQueued || job.state == JobState::kRunning) return;
  finished_.splice(finished_.begin(), finished_, job.lru);
}

JobSnapshot PlanService::snapshot_locked(const Job& job) const {
  const auto seconds = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  const Clock::time_point now = Clock::now();
  const bool started = job.state != JobState::kQueued && job.started != Clock::time_point{};
  const bool ended = job.state != JobState::kQueued && job.state != JobState::kRunning;
  JobSnapshot s;
  s.id = job.id;
  s.state = job.state;
  s.scene = job.request.scene;
  s.progress_t_s = job.page ? (*job.page)->progress_t_s.load() : job.progress_t_s;
  s.goal_distance_m = job.page && (*job.page)->progress_t_s > 0.0 ? (*job.page)->goal_distance_m.load() : job.goal_distance_m;
  s.cancel_requested = job.cancel_requested;
  s.queued_s = seconds(job.submitted, started ? job.started : (ended ? job.ended : now));
  s.running_s = started ? seconds(job.started, ended ? job.ended : now) : 0.0;
  s.error_code = job.error_code;
  s.error_message = job.error_message;
  s.outcome = job.outcome;
  return s;
}

std::optional<JobSnapshot> PlanService::find(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  touch_locked(*it->second);
  return snapshot_locked(*it->second);
}

JobSnapshot PlanService::cancel(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end())
    throw RequestError(404, "plan_not_found", "plan '" + id + "': no such plan (never submitted, or dropped from the results kept)");
  const std::shared_ptr<Job> job = it->second;
  if (job->state == JobState::kQueued) {
    queue_.erase(std::find(queue_.begin(), queue_.end(), job));
    job->cancel_requested = true;
    finish_locked(job, JobState::kCancelled);
  } else if (job->state == JobState::kRunning) {
    job->cancel_requested = true;  // the progress callback stops the plan
  } else {
    throw RequestError(409, "plan_finished", "plan '" + id + "': already finished (state " + state_name(job->state) + ")");
  }
  return snapshot_locked(*job);
}

PlanService::Counts PlanService::counts() const {
  std::lock_guard lock(mutex_);
  return {static_cast<int>(queue_.size()), running_, static_cast<int>(finished_.size()), worker_peak_rss_kb_, workers_crashed_};
}

void PlanService::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    for (const std::shared_ptr<Job>& job : queue_) {
      job->cancel_requested = true;
      finish_locked(job, JobState::kCancelled);
    }
    queue_.clear();
    for (auto& [id, job] : jobs_) job->cancel_requested = true;
  }
  work_available_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

}  // namespace tandem::service
