// dodeca-mpi under mpirun: the island search is reproducible (fixed seed, ranks, iterations and
// rounds), one rank equals the single-process CLI, two ranks are never worse than rank 0 alone,
// and a rank that fails ends every rank with a message naming it (no hang).

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"
#include "mpi_runner.hpp"

namespace {

using dodeca::testing::run_cli;
using dodeca::testing::run_mpi;

/// The reproducible budget: one thread per rank, fixed seed, iterations and rounds.
const std::string kArgs = "optimize --modules 6 --dof 6 --objective torque --threads 1 --seed 5 --iterations 3000 "
                          "--time-limit 100000 --json --quiet";

TEST(MpiOptimize, OneRankEqualsTheCliAndTwoRanksAreReproducibleAndNoWorse) {
  const auto cli = run_cli(kArgs + " --rounds 1");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const auto single = nlohmann::json::parse(cli.out);
  const auto one = run_mpi(1, kArgs + " --rounds 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto j1 = nlohmann::json::parse(one.out);
  EXPECT_EQ(j1["ranks"], 1);
  EXPECT_EQ(j1["config"]["modules"], single["config"]["modules"]);  // island 0 is the CLI's search
  EXPECT_DOUBLE_EQ(j1["value"].get<double>(), single["value"].get<double>());
  // Two islands, one exchange at the end: rank 0's island is the one above, so never worse.
  const auto a = run_mpi(2, kArgs + " --rounds 1");
  const auto b = run_mpi(2, kArgs + " --rounds 1");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["ranks"], 2);
  EXPECT_GE(ja["value"].get<double>(), single["value"].get<double>() * (1.0 - 1e-12));
  EXPECT_EQ(ja["config"]["modules"], jb["config"]["modules"]);
  EXPECT_DOUBLE_EQ(ja["value"].get<double>(), jb["value"].get<double>());
  EXPECT_GT(ja["evaluations_all_ranks"].get<long long>(), ja["evaluations"].get<long long>());
  EXPECT_TRUE(ja["recheck"]["agrees"].get<bool>());
}

TEST(MpiOptimize, ExchangesBetweenRoundsAreReproducible) {
  // Three rounds: after each one every rank continues from the best over both islands.
  const auto a = run_mpi(2, kArgs + " --rounds 3");
  const auto b = run_mpi(2, kArgs + " --rounds 3");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["rounds"], 3);
  EXPECT_EQ(ja["status"], "feasible");
  EXPECT_EQ(ja["config"]["modules"], jb["config"]["modules"]);
  EXPECT_DOUBLE_EQ(ja["value"].get<double>(), jb["value"].get<double>());
  // Never worse than the single round of the same islands (round 0 is that run).
  const auto one_round = run_mpi(2, kArgs + " --rounds 1");
  ASSERT_EQ(one_round.exit_code, 0) << one_round.err;
  EXPECT_GE(ja["value"].get<double>(), nlohmann::json::parse(one_round.out)["value"].get<double>() * (1.0 - 1e-12));
}

TEST(MpiOptimize, AFailingRankEndsEveryRankWithItsMessage) {
  // Rank 0 reads a valid start, rank 1 a missing file ({rank} in --start): rank 1 reports and
  // aborts the run while rank 0 is searching; non-zero exit, no hang.
  dodeca::testing::expect_missing_start_on_rank_1_ends_every_rank(
      "--modules 6 --dof 6 --threads 1 --iterations 100000000 --time-limit 100000");
  // Bad input on every rank (a MIP run is one process): exit 2.
  const auto mip = run_mpi(2, "optimize --modules 6 --method mip");
  EXPECT_NE(mip.exit_code, 0);
  EXPECT_NE(mip.err.find("the multi-process (island) search is --method search"), std::string::npos) << mip.err;
}

}  // namespace
