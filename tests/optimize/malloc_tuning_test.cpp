// tune_allocator_for_solvers: a worker thread that allocates, touches and frees solver-sized
// workspaces over and over (the pattern of Clp's factorization arrays) faults its pages in once
// with the setting, and again after every free without it. Each variant runs in its own forked
// process, because the setting is process-wide and cannot be undone.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <thread>

#include "dodeca/optimize/malloc_tuning.hpp"

namespace dodeca::optimize {
namespace {

/// Minor page faults of a worker thread that allocates three 600 KB blocks, writes every byte and
/// frees them, `rounds` times (three blocks, so that the freed top of the thread's heap exceeds
/// glibc's default trim threshold even after it has adapted to blocks of this size).
long worker_faults(int rounds) {
  long faults = -1;
  std::thread worker([&] {
    rusage before{}, after{};
    getrusage(RUSAGE_THREAD, &before);
    constexpr std::size_t kBlock = 600 * 1024;
    for (int r = 0; r < rounds; ++r) {
      void* blocks[3];
      for (auto& b : blocks) {
        b = std::malloc(kBlock);
        if (b == nullptr) return;
        std::memset(b, r & 0xff, kBlock);
      }
      for (auto* b : blocks) std::free(b);
    }
    getrusage(RUSAGE_THREAD, &after);
    faults = after.ru_minflt - before.ru_minflt;
  });
  worker.join();
  return faults;
}

/// worker_faults in a forked child, with or without the setting first; −1 if the child failed,
/// −2 if the setting is not available.
long faults_in_child(bool tuned, int rounds) {
  int fd[2];
  if (pipe(fd) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    long f = -2;
    if (!tuned || tune_allocator_for_solvers()) f = worker_faults(rounds);
    const bool written = write(fd[1], &f, sizeof f) == static_cast<ssize_t>(sizeof f);
    _exit(written ? 0 : 1);
  }
  close(fd[1]);
  long f = -1;
  if (pid < 0 || read(fd[0], &f, sizeof f) != static_cast<ssize_t>(sizeof f)) f = -1;
  close(fd[0]);
  int status = 0;
  if (pid > 0) waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? f : -1;
}

TEST(MallocTuning, FreedSolverWorkspacesStayMapped) {
  constexpr int kRounds = 200;
  const long tuned = faults_in_child(true, kRounds);
  if (tuned == -2) GTEST_SKIP() << "this C library (or a sanitizer's allocator) has no mallopt thresholds";
  const long untuned = faults_in_child(false, kRounds);
  ASSERT_GE(tuned, 0);
  ASSERT_GE(untuned, 0);
  // 1800 KB are about 450 pages: touched once with the setting, nearly every round without it.
  const long pages = 3 * 600 * 1024 / 4096;
  EXPECT_GT(untuned, kRounds * pages / 2) << "glibc's default no longer trims this pattern: the test says nothing";
  EXPECT_LT(tuned, 4 * pages) << "the freed blocks were handed back to the kernel and faulted in again";
}

}  // namespace
}  // namespace dodeca::optimize
