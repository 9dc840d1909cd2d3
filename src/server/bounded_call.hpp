#pragma once
// A computation with a wall-clock limit for the caller: it runs on its own thread; the caller
// waits at most the limit and then gets TimeLimitExceeded while the computation (bounded by the
// request limits) finishes in the background. The number running at once is bounded.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace dodeca::server {

/// The caller's limit passed before the computation ended.
class TimeLimitExceeded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// Too many computations are running (including ones whose callers gave up).
class Busy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class BoundedCalls {
 public:
  explicit BoundedCalls(int max_running) : state_(std::make_shared<State>()), max_running_(max_running) {}
  /// Runs `fn` and returns its result, rethrowing its exception. @throws TimeLimitExceeded after
  /// `limit`; Busy when max_running computations are running already.
  nlohmann::json run(std::function<nlohmann::json()> fn, std::chrono::duration<double> limit);
  /// Waits until no computation is running (the server's shutdown).
  void drain();

 private:
  struct State {
    std::mutex mutex;
    std::condition_variable idle;
    int running = 0;
  };
  std::shared_ptr<State> state_;
  int max_running_;
};

}  // namespace dodeca::server
