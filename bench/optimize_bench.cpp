// Configuration optimisation benchmarks: exact scoring throughput (Lawson bracket vs the
// allocation library's Ipopt Program III.3, the baseline) and search time-to-target for n = 12.

#include <benchmark/benchmark.h>

#include "dodeca/allocation/programs.hpp"
#include "dodeca/config/builtins.hpp"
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
    benchmark::DoNotOptimize(allocation::largest_ellipse(p, S));
  }
}
BENCHMARK(BM_BaselineIpoptProgramIII3)->Unit(benchmark::kMicrosecond);

/// Time until the search reaches `target` (N m) on n = 12, 6DOF, torque, 2 threads.
void BM_SearchTimeToTarget12(benchmark::State& st) {
  const double target = static_cast<double>(st.range(0)) / 10.0;
  double reached = 0.0;
  for (auto _ : st) {
    optimize::SearchOptions o;
    o.modules = 12;
    o.threads = 2;
    o.iterations = 20000;
    o.time_limit = 60.0;
    o.target = target;
    o.seed = 1;
    const auto r = optimize::search(o);
    reached = r.score.value;
    st.counters["time_to_best_s"] = r.time_to_best;
  }
  st.counters["value"] = reached;
}
BENCHMARK(BM_SearchTimeToTarget12)->Arg(450)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
