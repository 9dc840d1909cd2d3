#include "dodeca/server/job_manager.hpp"

#include "dodeca/api/schema.hpp"

#include <cmath>

#include "dodeca/api/json.hpp"
#include "dodeca/status.hpp"

namespace dodeca::server {

const char* to_string(JobState s) noexcept {
  switch (s) {
    case JobState::kQueued: return "queued";
    case JobState::kRunning: return "running";
    case JobState::kDone: return "done";
    case JobState::kFailed: return "failed";
    case JobState::kCancelled: return "cancelled";
  }
  return "?";
}

struct JobManager::Job {
  std::string id;
  api::OptimizeRequest request;
  JobState state = JobState::kQueued;
  optimize::Progress last;
  bool has_progress = false;
  std::deque<optimize::Progress> history;  ///< at most limits_.max_progress_events
  long long events = 0;
  std::uint64_t version = 0;               ///< bumped on every change
  nlohmann::json result;                   ///< the optimize object when done
  std::string status;                      ///< solve status when done
  std::string error_kind, error_message;
};

JobManager::JobManager(JobLimits limits) : limits_(limits), worker_([this] { run(); }) {}

JobManager::~JobManager() { shutdown(); }

std::optional<std::string> JobManager::submit(api::OptimizeRequest request) {
  std::lock_guard lock(mutex_);
  if (stopping_ || static_cast<int>(queue_.size()) + active_running() >= limits_.max_jobs) return std::nullopt;
  auto job = std::make_shared<Job>();
  job->id = "job-" + std::to_string(next_id_++);
  job->request = std::move(request);
  jobs_[job->id] = job;
  queue_.push_back(job);
  changed_.notify_all();
  return job->id;
}

int JobManager::active_running() const {
  int n = 0;
  for (const auto& [id, j] : jobs_) n += j->state == JobState::kRunning;
  return n;
}

int JobManager::active() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(queue_.size()) + active_running();
}

bool JobManager::cancel(const std::string& id) {
  std::unique_lock lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return false;
  Job& job = *it->second;
  job.request.cancel.request();
  if (job.state == JobState::kQueued) {
    std::erase_if(queue_, [&](const auto& j) { return j->id == id; });
    job.state = JobState::kCancelled;
    finish(job, lock);
  }
  return true;
}

void JobManager::finish(Job& job, std::unique_lock<std::mutex>&) {
  ++job.version;
  finished_.push_back(job.id);
  while (static_cast<int>(finished_.size()) > limits_.max_finished_jobs) {
    jobs_.erase(finished_.front());
    finished_.pop_front();
  }
  changed_.notify_all();
}

void JobManager::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    const std::shared_ptr<Job> job = queue_.front();
    queue_.pop_front();
    job->state = JobState::kRunning;
    ++job->version;
    changed_.notify_all();
    const api::OptimizeRequest request = job->request;  // shares the job's CancelToken
    lock.unlock();
    auto progress = [this, job](const optimize::Progress& p) {
      std::lock_guard g(mutex_);
      job->last = p;
      job->has_progress = true;
      job->history.push_back(p);
      while (static_cast<int>(job->history.size()) > limits_.max_progress_events) job->history.pop_front();
      ++job->events;
      ++job->version;
      changed_.notify_all();
    };
    nlohmann::json result;
    std::string status, kind, message;
    try {
      const api::OptimizeReport r = api::optimize(request, progress);
      status = to_string(r.status);
      if (r.status == SolveStatus::kInterrupted && r.best.empty()) {
        kind = "cancelled";
      } else {
        result = api::to_json(r);
      }
    } catch (const InputError& e) {
      kind = "input", message = api::respelled(e.what(), api::FrontEnd::kHttp);
    } catch (const InfeasibleError& e) {
      kind = "infeasible", message = e.what();
    } catch (const SolverError& e) {
      kind = "solver", message = e.what();
    } catch (const std::exception& e) {
      kind = "internal", message = e.what();
    }
    lock.lock();
    job->status = status;
    job->result = std::move(result);
    if (kind == "cancelled") {
      job->state = JobState::kCancelled;
    } else if (!kind.empty()) {
      job->state = JobState::kFailed;
      job->error_kind = kind;
      job->error_message = message;
    } else {
      job->state = JobState::kDone;
    }
    finish(*job, lock);
  }
}

int JobManager::shutdown() {
  {
    std::unique_lock lock(mutex_);
    if (!stopping_) {
      stopping_ = true;
      for (auto& [id, job] : jobs_) {
        if (job->state == JobState::kQueued || job->state == JobState::kRunning) {
          job->request.cancel.request();
          ++cancelled_on_shutdown_;
        }
        if (job->state == JobState::kQueued) {
          job->state = JobState::kCancelled;
          ++job->version;
        }
      }
      queue_.clear();
      changed_.notify_all();
    }
  }
  if (worker_.joinable()) worker_.join();
  std::lock_guard lock(mutex_);
  return cancelled_on_shutdown_;
}

namespace {

nlohmann::json progress_json(const optimize::Progress& p) {
  return {{"seconds", p.seconds},
          {"incumbent", p.has_incumbent ? api::num(p.incumbent) : nlohmann::json(nullptr)},
          {"bound", p.has_bound ? api::num(p.bound) : nlohmann::json(nullptr)},
          {"gap", p.has_incumbent && p.has_bound ? api::num(p.gap) : nlohmann::json(nullptr)},
          {"nodes", p.nodes},
          {"phase", p.phase}};
}

}  // namespace

nlohmann::json JobManager::status_locked(const Job& job, bool history) const {
  nlohmann::json j = {{"id", job.id},
                      {"state", to_string(job.state)},
                      {"status", job.status.empty() ? nlohmann::json(nullptr) : nlohmann::json(job.status)},
                      {"objective", job.request.objective},
                      {"time_limit", job.request.time_limit},
                      {"progress", job.has_progress ? progress_json(job.last) : nlohmann::json(nullptr)},
                      {"events", job.events},
                      {"result", job.result.is_null() ? nlohmann::json(nullptr) : job.result},
                      {"error", job.error_kind.empty() ? nlohmann::json(nullptr)
                                                       : nlohmann::json{{"kind", job.error_kind}, {"message", job.error_message}}}};
  if (history) {
    nlohmann::json h = nlohmann::json::array();
    for (const auto& p : job.history) h.push_back(progress_json(p));
    j["history"] = h;
  }
  return j;
}

std::optional<nlohmann::json> JobManager::status(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return status_locked(*it->second, true);
}

std::optional<JobManager::Update> JobManager::wait(const std::string& id, std::uint64_t version,
                                                   std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  const std::shared_ptr<Job> job = it->second;  // kept alive even if forgotten meanwhile
  changed_.wait_for(lock, timeout, [&] { return job->version != version || stopping_; });
  const bool finished = job->state == JobState::kDone || job->state == JobState::kFailed ||
                        job->state == JobState::kCancelled;
  return Update{status_locked(*job, false), job->version, finished};
}

}  // namespace dodeca::server
