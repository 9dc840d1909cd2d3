#include "bounded_call.hpp"

#include <thread>

#include "dodeca/api/json.hpp"

namespace dodeca::server {

nlohmann::json BoundedCalls::run(std::function<nlohmann::json()> fn, std::chrono::duration<double> limit) {
  struct Call {
    std::mutex mutex;
    std::condition_variable done_cv;
    bool done = false;
    nlohmann::json result;
    std::exception_ptr error;
  };
  auto call = std::make_shared<Call>();
  {
    std::lock_guard lock(state_->mutex);
    if (state_->running >= max_running_)
      throw Busy("the server is busy: " + std::to_string(state_->running) + " computations running");
    ++state_->running;
  }
  std::thread([call, state = state_, fn = std::move(fn)] {
    nlohmann::json r;
    std::exception_ptr e;
    try {
      r = fn();
    } catch (...) {
      e = std::current_exception();
    }
    // The slot is released before the caller is woken: a client that sends its next request
    // as soon as it has the answer must not find its own finished call still counted (the load
    // test saw "busy: 8 computations running" from 4 clients).
    {
      std::lock_guard lock(state->mutex);
      --state->running;
    }
    state->idle.notify_all();
    {
      std::lock_guard lock(call->mutex);
      call->result = std::move(r);
      call->error = e;
      call->done = true;
    }
    call->done_cv.notify_all();
  }).detach();
  std::unique_lock lock(call->mutex);
  if (!call->done_cv.wait_for(lock, limit, [&] { return call->done; }))
    throw TimeLimitExceeded("the request took longer than the server's limit of " + api::plain(limit.count()) +
                            " s (--request-time-limit)");
  if (call->error) std::rethrow_exception(call->error);
  return std::move(call->result);
}

void BoundedCalls::drain() {
  std::unique_lock lock(state_->mutex);
  state_->idle.wait(lock, [&] { return state_->running == 0; });
}

}  // namespace dodeca::server
