#pragma once
/// @file Optimisation jobs of the designer's API: a bounded queue run by one worker thread, each
/// job with its CancelToken, a bounded progress history and its result.
///
/// Memory per job is bounded: the request (at most ServerOptions::max_modules modules), at most
/// `max_progress_events` progress entries (older ones are dropped; the count of all is kept) and
/// the result object. At most `max_jobs` jobs are queued or running (submit refuses more) and at
/// most `max_finished_jobs` finished ones are kept (the oldest is forgotten first).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "dodeca/api/optimize.hpp"

namespace dodeca::server {

struct JobLimits {
  int max_jobs = 4;
  int max_finished_jobs = 16;
  int max_progress_events = 256;
};

/// queued → running → done | failed | cancelled (a cancelled running job ends as done with
/// status interrupted when it had found something, cancelled otherwise).
enum class JobState { kQueued, kRunning, kDone, kFailed, kCancelled };
[[nodiscard]] const char* to_string(JobState s) noexcept;

class JobManager {
 public:
  explicit JobManager(JobLimits limits);
  ~JobManager();  ///< shutdown()
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  /// Queues an optimisation. Returns its id, or nothing when max_jobs are queued or running (or
  /// the manager is shutting down).
  [[nodiscard]] std::optional<std::string> submit(api::OptimizeRequest request);

  /// {id, state, status, message, progress {seconds, incumbent, bound, gap, nodes, phase},
  /// events (progress reports so far), history [{seconds, incumbent, bound}] (the last
  /// max_progress_events), result (the `dodeca optimize --json` object) when done, error {kind,
  /// message} when failed}; nothing for an unknown id.
  [[nodiscard]] std::optional<nlohmann::json> status(const std::string& id) const;

  /// Asks a job to stop (a queued one is cancelled at once). False for an unknown id.
  bool cancel(const std::string& id);

  /// Waits until job `id` has changed since `version` (or `timeout`), then returns its status
  /// (without history) and its current version; nothing for an unknown id.
  struct Update {
    nlohmann::json status;
    std::uint64_t version = 0;
    bool finished = false;
  };
  [[nodiscard]] std::optional<Update> wait(const std::string& id, std::uint64_t version,
                                           std::chrono::milliseconds timeout) const;

  /// Cancels every job (queued and running) and joins the worker; returns how many jobs were
  /// cancelled. Idempotent.
  int shutdown();

  /// Jobs queued or running.
  [[nodiscard]] int active() const;

 private:
  struct Job;
  void run();
  void finish(Job& job, std::unique_lock<std::mutex>& lock);
  [[nodiscard]] nlohmann::json status_locked(const Job& job, bool history) const;
  [[nodiscard]] int active_running() const;  ///< with mutex_ held

  JobLimits limits_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::deque<std::string> finished_;  ///< ids in order of finishing
  std::uint64_t next_id_ = 1;
  bool stopping_ = false;
  int cancelled_on_shutdown_ = 0;
  std::thread worker_;
};

}  // namespace dodeca::server
