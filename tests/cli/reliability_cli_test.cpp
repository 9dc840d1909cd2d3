// Hostile input on every verb: the option catalogue tests/data/bad/options.tsv (each line a
// command, its exit code and a fragment of its message), files the loader must refuse, outputs
// that must not overwrite their input, and output files that are never left half-written.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <filesystem>
#include <algorithm>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "../support/synthetic_vehicles.hpp"

namespace dodeca {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::run_cli;

/// A fresh empty folder holding a copy of an example configuration as input.json.
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dodeca_reliability_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(fs::path(DODECA_SOURCE_DIR) / "examples" / "tetra-quad-tilted.json", d / "input.json");
  return d;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

int count_catalogue_lines(const fs::path& tsv) {
  std::ifstream in(tsv);
  std::string line;
  int n = 0;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++n;
  return n;
}

// options.tsv: ARGS <TAB> EXIT <TAB> FRAGMENT; @TMP@ is a scratch folder holding input.json.
TEST(CliReliability, OptionCatalogueExitsWithTheMessage) {
  const fs::path tmp = scratch("options");
  std::ifstream tsv(fs::path(DODECA_TEST_DATA) / "bad" / "options.tsv");
  ASSERT_TRUE(tsv);
  std::string line;
  int n = 0;
  while (std::getline(tsv, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto t1 = line.find('\t'), t2 = line.find('\t', t1 + 1);
    ASSERT_NE(t2, std::string::npos) << line;
    const std::string args = replace_all(line.substr(0, t1), "@TMP@", tmp.string());
    const std::string code = line.substr(t1 + 1, t2 - t1 - 1);
    const std::string fragment = replace_all(line.substr(t2 + 1), "@TMP@", tmp.string());
    const auto res = run_cli(args);
    EXPECT_EQ(std::to_string(res.exit_code), code) << args << "\n" << res.err;
    EXPECT_NE(res.err.find(fragment), std::string::npos) << args << "\nexpected: " << fragment << "\ngot: " << res.err;
    EXPECT_EQ(res.err.find("internal error"), std::string::npos) << args;
    ++n;
  }
  EXPECT_GE(n, 50);
  // The input was never overwritten by a command that named it as its output.
  EXPECT_EQ(read_file(tmp / "input.json"),
            read_file(fs::path(DODECA_SOURCE_DIR) / "examples" / "tetra-quad-tilted.json"));
  fs::remove_all(tmp);
}

TEST(CliReliability, TheCatalogueHasAtLeastEightyCases) {
  const fs::path dir = fs::path(DODECA_TEST_DATA) / "bad";
  EXPECT_GE(count_catalogue_lines(dir / "expected.tsv") + count_catalogue_lines(dir / "options.tsv"), 80);
}

TEST(CliReliability, DirectoriesAndOversizedFilesAreRefusedByName) {
  const fs::path tmp = scratch("files");
  auto res = run_cli("info " + tmp.string());
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_EQ(res.err, "dodeca: error: " + tmp.string() + ": is a directory, not a file\n");
  const fs::path big = tmp / "big.json";
  std::ofstream(big) << "{";
  fs::resize_file(big, (std::uintmax_t{64} << 20) + 1);  // sparse: no 64 MiB written to disk
  res = run_cli("info " + big.string());
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_EQ(res.err, "dodeca: error: " + big.string() + ": file is 67108865 bytes, more than the limit of 67108864 bytes\n");
  if (::geteuid() != 0) {  // root reads every file
    const fs::path locked = tmp / "locked.json";
    fs::copy_file(tmp / "input.json", locked);
    fs::permissions(locked, fs::perms::none);
    res = run_cli("info " + locked.string());
    EXPECT_EQ(res.exit_code, 2);
    EXPECT_EQ(res.err, "dodeca: error: " + locked.string() + ": cannot open file (Permission denied)\n");
  }
  fs::remove_all(tmp);
}

TEST(CliReliability, AFailedWriteLeavesNoFileBehind) {
  const fs::path tmp = scratch("atomic");
  // A missing folder is an error naming the option; a successful write leaves only the file.
  auto res = run_cli("export quadrotor --format urdf -o " + (tmp / "missing" / "q.urdf").string());
  EXPECT_EQ(res.exit_code, 2);
  res = run_cli("export quadrotor --format urdf -o " + (tmp / "q.urdf").string());
  ASSERT_EQ(res.exit_code, 0) << res.err;
  int files = 0;
  for (const auto& e : fs::directory_iterator(tmp)) {
    ++files;
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 2);  // input.json and q.urdf, no temporary file
  fs::remove_all(tmp);
}

// Ctrl-C during a long `simulate`: the run stops, the streamed CSV is completed with what was
// flown, the JSON says interrupted and the exit code is 130. The signal is sent once the CSV's
// temporary file has grown (the run is under way); no other timing assumption.
TEST(CliReliability, SigintEndsSimulateWithAPartialResultAnd130) {
  const fs::path tmp = scratch("sigint");
  const fs::path csv = tmp / "flight.csv", out = tmp / "out.json", err = tmp / "err.txt";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    ::execl(DODECA_CLI, DODECA_CLI, "simulate", "quadrotor", "--duration", "80000", "--csv", csv.c_str(), "--json",
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  constexpr int kMaxWaitSeconds = 120;  // for the run to write its first 100 kB
  bool running = false;
  for (int k = 0; k < kMaxWaitSeconds * 10 && !running; ++k) {
    ::usleep(100000);
    for (const auto& e : fs::directory_iterator(tmp))
      if (e.path().filename().string().rfind(".flight.csv.tmp-", 0) == 0 && fs::file_size(e.path()) > 100000)
        running = true;
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(running) << read_file(err);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_file(err);
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_LT(j["samples_recorded"].get<long>(), 8000001);  // fewer than the full run's samples
  // The CSV holds every sample taken, one line each after the header.
  std::ifstream in(csv);
  long lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_EQ(lines, j["samples_recorded"].get<long>() + 1);
  EXPECT_NE(read_file(err).find("interrupted; the output is partial"), std::string::npos) << read_file(err);
  fs::remove_all(tmp);
}

/// A configuration file of n modules: the first n lattice sites (i + j + k even, |i|,|j|,|k| ≤ 6)
/// by distance to the origin, rotors cycling through the directions tilted at most 41.8 deg (6DOF),
/// alternating spins.
fs::path write_block(const fs::path& dir, int n) {
  const std::vector<LatticePoint> pts = dodeca::testing::nearest_lattice_sites(n, 6);
  const std::vector<Vector3> dirs = dodeca::testing::low_tilt_rotor_directions();
  nlohmann::json modules = nlohmann::json::array();
  for (int m = 0; m < n; ++m) {
    const auto& p = pts[static_cast<std::size_t>(m)];
    const Vector3& e = dirs[static_cast<std::size_t>(m) % dirs.size()];
    modules.push_back({{"lattice", {p[0], p[1], p[2]}}, {"rotor", {e.x(), e.y(), e.z()}},
                       {"spin", m % 2 == 0 ? "ccw" : "cw"}});
  }
  const fs::path f = dir / ("block-" + std::to_string(n) + ".json");
  std::ofstream(f) << nlohmann::json{{"format", "dodeca-config"}, {"version", 1}, {"name", "block"},
                                     {"modules", modules}}.dump(1);
  return f;
}

/// Starts DODECA_CLI with `args`, stdout and stderr to files; waits (at most kMaxWaitSeconds) until
/// stderr contains `marker`, sends SIGINT and returns the wait status. `seen` says whether the
/// marker appeared (the signal is sent in any case, so that a missing marker cannot hang the test).
int interrupt_when(const std::vector<std::string>& args, const fs::path& out, const fs::path& err,
                   const std::string& marker, bool& seen) {
  constexpr int kMaxWaitSeconds = 300;
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    std::vector<char*> argv{const_cast<char*>(DODECA_CLI)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(DODECA_CLI, argv.data());
    std::_Exit(127);
  }
  seen = false;
  for (int k = 0; k < kMaxWaitSeconds * 10 && !seen; ++k) {
    ::usleep(100000);
    seen = read_file(err).find(marker) != std::string::npos;
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// Ctrl-C during allocate's exact global authority (a 100-module 6DOF vehicle, C(100, 5) subsets,
// tens of seconds): the enumeration stops, the certified bracket so far is printed with
// "interrupted": true, and the exit code is 130. Sent once the progress line shows (after 1 s).
TEST(CliReliability, SigintStopsTheGlobalAuthorityWithItsBracketAnd130) {
  const fs::path tmp = scratch("sigint-allocate");
  const fs::path cfg = write_block(tmp, 100), out = tmp / "out.json", err = tmp / "err.txt";
  bool seen = false;
  const int status = interrupt_when({"allocate", cfg.string(), "--json"}, out, err, "global authority: ", seen);
  ASSERT_TRUE(seen) << read_file(err);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_file(err);
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_TRUE(j["interrupted"].get<bool>());
  ASSERT_TRUE(j["global_authority"].is_object()) << j.dump();
  EXPECT_FALSE(j["global_authority"]["exact"].get<bool>());
  // A bracket: the certified lower bound below the certified upper bound, axis by axis.
  for (const char* axis : {"torque_3d", "thrust_3d", "fz", "tz"})
    EXPECT_LE(j["global_authority"][axis].get<double>(), j["global_authority_upper"][axis].get<double>() + 1e-12)
        << axis;
  EXPECT_NE(read_file(err).find("interrupted; the output is partial"), std::string::npos) << read_file(err);
  fs::remove_all(tmp);
}

// Ctrl-C during structure's member solves (a 1000-module frame, 30,000 members): the solves stop,
// sigma1 and sigma2 over the members solved are printed with "interrupted": true, exit 130.
TEST(CliReliability, SigintStopsStructureWithSigma2SoFarAnd130) {
  const fs::path tmp = scratch("sigint-structure");
  const fs::path cfg = write_block(tmp, 1000), out = tmp / "out.json", err = tmp / "err.txt";
  bool seen = false;
  const int status = interrupt_when({"structure", cfg.string(), "--json"}, out, err, "structure: sigma2", seen);
  ASSERT_TRUE(seen) << read_file(err);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_file(err);
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_FALSE(j["sigma2_certified"].get<bool>());
  EXPECT_GT(j["sigma1"].get<double>(), 0.0);
  const int solved = j["solver"]["members_solved"].get<int>();
  EXPECT_GT(solved, 0);
  EXPECT_LT(solved, j["members"].get<int>());
  EXPECT_GT(j["sigma2"].get<double>(), 0.0);  // the largest over the members solved
  EXPECT_NE(read_file(err).find("interrupted; the output is partial"), std::string::npos) << read_file(err);
  fs::remove_all(tmp);
}

// Ctrl-C during report: the section under way finishes, the page is written with the sections
// done and a "partial" notice, "interrupted": true, exit 130. Sent once the first section's first
// picture exists.
TEST(CliReliability, SigintEndsReportWithThePagesDoneAnd130) {
  const fs::path tmp = scratch("sigint-report");
  const fs::path dir = tmp / "out", out = tmp / "out.json", err = tmp / "err.txt";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    ::execl(DODECA_CLI, DODECA_CLI, "report", "--out", dir.c_str(), "--json", static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  constexpr int kMaxWaitSeconds = 300;  // for the first picture
  bool started = false;
  for (int k = 0; k < kMaxWaitSeconds * 10 && !started; ++k) {
    ::usleep(100000);
    if (fs::is_directory(dir))
      for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind("overview_", 0) == 0) started = true;
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(started) << read_file(err);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_file(err);
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_GE(j["sections"].size(), 1u);
  EXPECT_EQ(j["sections"][0]["title"], "Configurations");
  EXPECT_NE(read_file(dir / "report.html").find("Partial report:"), std::string::npos);
  fs::remove_all(tmp);
}

// A verb that does not stop cooperatively is ended by the first Ctrl-C (the default action): a
// Ctrl-C is never swallowed. `info` on a FIFO blocks in open() until a writer appears; if the
// signal were swallowed the test would unblock it by opening the FIFO itself (the run then ends
// with a parse error, not by the signal, and the test fails instead of hanging).
TEST(CliReliability, SigintEndsAVerbThatCannotStopCleanlyAtOnce) {
  const fs::path tmp = scratch("sigint-info");
  const fs::path fifo = tmp / "config.json", out = tmp / "out.txt", err = tmp / "err.txt";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    ::execl(DODECA_CLI, DODECA_CLI, "info", fifo.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  ::usleep(500000);  // the handler is installed before the file is opened; either way the result is the same
  ::kill(pid, SIGINT);
  int status = 0;
  constexpr int kMaxWaitSeconds = 30;
  bool ended = false;
  for (int k = 0; k < kMaxWaitSeconds * 10 && !ended; ++k) {
    ended = ::waitpid(pid, &status, WNOHANG) == pid;
    if (!ended) ::usleep(100000);
  }
  if (!ended) {
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
    ::waitpid(pid, &status, 0);
  }
  EXPECT_TRUE(ended) << "the Ctrl-C was swallowed: " << read_file(err);
  ASSERT_TRUE(WIFSIGNALED(status)) << read_file(err);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace dodeca
