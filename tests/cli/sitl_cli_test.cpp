// `dodeca sitl` as a process: ArduPilot's side flies it over UDP, Ctrl-C ends it with exit code
// 130, the CSV log complete and the counts on stderr; `--help` documents the verb.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <sstream>

#include "../support/ardupilot_json_client.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using dodeca::test::ArduPilotJsonClient;

TEST(CliSitl, FliesThenStopsOnSigintWithTheLogCompleteAnd130) {
  const fs::path tmp = fs::temp_directory_path() / ("dodeca-sitl-cli-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const fs::path log = tmp / "flight.csv", err = tmp / "err.txt", out = tmp / "out.txt";
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    const std::string log_arg = log.string();
    std::vector<char*> argv{const_cast<char*>(DODECA_CLI), const_cast<char*>("sitl"), const_cast<char*>("quadrotor"),
                            const_cast<char*>("--port"), const_cast<char*>("0"), const_cast<char*>("--log"),
                            const_cast<char*>(log_arg.c_str()), nullptr};
    ::execv(DODECA_CLI, argv.data());
    std::_Exit(127);
  }
  // The port from the status line "listening on 127.0.0.1:PORT (UDP)".
  int port = 0;
  const std::regex listening("listening on 127\\.0\\.0\\.1:(\\d+)");
  for (int k = 0; k < 300 && port == 0; ++k) {
    ::usleep(100000);
    std::smatch m;
    const std::string e = dodeca::testing::read_file(err);
    if (std::regex_search(e, m, listening)) port = std::stoi(m[1]);
  }
  if (port == 0) ::kill(pid, SIGKILL);
  ASSERT_NE(port, 0) << dodeca::testing::read_file(err);
  {
    ArduPilotJsonClient c(port);
    for (int i = 0; i < 4; ++i) c.servos[i] = 1000;
    for (int k = 0; k < 240; ++k) ASSERT_TRUE(c.update());
    EXPECT_FLOAT_EQ(c.state.imu.accel_body.z, -9.80665f);
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::string e = dodeca::testing::read_file(err);
  ASSERT_TRUE(WIFEXITED(status)) << e;
  EXPECT_EQ(WEXITSTATUS(status), 130) << e;
  EXPECT_NE(e.find("connected: ArduPilot at 127.0.0.1:"), std::string::npos) << e;
  EXPECT_NE(e.find("frame rate 1200 Hz, 16 channels"), std::string::npos) << e;
  EXPECT_NE(e.find("interrupted: 240 packets, 240 frames at 1200 Hz, 0 resent, 0 restarts, 0 dropped"),
            std::string::npos)
      << e;
  std::istringstream rows(dodeca::testing::read_file(log));
  int lines = 0;
  for (std::string line; std::getline(rows, line);) ++lines;
  EXPECT_EQ(lines, 241) << "a header and one row per frame";
  fs::remove_all(tmp);
}

TEST(CliSitl, HelpNamesTheProtocolAndItsOptions) {
  const auto r = dodeca::testing::run_cli("sitl --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"--port", "--address", "--engine", "--wake", "--motor-tau", "--pwm-min", "--pwm-max",
                        "--idle-timeout", "--log", "JSON:127.0.0.1", "exit 130"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

}  // namespace
