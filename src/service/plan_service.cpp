#include "service/plan_service.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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

struct PlanService::Job {
  std::string id;
  JobState state = JobState::kQueued;
  PlanRequest request;  // the worker's alone while running
  std::atomic<bool> cancel_requested{false};
  std::atomic<double> progress_t_s{0.0};
  std::atomic<double> goal_distance_m{std::numeric_limits<double>::quiet_NaN()};
  Clock::time_point submitted, started, ended;
  std::string error_code, error_message;
  std::shared_ptr<const JobOutcome> outcome;
  std::list<std::string>::iterator lru;  // position in finished_, once finished
};

PlanService::PlanService(const PlanServiceLimits& limits) : limits_(limits), id_generator_(std::random_device{}()) {
  for (int i = 0; i < limits_.workers; ++i) workers_.emplace_back([this] { worker_loop(); });
}

PlanService::~PlanService() { stop(); }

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
    if (static_cast<int>(queue_.size()) >= limits_.max_queue)
      throw RequestError(429, "queue_full", std::to_string(queue_.size()) + " plans are waiting (limit " +
                                                std::to_string(limits_.max_queue) + ", --max-queue); retry later");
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
  const SceneModel& scene = *job.request.scene;
  CollisionWorld* world = job.request.world.get();  // one world per job: worlds are not thread-safe
  const auto deadline = Clock::now() + std::chrono::duration<double>(limits_.max_plan_time_s);
  bool timed_out = false;
  PlanOptions options;
  options.world = scene.collision.enabled ? world : nullptr;
  options.progress = [&](double t, double distance) {
    job.progress_t_s = t;
    job.goal_distance_m = distance;
    timed_out = timed_out || Clock::now() > deadline;
    return !job.cancel_requested && !timed_out;
  };
  auto outcome = std::make_shared<JobOutcome>();
  std::string error_code, error_message;
  try {
    outcome->scene = job.request.scene;
    outcome->result = plan(scene, options);
    if (world && !job.cancel_requested && !timed_out)
      outcome->clearance = compute_clearance(scene, *world, outcome->result.samples);
  } catch (const Error& e) {
    error_code = "invalid_scene";
    error_message = e.what();
  } catch (const std::exception& e) {
    error_code = "internal_error";
    error_message = e.what();
  }
  std::lock_guard lock(mutex_);
  --running_;
  job.request.world.reset();
  JobState state = JobState::kDone;
  if (job.cancel_requested) {
    state = JobState::kCancelled;
  } else if (!error_code.empty() || timed_out) {
    state = JobState::kFailed;
    job.error_code = timed_out ? "plan_time_limit" : error_code;
    job.error_message = timed_out ? "the plan exceeded the service's plan time limit of " +
                                        std::to_string(limits_.max_plan_time_s) + " s (--max-plan-time)"
                                  : error_message;
  } else {
    job.outcome = std::move(outcome);
  }
  finish_locked(jobs_.at(job.id), state);
}

void PlanService::finish_locked(const std::shared_ptr<Job>& job, JobState state) {
  job->state = state;
  job->ended = Clock::now();
  finished_.push_front(job->id);
  job->lru = finished_.begin();
  while (static_cast<int>(finished_.size()) > limits_.max_results) {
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
  s.progress_t_s = job.progress_t_s;
  s.goal_distance_m = job.goal_distance_m;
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
  return {static_cast<int>(queue_.size()), running_, static_cast<int>(finished_.size())};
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
