// `dodeca serve` as a process: it prints its URL, warns about a non-loopback --host, and Ctrl-C
// (SIGINT) stops it cleanly, cancelling a running optimisation through its CancelToken.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <regex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "test_server.hpp"

namespace dodeca::server::testing {
namespace {

/// A child process running `dodeca serve ARGS` with stdout on a pipe.
struct ServeProcess {
  pid_t pid = -1;
  int out = -1;
  std::string output;

  explicit ServeProcess(std::vector<std::string> args) {
    int fds[2];
    EXPECT_EQ(pipe(fds), 0);
    pid = fork();
    if (pid == 0) {
      dup2(fds[1], 1);
      dup2(fds[1], 2);
      close(fds[0]);
      std::vector<char*> argv{const_cast<char*>(DODECA_CLI), const_cast<char*>("serve")};
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(DODECA_CLI, argv.data());
      _exit(127);
    }
    close(fds[1]);
    out = fds[0];
  }
  /// Reads until `pattern` appears in the output or the stream ends.
  bool read_until(const std::regex& pattern) {
    char buf[512];
    while (!std::regex_search(output, pattern)) {
      const ssize_t n = read(out, buf, sizeof buf);
      if (n <= 0) return false;
      output.append(buf, static_cast<std::size_t>(n));
    }
    return true;
  }
  /// Waits for the exit (polling, at most `seconds`); -1 if it has not exited.
  int wait_exit(int seconds) {
    for (int i = 0; i < seconds * 10; ++i) {
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        char buf[512];
        ssize_t n;
        while ((n = read(out, buf, sizeof buf)) > 0) output.append(buf, static_cast<std::size_t>(n));
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return -1;
  }
  ~ServeProcess() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
    if (out >= 0) close(out);
  }
};

TEST(ServeCli, CtrlCCancelsTheRunningJobAndExitsCleanly) {
  ServeProcess p({"--port", "0"});
  const std::regex url(R"(designer at http://127\.0\.0\.1:([0-9]+)/)");
  ASSERT_TRUE(p.read_until(url)) << p.output;
  std::smatch m;
  std::regex_search(p.output, m, url);
  const int port = std::stoi(m[1]);
  httplib::Client c("127.0.0.1", port);
  const auto r = c.Post("/api/optimize", R"({"modules": 12, "iterations": 100000000, "time_limit": 300, "threads": 1})",
                        "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202);
  const std::string id = nlohmann::json::parse(r->body)["id"];
  for (int i = 0; i < 300; ++i) {  // until it runs (at most 30 s)
    const auto st = c.Get(("/api/jobs/" + id).c_str());
    if (st && nlohmann::json::parse(st->body)["state"] == "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(kill(p.pid, SIGINT), 0);
  // The search checks its CancelToken where it checks its time limit; 60 s is a generous bound.
  EXPECT_EQ(p.wait_exit(60), 0) << p.output;
  EXPECT_NE(p.output.find("dodeca serve: stopped (1 optimisation job(s) cancelled)"), std::string::npos) << p.output;
}

TEST(ServeCli, NonLoopbackHostPrintsAWarning) {
  // 192.0.2.1 (TEST-NET-1) is on no machine: the warning comes first, then binding fails.
  ServeProcess p({"--host", "192.0.2.1", "--port", "0"});
  EXPECT_EQ(p.wait_exit(30), 2) << p.output;
  EXPECT_NE(p.output.find("warning: --host 192.0.2.1 is not a loopback address"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("cannot listen there"), std::string::npos) << p.output;
}

TEST(ServeCli, LoopbackHostPrintsNoWarning) {
  ServeProcess p({"--port", "0"});
  ASSERT_TRUE(p.read_until(std::regex("Ctrl-C stops"))) << p.output;
  EXPECT_EQ(p.output.find("warning"), std::string::npos) << p.output;
  kill(p.pid, SIGTERM);
  EXPECT_EQ(p.wait_exit(30), 0) << p.output;
}

}  // namespace
}  // namespace dodeca::server::testing
