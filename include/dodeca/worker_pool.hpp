#pragma once
/// @file
/// Runs a fixed number of workers on threads while the calling thread reports progress: the
/// pattern of every long, parallel computation in dodeca (exact global authority, the per-member
/// solves of sigma2). Header-only.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dodeca {

/// How often the calling thread wakes to call `poll` while workers run.
inline constexpr std::chrono::milliseconds kProgressPollInterval{200};

/// Calls worker(0) … worker(nthreads − 1), each on its own thread, and returns when all have
/// returned. While they run, the calling thread calls `poll` (when given) every
/// kProgressPollInterval and once more at the end. With one worker and no `poll`, the worker runs
/// on the calling thread. Workers share their work through their own atomics; an exception
/// escaping a worker terminates (workers catch and record their failures).
inline void run_workers(int nthreads, const std::function<void(int)>& worker,
                        const std::function<void()>& poll = {}) {
  if (nthreads < 1) nthreads = 1;
  if (nthreads == 1 && !poll) {
    worker(0);
    return;
  }
  std::mutex mu;
  std::condition_variable cv;
  int running = nthreads;
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(nthreads));
  for (int t = 0; t < nthreads; ++t)
    pool.emplace_back([&, t] {
      worker(t);
      std::lock_guard<std::mutex> lock(mu);
      --running;
      cv.notify_all();
    });
  {
    std::unique_lock<std::mutex> lock(mu);
    while (running > 0) {
      cv.wait_for(lock, kProgressPollInterval, [&] { return running == 0; });
      if (poll) {
        lock.unlock();
        poll();
        lock.lock();
      }
    }
  }
  for (auto& th : pool) th.join();
}

}  // namespace dodeca
