// `dodeca optimize` end to end: JSON contract, the output file is a valid configuration whose
// authority recomputed by the allocation code equals the reported value, exit codes.

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <sstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "dodeca/allocation/programs.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/enumerate.hpp"
#include "dodeca/optimize/mip.hpp"

namespace {

/// Wall-clock slack over --time-limit that still counts as "ended, no hang" under CI load: the
/// model build before the limit applies is not interruptible (measured 89 s under `ctest -j2` on
/// 2 shared cores at load 5); a hang would run into ctest's timeout.
constexpr double kNoHangSlackSeconds = 300.0;

using dodeca::testing::run_cli;

TEST(OptimizeCli, SearchTwelveModulesSixDofTorque) {
  const auto out = std::filesystem::temp_directory_path() / "dodeca_opt_best.json";
  const auto r = run_cli("optimize --modules 12 --dof 6 --objective torque --method search --iterations 300 "
                         "--threads 2 --seed 3 --time-limit 60 --json -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"objective", "value", "status", "bound", "gap", "seconds", "config"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["objective"], "torque");
  EXPECT_EQ(j["status"], "feasible");
  EXPECT_TRUE(j["recheck"]["agrees"].get<bool>());
  EXPECT_NE(r.err.find("[optimize search]"), std::string::npos);  // progress line
  // Independent recomputation from the written file: Program III.3 (Ipopt) with Q = S_torque.
  const dodeca::Configuration c = dodeca::load_config_file(out.string());
  EXPECT_EQ(c.size(), 12);
  EXPECT_EQ(dodeca::degrees_of_freedom(dodeca::actuation_matrix(c)), 6);
  const auto p = dodeca::allocation::prepare(dodeca::allocation::make_problem(c));
  const auto ip = dodeca::allocation::largest_ellipse(
      p, dodeca::allocation::subspace_projector(dodeca::allocation::Subspace::kTorque3d));
  EXPECT_NEAR(ip.radius, j["value"].get<double>(), 1e-6 * ip.radius);
  // The file equals the "config" object.
  EXPECT_EQ(dodeca::config_to_json(c)["modules"], j["config"]["modules"]);
  std::filesystem::remove(out);
}

TEST(OptimizeCli, AnytimeSearchSpendsTheTimeLimitAndExitsZero) {
  // Without --iterations the search runs rounds until --time-limit; ending there is the normal
  // end (status limit, exit 0). Only what holds at any machine speed is checked.
  const auto r = run_cli("optimize --modules 4 --dof 4 --time-limit 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "limit");
  EXPECT_GE(j["rounds"].get<int>(), 1);
  EXPECT_GE(j["seconds"].get<double>(), 2.0);
  EXPECT_LE(j["time_to_best_s"].get<double>(), j["seconds"].get<double>());
  EXPECT_TRUE(j["recheck"]["agrees"].get<bool>());
  EXPECT_NE(r.err.find("[optimize search]"), std::string::npos);
}

TEST(OptimizeCli, BudgetOptionsAreRangeChecked) {
  const std::pair<const char*, const char*> cases[] = {
      {"--rounds -1", "--rounds: -1 is out of range (allowed 0 to 1000000)"},
      {"--rounds 1000001", "--rounds: 1000001 is out of range (allowed 0 to 1000000)"},
      {"--iterations 0", "--iterations: 0 is out of range (allowed 1 to 1000000000000)"},
      {"--node-limit -5", "--node-limit: -5 is out of range (allowed 0 to 2000000000)"},
      {"--start-samples -1", "--start-samples: -1 is out of range (allowed 0 to 1000000000)"},
  };
  for (const auto& [opt, msg] : cases) {
    const auto r = run_cli(std::string("optimize --modules 6 --quiet ") + opt);
    EXPECT_EQ(r.exit_code, 2) << opt;
    EXPECT_NE(r.err.find(msg), std::string::npos) << opt << ": " << r.err;
  }
}

TEST(OptimizeCli, MipSixModulesWarmStartBoundAndRecheck) {
  // --method mip: the warm start (search, else the C3v-symmetric sampler) gives Cbc an incumbent,
  // the JSON carries status, bound, gap and the re-check, and the bound is above the value.
  // Machine-independent budgets: search iterations, C3v samples and Cbc nodes; the time limit is
  // out of reach. (4DOF: the 6DOF model of 6 modules spends about a minute in its root cut loop.)
  const auto r = run_cli("optimize --modules 6 --dof 4 --objective torque --method mip --iterations 2000 "
                         "--start-samples 3000 --node-limit 50 --time-limit 100000 --warm-start 1000 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"status", "bound", "gap", "recheck", "warm_start", "model_value", "nodes"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["status"] == "limit" || j["status"] == "optimal") << j["status"];
  EXPECT_TRUE(j["warm_start"]["used"].get<bool>()) << j["warm_start"].dump();
  // The budget (1000 s) is far from what 2000 iterations and 3000 samples take, and the total
  // time includes what the warm start spent.
  const double spent = j["warm_start"]["seconds_spent"].get<double>();
  EXPECT_EQ(j["warm_start"]["seconds"].get<double>(), 1000.0);
  EXPECT_GT(spent, 0.0);
  EXPECT_LT(spent, 1000.0);
  EXPECT_LE(spent, j["seconds"].get<double>());
  EXPECT_TRUE(j["recheck"]["agrees"].get<bool>());
  ASSERT_TRUE(j["bound"].is_number());
  EXPECT_GE(j["bound"].get<double>(), j["value"].get<double>());
  EXPECT_NEAR(j["gap"].get<double>(), j["bound"].get<double>() / j["value"].get<double>() - 1.0, 1e-9);
  // The model value of the incumbent equals its exact re-score (cones exact at the incumbent).
  EXPECT_NEAR(j["model_value"].get<double>(), j["value"].get<double>(), 1e-6 * j["value"].get<double>());
  EXPECT_NE(r.err.find("[optimize mip]"), std::string::npos);  // progress line
}

TEST(OptimizeCli, MipProvesFourModules4DofWithTwoThreads) {
  // 4 modules in G_1 (13 sites), vertical rotors, wake exclusion: Cbc proves the optimum, equal
  // to exhaustive enumeration over every 4-module lattice animal (its optimum, the rhombus, has
  // a module adjacent to all others, so it lies in G_1).
  // --threads 2 drives the warm-start search; Cbc's own tree search stays on one thread (its
  // threaded mode aborts with lazy cuts, src/optimize/mip/cbc_run.cpp).
  const auto r = run_cli("optimize --modules 4 --dof 4 --method mip --threads 2 --iterations 2000 --node-limit 5000 "
                         "--time-limit 100000 --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_LE(j["gap"].get<double>(), 1e-6);
  EXPECT_TRUE(j["recheck"]["agrees"].get<bool>());
  // The root cut loop ran before Cbc, and its cuts are among the cone cuts.
  EXPECT_GT(j["root_cut_passes"].get<int>(), 0);
  EXPECT_GT(j["cone_cuts"].get<int>(), 0);
  dodeca::optimize::EnumerationOptions e;
  e.modules = 4;
  e.constraints.dof = 4;
  e.constraints.hover = dodeca::optimize::HoverMode::kUniform;
  e.constraints.allowed_rotors = {dodeca::geometry::up_direction()};
  const dodeca::optimize::EnumerationResult en = dodeca::optimize::enumerate(e);
  ASSERT_TRUE(en.found);
  EXPECT_NEAR(j["value"].get<double>(), en.score.value, 1e-8 * en.score.value);
}

TEST(OptimizeCli, CertifyProvesFourModules4DofEqualToEnumeration) {
  // The branch and bound over every 4-module animal, rotor and spin (min-norm hover input, wake
  // exclusion): status optimal with gap <= 1e-6, the exhaustive enumeration's optimum, re-checked.
  const auto r = run_cli("optimize --modules 4 --dof 4 --method certify --warm-start 0 --threads 2 "
                         "--time-limit 100000 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "certify");
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_LE(j["gap"].get<double>(), 1e-6);
  EXPECT_GE(j["bound"].get<double>(), j["value"].get<double>());
  EXPECT_TRUE(j["recheck"]["agrees"].get<bool>());
  EXPECT_TRUE(j["rotation_reduced"].get<bool>());
  EXPECT_EQ(j["animals"].get<long long>(), 161);
  EXPECT_NE(r.err.find("[optimize certify]"), std::string::npos);  // progress lines
  EXPECT_EQ(j["warm_start"]["seconds_spent"].get<double>(), 0.0);  // --warm-start 0: none
  dodeca::optimize::EnumerationOptions e;
  e.modules = 4;
  e.constraints.dof = 4;
  e.max_candidates = 100'000'000;
  const dodeca::optimize::EnumerationResult en = dodeca::optimize::enumerate(e);
  ASSERT_TRUE(en.found);
  EXPECT_NEAR(j["value"].get<double>(), en.score.value, 1e-8 * en.score.value);
}

TEST(OptimizeCli, CertifyBadInput) {
  auto r = run_cli("optimize --modules 6 --method certify --objective power");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--method certify: objective: the certified branch and bound bounds the torque or thrust ball"),
            std::string::npos)
      << r.err;
  r = run_cli("optimize --modules 0 --method certify");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--modules: 0 is out of range"), std::string::npos) << r.err;
  r = run_cli("optimize --modules 6 --method certify --time-limit 10 --warm-start 10");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--warm-start: 10 s leaves no time for the branch and bound within --time-limit 10 s"),
            std::string::npos)
      << r.err;
}

TEST(OptimizeCli, CertifyAboveEightModulesGivesTheSearchTheLimitAndABound) {
  // Nine modules: no animal is enumerated, so the warm-start search takes the whole limit and the
  // result carries the all-animals bound (status limit, exit 0: a candidate was found).
  const auto r = run_cli("optimize --modules 9 --dof 6 --method certify --time-limit 3 --seed 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "limit");
  EXPECT_TRUE(j["bound_over_all_animals"].get<bool>());
  EXPECT_EQ(j["animals"], 0);
  EXPECT_DOUBLE_EQ(j["warm_start"]["seconds"].get<double>(), 3.0);
  ASSERT_TRUE(j["value"].is_number());
  EXPECT_GT(j["bound"].get<double>(), j["value"].get<double>());
  EXPECT_NEAR(j["gap"].get<double>(), 1.0 - j["value"].get<double>() / j["bound"].get<double>(), 1e-9);
  EXPECT_NE(j["message"].get<std::string>().find("all-animals bound"), std::string::npos) << j["message"];
}

TEST(OptimizeCli, CertifyCheckpointResumesToTheSameOptimum) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "dodeca_optimize_cli_checkpoint";
  fs::create_directories(dir);
  const std::string file = (dir / "four.json").string();
  fs::remove(file);
  const std::string certify = "optimize --modules 4 --dof 4 --method certify --warm-start 0 --threads 1 --json ";
  const auto first = run_cli(certify + "--checkpoint " + file);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_TRUE(fs::exists(file));
  const auto a = nlohmann::json::parse(first.out);
  EXPECT_EQ(a["checkpoint"], file);
  // Resumed from the finished proof's checkpoint: nothing is left to explore, the same optimum.
  const auto again = run_cli(certify + "--resume " + file);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto b = nlohmann::json::parse(again.out);
  EXPECT_EQ(b["status"], "optimal");
  EXPECT_EQ(b["resumed_animals"], a["animals"]);
  EXPECT_EQ(b["value"], a["value"]);
  EXPECT_EQ(b["nodes"].get<long long>(), 0);
  // Killed (SIGKILL: no chance to save) once its first checkpoint is there, the run resumes from
  // what was saved and proves the same optimum.
  const std::string killed = (dir / "killed.json").string();
  fs::remove(killed);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execl(DODECA_CLI, DODECA_CLI, "optimize", "--modules", "4", "--dof", "4", "--method", "certify", "--warm-start",
            "0", "--threads", "1", "--checkpoint", killed.c_str(), "--checkpoint-interval", "1",
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  for (int k = 0; k < 3000 && !fs::exists(killed); ++k) ::usleep(10000);
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ASSERT_TRUE(fs::exists(killed));
  const auto resumed = run_cli(certify + "--resume " + killed);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto c = nlohmann::json::parse(resumed.out);
  EXPECT_EQ(c["status"], "optimal");
  EXPECT_NEAR(c["value"].get<double>(), a["value"].get<double>(), 1e-8 * a["value"].get<double>());
  // The options of another certification, and the other methods, are refused naming the flag.
  auto r = run_cli("optimize --modules 4 --dof 4 --no-wake --method certify --resume " + file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--resume: the checkpoint is of another certification"), std::string::npos) << r.err;
  r = run_cli("optimize --modules 4 --checkpoint " + file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--checkpoint: only for --method certify, not search"), std::string::npos) << r.err;
  r = run_cli("optimize --modules 4 --dof 4 --method certify --resume " + (dir / "none.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("none.json"), std::string::npos) << r.err;
}

TEST(OptimizeCli, MipWarmStartBadInput) {
  auto r = run_cli("optimize --modules 6 --method mip --warm-start -3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--warm-start: -3 is out of range (allowed -1 to 604800 s)"), std::string::npos) << r.err;
  r = run_cli("optimize --modules 6 --method mip --time-limit 10 --warm-start 10");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--warm-start: 10 s leaves no time for the MIP within --time-limit 10 s"), std::string::npos)
      << r.err;
}

TEST(OptimizeCli, MipRootCutPassesOffGivesTheSameOptimum) {
  // --root-cut-passes 0 switches the root cut loop off: Cbc alone proves the same optimum.
  const std::string run = "optimize --modules 4 --dof 4 --method mip --iterations 2000 --node-limit 5000 "
                          "--time-limit 100000 --json --quiet";
  const auto with = run_cli(run);
  const auto without = run_cli(run + " --root-cut-passes 0");
  ASSERT_EQ(with.exit_code, 0) << with.err;
  ASSERT_EQ(without.exit_code, 0) << without.err;
  const auto a = nlohmann::json::parse(with.out), b = nlohmann::json::parse(without.out);
  EXPECT_EQ(a["status"], "optimal");
  EXPECT_EQ(b["status"], "optimal");
  EXPECT_GT(a["root_cut_passes"].get<int>(), 0);
  EXPECT_EQ(b["root_cut_passes"].get<int>(), 0);
  EXPECT_NEAR(a["value"].get<double>(), b["value"].get<double>(), 1e-8 * b["value"].get<double>());
  const auto bad = run_cli("optimize --modules 4 --dof 4 --method mip --root-cut-passes -1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--root-cut-passes: -1 is out of range (allowed 0 to 1000000)"), std::string::npos) << bad.err;
}

TEST(OptimizeCli, MipInfeasibleModelExitThreeAndLimitExitFour) {
  // 12 modules in the 13 sites of G_1 with wake exclusion: Cbc proves the model infeasible.
  auto r = run_cli("optimize --modules 12 --dof 6 --method mip --graph-radius 1 --warm-start 0 --node-limit 5000 "
                   "--time-limit 100000 --quiet");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("optimize --method mip: the model is infeasible: no configuration on its 13 sites satisfies "
                       "the constraints"),
            std::string::npos)
      << r.err;
  // G_2 without a warm start and 0.01 s: no machine solves this model's root LP in that time, so
  // nothing is found: exit 4 with the time-limit message, and no hang.
  const auto t0 = std::chrono::steady_clock::now();
  r = run_cli("optimize --modules 12 --dof 6 --method mip --graph-radius 2 --warm-start 0 --time-limit 0.01 --quiet");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("time limit reached before any configuration was found"), std::string::npos) << r.err;
  // No hang: building the G_2 model (~30 000 rows, about 5 s on an idle machine, twice that when
  // ctest runs other solvers beside it) is not interruptible, every LP after it gets the
  // deadline. A hang would take minutes; the slack only absorbs machine load.
  EXPECT_LT(wall, 0.01 + kNoHangSlackSeconds);
}

TEST(OptimizeCli, SearchMaxHoverDeflection) {
  // The search with the structural constraint: bound the hover deflection at 0.9 of what the
  // unconstrained search's vehicle (same seed) deflects; the result keeps within it, and the JSON
  // value equals a recomputation from the written file at its min-norm hover input.
  const auto out = std::filesystem::temp_directory_path() / "dodeca_opt_search_deflection.json";
  const std::string common = "optimize --modules 5 --dof 4 --iterations 3000 --seed 3 --json --quiet -o " + out.string();
  const auto free_run = run_cli(common);
  ASSERT_EQ(free_run.exit_code, 0) << free_run.err;
  const dodeca::Configuration f = dodeca::load_config_file(out.string());
  const double d_free = dodeca::optimize::hover_deflection(f, dodeca::summarize(f).hover_input_pinv);
  const double lambda = 0.9 * d_free;
  std::ostringstream arg;
  arg.precision(17);
  arg << " --max-hover-deflection " << lambda;
  const auto r = run_cli(common + arg.str());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("hover_deflection_m")) << r.out;
  const double d = j["hover_deflection_m"].get<double>();
  EXPECT_LE(d, lambda);
  EXPECT_DOUBLE_EQ(j["max_hover_deflection_m"].get<double>(), lambda);
  EXPECT_TRUE(j["recheck"]["agrees"].get<bool>());
  const dodeca::Configuration c = dodeca::load_config_file(out.string());
  EXPECT_NEAR(dodeca::optimize::hover_deflection(c, dodeca::summarize(c).hover_input_pinv), d, 1e-9 * d);
  std::filesystem::remove(out);
  // A bound no vehicle meets (1 µm): exit 3 in well under a second, naming the constraint.
  const auto none = run_cli("optimize --modules 4 --dof 4 --max-hover-deflection 1e-6 --quiet");
  EXPECT_EQ(none.exit_code, 3) << none.err;
  EXPECT_NE(none.err.find("no valid configuration found: the repair walk of every chain"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("came closest with: "), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("hover deflection "), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("> max_hover_deflection 1e-06 m"), std::string::npos) << none.err;
}

TEST(OptimizeCli, MipMaxHoverDeflection) {
  // The structural constraint of eqs. (40)-(44): 4 modules, 4DOF, λ = 1 mm. The given start (the
  // rhombus, 0.35 mm) is placed and kept whatever the machine's speed (placing it is set-up, not
  // bounded by --time-limit); the JSON carries the deflection recomputed by the structure library,
  // which equals an independent recomputation from the written file and is within λ, and the
  // model's own value agrees. The MIP cannot do better than keep it within 3 s or with no time.
  const auto out = std::filesystem::temp_directory_path() / "dodeca_opt_deflection.json";
  for (const char* limit : {"3", "0.01"}) {
    const auto r = run_cli(std::string("optimize --modules 4 --dof 4 --method mip --max-hover-deflection 1e-3 ") +
                           "--start quadrotor --warm-start 0 --time-limit " + limit + " --json --quiet -o " +
                           out.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.contains("hover_deflection_m")) << r.out;
    const double d = j["hover_deflection_m"].get<double>();
    EXPECT_LE(d, 1e-3 * (1.0 + 1e-6));
    EXPECT_NEAR(j["model_hover_deflection_m"].get<double>(), d, 1e-6 * d);
    EXPECT_TRUE(j["warm_start"]["used"].get<bool>()) << j["warm_start"].dump();
    EXPECT_TRUE(j["recheck"]["agrees"].get<bool>());
    const dodeca::Configuration c = dodeca::load_config_file(out.string());
    EXPECT_NEAR(dodeca::optimize::uniform_hover_deflection(c.modules(), c.params()), d, 1e-9 * d);
    EXPECT_TRUE(j["status"] == "limit" || j["status"] == "optimal") << limit << ": " << j["status"];
    std::filesystem::remove(out);
  }
  // Bad input: negative values are refused.
  auto b = run_cli("optimize --modules 4 --dof 4 --method mip --max-hover-deflection -1");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("--max-hover-deflection: -1 is out of range (allowed 0 to 10 m)"), std::string::npos)
      << b.err;
}

TEST(OptimizeCli, InfeasibleRequestsExitThree) {
  auto r = run_cli("optimize --modules 3 --dof 6 --objective torque -o /tmp/never.json");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("6DOF needs at least 6 modules (rank M_tt <= n), got 3"), std::string::npos) << r.err;
  r = run_cli("optimize --modules 6 --dof 6 --min-authority tz=100000 -o /tmp/never.json");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("minimum authority tz = 100000 exceeds"), std::string::npos) << r.err;
}

TEST(OptimizeCli, BadInputExitTwo) {
  auto r = run_cli("optimize --modules 6 --objective yaw");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--objective: unknown objective 'yaw'"), std::string::npos) << r.err;
  r = run_cli("optimize --modules 6 --min-authority spin=3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--min-authority: spin=3: unknown axis 'spin'"), std::string::npos) << r.err;
  r = run_cli("optimize --modules 6 --method mip --objective power");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace

namespace dodeca {
namespace {

// Ctrl-C during `optimize`: the run stops at the search's next time check, writes the best
// configuration found so far, reports status "interrupted" and exits 130. The signal is sent once
// a progress line shows an incumbent (no timing assumption beyond a generous bound on waiting for
// that first line).
TEST(OptimizeCli, SigintWritesTheBestSoFarAndExits130) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dodeca_sigint_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / "out.json", err = dir / "err.txt", cfg = dir / "best.json";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    ::execl(DODECA_CLI, DODECA_CLI, "optimize", "--modules", "4", "--dof", "4", "--threads", "1", "--iterations",
            "1000000000", "--time-limit", "100000", "--json", "-o", cfg.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  constexpr int kMaxWaitSeconds = 300;  // for the first progress line with an incumbent
  bool seen = false;
  for (int k = 0; k < kMaxWaitSeconds * 10 && !seen; ++k) {
    ::usleep(100000);
    const std::string e = dodeca::testing::read_file(err);
    seen = e.find("incumbent ") != std::string::npos && e.find("incumbent -") == std::string::npos;
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(seen) << dodeca::testing::read_file(err);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << dodeca::testing::read_file(err);
  const auto j = nlohmann::json::parse(dodeca::testing::read_file(out));
  EXPECT_EQ(j["status"].get<std::string>(), "interrupted");
  EXPECT_TRUE(j["recheck"]["valid"].get<bool>());
  EXPECT_EQ(config_from_json(nlohmann::json::parse(dodeca::testing::read_file(cfg))).size(), 4);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dodeca
