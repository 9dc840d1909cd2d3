// Configuration optimisation benchmarks: exact scoring throughput (Lawson bracket vs the
// allocation library's Ipopt Program III.3, the baseline), the search's warm-started neighbour
// scores, what the search reaches on n = 12 in 10 s against the best known value, the certified
// branch and bound against exhaustive enumeration on 4 modules, its proof of the 6-module optimum
// (from the optimum, and by the CLI's default command against the 60 s target), the gap it leaves at
// a time limit on 7 and 8 modules (DODECA_BENCH_CERTIFY_LONG=1: 10 min and 1 h), and the 12-module gap.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "dodeca/allocation/programs.hpp"
#include "dodeca/api/optimize.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/optimize/certify.hpp"
#include "dodeca/optimize/enumerate.hpp"
#include "dodeca/optimize/search.hpp"

namespace {

using namespace dodeca;

void BM_ScoreLawson(benchmark::State& st) {
  const Configuration c = builtin("omni-12");
  optimize::Constraints k;
  k.wake = false;
  for (auto _ : st) benchmark::DoNotOptimize(optimize::score(c.modules(), c.params(), optimize::Objective::kTorque, k));
}
BENCHMARK(BM_ScoreLawson)->Unit(benchmark::kMicrosecond);

/// What the search pays per candidate: a neighbour (one spin flipped) at the chain tolerance
/// (1e-3), warm-started from the current state's Lawson weights; with Arg 1 also cut off at a
/// Metropolis threshold 1 % above its value (a rejected move).
void BM_ScoreNeighbourWarmStart(benchmark::State& st) {
  const Configuration c = builtin("omni-12");
  optimize::ScoreOptions so;
  so.minimax_tolerance = optimize::SearchOptions{}.search_tolerance;
  optimize::LawsonHint h;
  (void)optimize::score(c.modules(), c.params(), optimize::Objective::kTorque, {}, so, &h);
  auto nb = c.modules();
  nb[3].spin = nb[3].spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
  const double value = optimize::score(nb, c.params(), optimize::Objective::kTorque, {}).value;
  for (auto _ : st) {
    optimize::LawsonHint w{h.weights, st.range(0) == 1 ? 1.01 * value : 0.0};
    benchmark::DoNotOptimize(optimize::score(nb, c.params(), optimize::Objective::kTorque, {}, so, &w));
  }
}
BENCHMARK(BM_ScoreNeighbourWarmStart)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ScoreSurrogatePinv(benchmark::State& st) {
  const Configuration c = builtin("omni-12");
  optimize::Constraints k;
  k.wake = false;
  for (auto _ : st)
    benchmark::DoNotOptimize(optimize::surrogate_score(c.modules(), c.params(), optimize::Objective::kTorque, k));
}
BENCHMARK(BM_ScoreSurrogatePinv)->Unit(benchmark::kMicrosecond);

void BM_BaselineIpoptProgramIII3(benchmark::State& st) {
  const Configuration c = builtin("omni-12");
  const Matrix6 S = allocation::subspace_projector(allocation::Subspace::kTorque3d);
  for (auto _ : st) {
    const auto p = allocation::prepare(allocation::make_problem(c));
    allocation::ProgramOptions ipopt;
    ipopt.solver = allocation::Backend::kIpopt;
    benchmark::DoNotOptimize(allocation::largest_ellipse(p, S, ipopt));
  }
}
BENCHMARK(BM_BaselineIpoptProgramIII3)->Unit(benchmark::kMicrosecond);

/// Program V.1 search on n = 12 (6DOF, torque, wake exclusion) with the CLI's defaults (2 threads,
/// rounds of 200 000 iterations per thread until the time limit: the anytime search) with a 10 s
/// budget, one run per seed: the value reached, the time to it, and the ratio to the best known
/// value, that of the built-in omni-12 (target: within 1 % of the best value in 10 s).
void BM_SearchTenSeconds12(benchmark::State& st) {
  const Configuration best = builtin("omni-12");
  const double best_known = optimize::score(best.modules(), best.params(), optimize::Objective::kTorque, {}).value;
  double reached = 0.0;
  for (auto _ : st) {
    optimize::SearchOptions o;
    o.modules = 12;
    o.threads = 2;
    o.time_limit = 10.0;
    o.rounds = 0;
    o.seed = static_cast<unsigned long long>(st.range(0));
    const auto r = optimize::search(o);
    reached = r.score.value;
    st.counters["seconds"] = r.seconds;
    st.counters["time_to_best"] = r.time_to_best;
    st.counters["rounds"] = r.rounds;
    st.counters["evaluations"] = static_cast<double>(r.evaluations);
  }
  st.counters["value_Nm"] = reached;
  st.counters["ratio_to_best"] = reached / best_known;
}
BENCHMARK(BM_SearchTenSeconds12)->DenseRange(1, 8)->Iterations(1)->Unit(benchmark::kSecond);

/// Certified optimum of 4 modules, 4DOF, torque (every animal, the 10 upward rotors, both spins):
/// the branch and bound (arg 0, from no incumbent) against the exhaustive enumeration that scores
/// every one of the 161 × 20⁴ candidates (arg 1), the only other exact route over the same
/// candidates (the MIP restricts the hover input). Counters: the optimum and the candidates scored.
void BM_CertifyFourModules(benchmark::State& st) {
  double value = 0.0, scored = 0.0;
  for (auto _ : st) {
    if (st.range(0) == 0) {
      optimize::CertifyOptions o;
      o.modules = 4;
      o.constraints.dof = 4;
      o.threads = 1;
      const auto r = optimize::certify(o);
      value = r.score.value;
      scored = static_cast<double>(r.leaves);
      st.counters["nodes"] = static_cast<double>(r.nodes);
    } else {
      optimize::EnumerationOptions e;
      e.modules = 4;
      e.constraints.dof = 4;
      e.max_candidates = 100'000'000;
      const auto r = optimize::enumerate(e);
      value = r.score.value;
      scored = static_cast<double>(r.candidates);
    }
  }
  st.counters["value_Nm"] = value;
  st.counters["scored"] = scored;
}
BENCHMARK(BM_CertifyFourModules)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

/// The proof of the 6-module 6DOF torque optimum (every animal, the 10 upward rotors, both spins,
/// wake exclusion) from the built-in omni-6, the optimum, as first incumbent: the branch and bound's
/// own cost, without the warm-start search in front of it. 2 threads. Counters: the optimum, the
/// nodes and LPs, and the gap (0 when proven).
void BM_CertifySixModulesFromOptimum(benchmark::State& st) {
  optimize::CertifyResult r;
  for (auto _ : st) {
    optimize::CertifyOptions o;
    o.modules = 6;
    o.constraints.dof = 6;
    o.threads = 2;
    o.time_limit = 1800.0;
    o.start = builtin("omni-6").modules();
    r = optimize::certify(o);
  }
  st.counters["value_Nm"] = r.score.value;
  st.counters["gap"] = r.gap;
  st.counters["nodes"] = static_cast<double>(r.nodes);
  st.counters["lp_solves"] = static_cast<double>(r.lp_solves);
}
BENCHMARK(BM_CertifySixModulesFromOptimum)->Iterations(1)->Unit(benchmark::kSecond);

/// The CLI's default certification, `dodeca optimize --modules 6 --dof 6 --method certify`: 60 s
/// time limit, a 15 s warm-start search, then the branch and bound on 2 threads. Target: proven
/// within the 60 s (counter ratio_to_target = seconds / 60).
void BM_CertifySixModulesDefaultCommand(benchmark::State& st) {
  api::OptimizeReport r;
  for (auto _ : st) {
    api::OptimizeRequest q;
    q.modules = 6;
    q.dof = 6;
    q.method = "certify";
    // The CLI's rule when neither --rounds nor --iterations is given: the warm-start search runs
    // rounds until its 15 s (the struct's default, one round, ends it within a few seconds).
    q.rounds = api::rounds_or_default(std::nullopt, false);
    r = api::optimize(q);
  }
  st.counters["optimal"] = r.status == SolveStatus::kOptimal ? 1.0 : 0.0;
  st.counters["value_Nm"] = r.score.value;
  st.counters["gap"] = r.gap;
  st.counters["seconds"] = r.seconds;
  st.counters["ratio_to_target"] = r.seconds / 60.0;
}
BENCHMARK(BM_CertifySixModulesDefaultCommand)->Iterations(1)->Unit(benchmark::kSecond);

/// Certification at a time limit (arg: modules; 7 → 600 s, 8 → 3600 s, the targets) from the
/// search's best after 30 s: whether it proved the optimum and when (ratio_to_limit), else the gap
/// (bound / value − 1 is gap / (1 − gap)) and the share of animals finished.
void BM_CertifyGapAtTimeLimit(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  api::OptimizeReport r;
  for (auto _ : st) {
    api::OptimizeRequest q;
    q.modules = n;
    q.dof = 6;
    q.method = "certify";
    q.time_limit = n == 7 ? 600.0 : 3600.0;
    q.warm_start = 30.0;
    q.rounds = api::rounds_or_default(std::nullopt, false);  // as the CLI: search rounds for the 30 s
    r = api::optimize(q);
  }
  st.counters["optimal"] = r.status == SolveStatus::kOptimal ? 1.0 : 0.0;
  st.counters["value_Nm"] = r.score.value;
  st.counters["bound_Nm"] = r.bound;
  st.counters["gap"] = r.gap;
  st.counters["bound_over_value"] = r.score.value > 0.0 ? r.bound / r.score.value : 0.0;
  st.counters["seconds"] = r.seconds;
  st.counters["ratio_to_limit"] = r.seconds / (n == 7 ? 600.0 : 3600.0);
  st.counters["nodes"] = static_cast<double>(r.extra.value("nodes", 0LL));
  st.counters["allocation_row_cuts"] = static_cast<double>(r.extra.value("allocation_row_cuts", 0LL));
  const auto& h = r.extra.value("bound_history", nlohmann::json::array());
  st.counters["fraction_done"] = h.empty() ? 0.0 : h.back().value("fraction_done", 0.0);
}

/// Twelve modules: the best known vehicle (omni-12) against the all-animals bound (target: gap
/// bound / value − 1 ≤ 30 %).
void BM_CertifyTwelveModulesGap(benchmark::State& st) {
  optimize::CertifyResult r;
  for (auto _ : st) {
    optimize::CertifyOptions o;
    o.modules = 12;
    o.constraints.dof = 6;
    o.start = builtin("omni-12").modules();
    r = optimize::certify(o);
  }
  st.counters["value_Nm"] = r.score.value;
  st.counters["bound_Nm"] = r.bound;
  st.counters["bound_over_value_minus_1"] = r.bound / r.score.value - 1.0;
}
BENCHMARK(BM_CertifyTwelveModulesGap)->Iterations(1)->Unit(benchmark::kMillisecond);

// 7 modules proves its optimum in about two minutes with the allocation rows; 8 modules runs only
// when asked for (up to an hour).
BENCHMARK(BM_CertifyGapAtTimeLimit)->Arg(7)->Iterations(1)->Unit(benchmark::kSecond);
[[maybe_unused]] const bool kLongRegistered = [] {
  const char* long_runs = std::getenv("DODECA_BENCH_CERTIFY_LONG");
  if (long_runs && std::string(long_runs) == "1")
    benchmark::RegisterBenchmark("BM_CertifyGapAtTimeLimit", BM_CertifyGapAtTimeLimit)
        ->Arg(8)
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
