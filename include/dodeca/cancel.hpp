#pragma once
/// @file Cooperative cancellation of long computations (optimisation, simulation, reports).
///
/// A CancelToken is a shared flag: copies refer to the same flag, so an options struct that holds
/// one can be copied into worker threads and still be cancelled by its owner (a Ctrl-C handler,
/// a Python KeyboardInterrupt, an HTTP "cancel job" request). A computation that honours it checks
/// `requested()` where it checks its time limit and then returns its best result so far with
/// SolveStatus::kInterrupted. A default-constructed token is never requested unless someone calls
/// request() on it or on a copy.

#include <atomic>
#include <memory>

namespace dodeca {

class CancelToken {
 public:
  CancelToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}

  /// Asks every computation holding this token (or a copy) to stop. Thread-safe.
  void request() const noexcept { flag_->store(true, std::memory_order_relaxed); }
  [[nodiscard]] bool requested() const noexcept { return flag_->load(std::memory_order_relaxed); }
  /// The flag itself (lock-free), for an async-signal-safe SIGINT handler that stores `true`.
  [[nodiscard]] std::atomic<bool>* flag() const noexcept { return flag_.get(); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler must be able to set the flag");

}  // namespace dodeca
