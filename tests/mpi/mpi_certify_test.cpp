// dodeca-mpi --method certify under mpirun: ranks sharing the branch and bound prove the value and
// status of the single-process CLI (one thread or two per rank), report the nodes summed over the
// ranks with every rank's share, prove an infeasibility once (exit 3, no abort), refuse a
// checkpoint over ranks, and a rank that fails ends every rank with its message (no hang).

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"
#include "mpi_runner.hpp"

namespace {

namespace fs = std::filesystem;
using dodeca::testing::run_cli;
using dodeca::testing::run_mpi;

// Both runs score the optimum with the same certified Lawson bracket (1e-10).
constexpr double kSameOptimum = 1e-8;

/// A certification of a few seconds: 161 animal orbits of 4 modules, from no incumbent.
const std::string kCertify = "optimize --modules 4 --dof 4 --method certify --warm-start 0 --json --quiet";

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(MpiCertify, RanksProveTheValueAndStatusOfTheCli) {
  const auto cli = run_cli(kCertify + " --threads 1");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const auto single = nlohmann::json::parse(cli.out);
  ASSERT_EQ(single["status"], "optimal");
  const double value = single["value"].get<double>();
  for (const auto& [np, threads] : {std::pair{1, 1}, std::pair{2, 1}, std::pair{2, 2}}) {
    const auto r = run_mpi(np, kCertify + " --threads " + std::to_string(threads));
    ASSERT_EQ(r.exit_code, 0) << np << " ranks: " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const std::string at = std::to_string(np) + " ranks, " + std::to_string(threads) + " threads";
    EXPECT_EQ(j["status"], "optimal") << at;
    EXPECT_NEAR(j["value"].get<double>(), value, kSameOptimum * value) << at;
    EXPECT_GE(j["bound"].get<double>(), j["value"].get<double>()) << at;
    EXPECT_LE(j["gap"].get<double>(), 1e-6) << at;
    EXPECT_TRUE(j["recheck"]["agrees"].get<bool>()) << at;
    EXPECT_EQ(j["ranks"], np) << at;
    EXPECT_EQ(j["animals"], single["animals"]) << at;
    // nodes is the whole proof's (summed over the ranks), nodes_per_rank every rank's share.
    const auto per_rank = j["nodes_per_rank"].get<std::vector<long long>>();
    const auto explored = j["animals_explored_per_rank"].get<std::vector<long long>>();
    ASSERT_EQ(per_rank.size(), static_cast<std::size_t>(np)) << at;
    ASSERT_EQ(explored.size(), static_cast<std::size_t>(np)) << at;
    long long sum = 0;
    for (int k = 0; k < np; ++k) {
      EXPECT_GT(per_rank[static_cast<std::size_t>(k)], 0) << at << ", rank " << k;
      EXPECT_GT(explored[static_cast<std::size_t>(k)], 0) << at << ", rank " << k;
      sum += per_rank[static_cast<std::size_t>(k)];
    }
    EXPECT_EQ(j["nodes"].get<long long>(), sum) << at;
    EXPECT_EQ(j["nodes_all_ranks"].get<long long>(), sum) << at;
    // One rank is the CLI's run: the same tree.
    if (np == 1 && threads == 1) {
      EXPECT_EQ(j["nodes"], single["nodes"]);
    }
  }
}

TEST(MpiCertify, AnInfeasibilityIsProvenOnceWithoutAnAbort) {
  // No 4-module candidate has 100 N m of torque authority: every leaf is scored and fails it.
  const std::string args = "optimize --modules 4 --dof 4 --method certify --warm-start 0 --threads 1 --quiet "
                           "--min-authority torque_3d=100";
  const auto cli = run_cli(args);
  ASSERT_EQ(cli.exit_code, 3) << cli.err;
  const auto r = run_mpi(2, args);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(count(r.err, "dodeca-mpi: infeasible: optimize --method certify: no candidate of 4 modules"), 1U) << r.err;
  EXPECT_EQ(r.err.find("MPI_ABORT"), std::string::npos) << r.err;
}

TEST(MpiCertify, CheckpointsAreRefusedOverRanks) {
  const auto r = run_mpi(2, kCertify + " --threads 1 --checkpoint " +
                                (fs::temp_directory_path() / "dodeca_mpi_unused_checkpoint.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--checkpoint: not supported over more than one rank"), std::string::npos) << r.err;
}

TEST(MpiCertify, AFailingRankEndsEveryRankWithItsMessage) {
  // Rank 0 reads a valid start and certifies 6 modules (minutes), rank 1's start is missing
  // ({rank} in --start): rank 1 reports and aborts the run; non-zero exit, no hang.
  dodeca::testing::expect_missing_start_on_rank_1_ends_every_rank(
      "--modules 6 --dof 6 --method certify --threads 1 --time-limit 100000");
}

}  // namespace
