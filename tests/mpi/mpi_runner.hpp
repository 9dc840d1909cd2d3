#pragma once
// Runs dodeca-mpi under mpirun for the MPI tests: as root in CI containers, with more ranks than
// cores, and under `timeout`, so that a hang (ranks blocked in a collective) fails the test.

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_runner.hpp"

namespace dodeca::testing {

/// A hang would take minutes (ranks blocked in a collective); `timeout` turns one into a failure.
inline constexpr int kHangSeconds = 300;

/// Runs `mpirun -np <np> dodeca-mpi <args>` (as root in CI containers, more ranks than cores).
inline CliResult run_mpi(int np, const std::string& args) {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path();
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(std::rand());
  const auto out = dir / ("dodeca_mpi_out_" + tag), err = dir / ("dodeca_mpi_err_" + tag);
  // Under `make sanitize`: Open MPI's libraries are built without frame pointers, so the fast
  // unwinder stops at their first frame and LeakSanitizer cannot match the suppressions (by
  // library) of their start-up allocations; the slow unwinder sees the whole stack. Ignored by
  // an uninstrumented build.
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string env = "ASAN_OPTIONS='" + std::string(asan ? asan : "") + ":fast_unwind_on_malloc=0' ";
  const std::string cmd = env + "timeout " + std::to_string(kHangSeconds) + " " + DODECA_MPIEXEC +
                          " --allow-run-as-root --oversubscribe -np " + std::to_string(np) + " " + DODECA_MPI_CLI +
                          " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

/// Two ranks of `optimize <args> --start DIR/start_{rank}.json` where only rank 0's start exists
/// (rank 1's is missing): rank 1 reports and ends every rank while rank 0 works; non-zero exit,
/// no hang, the message naming rank 1 and its file.
inline void expect_missing_start_on_rank_1_ends_every_rank(const std::string& args) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dodeca_mpi_start_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto made = run_cli("optimize --modules 6 --dof 6 --iterations 300 --quiet -o " + (dir / "start_0.json").string());
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_mpi(2, "optimize " + args + " --start " + (dir / "start_{rank}.json").string());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(r.exit_code, 0) << r.err;
  EXPECT_LT(wall, kHangSeconds - 1.0);
  EXPECT_NE(r.err.find("dodeca-mpi: rank 1 of 2: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("start_1.json"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace dodeca::testing
