// σ1 + σ2 (eqs. 28, 31) by the sparse route (CHOLMOD + Lanczos + block solves) and by the dense
// pseudo-inverse baseline (eigendecomposition of K, dense products) on lattice blocks of growing
// size, in the same run; prints the speed-up and the growth of time with size. The 1000-module
// block (10 × 10 × 10) runs first so that its peak memory is measured alone.
//
//   build/bench/structure_bench                     (all)
//   build/bench/structure_bench --benchmark_filter=Sparse
// The dense baseline is O(n³) (an eigendecomposition of the 6n^jt × 6n^jt stiffness): at 100 modules
// (9180 DOFs) it needs tens of minutes on one core, so it runs up to DODECA_BENCH_DENSE_MAX modules
// (default 50) and the table extrapolates larger sizes with the dense growth exponent measured
// between the two largest dense sizes (marked "extrap.").

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "dodeca/config/configuration.hpp"
#include "dodeca/structure/dense_reference.hpp"
#include "dodeca/structure/indicators.hpp"

namespace {

using namespace dodeca;
using namespace dodeca::structure;

/// An a × b × c block of modules: a × b rhombus per layer, c layers (lattice basis
/// (1,−1,0), (1,0,−1) in the layer and (1,1,0) up).
Configuration block(int a, int b, int c) {
  std::vector<ModuleSpec> m;
  for (int w = 0; w < c; ++w)
    for (int v = 0; v < b; ++v)
      for (int u = 0; u < a; ++u)
        m.push_back({{u + v + w, -u + w, -v}, 0, (u + v + w) % 2 == 0 ? Spin::kCW : Spin::kCCW});
  return Configuration::create("block", m, ModuleParams{});
}

Configuration block_of(int n) {
  switch (n) {
    case 10: return block(5, 2, 1);
    case 20: return block(5, 2, 2);
    case 50: return block(5, 5, 2);
    case 100: return block(5, 5, 4);
    case 1000: return block(10, 10, 10);
    default: return block(n, 1, 1);
  }
}

struct Record {
  double seconds = 0.0;
  double sigma1 = 0.0;
  double sigma2 = 0.0;
  int joints = 0;
  long peak_rss_kb = 0;
  bool certified = true;
};
std::map<int, Record> g_sparse, g_dense;

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

void BM_Sparse(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Configuration c = block_of(n);
  StructureOptions o;
  o.companions = false;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto fa = make_frame_analysis(c, o);
    const StructureResult r = analyze(*fa, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(s);
    g_sparse[n] = {s, r.sigma1, r.sigma2, r.joints, peak_rss_kb(), r.sigma2_certified};
    state.counters["joints"] = r.joints;
    state.counters["factor_nnz"] = static_cast<double>(r.factor_nonzeros);
    state.counters["member_solves"] = r.sigma2_members_solved;
  }
}

int dense_max() {
  const char* e = std::getenv("DODECA_BENCH_DENSE_MAX");
  return e != nullptr ? std::atoi(e) : 50;
}

void BM_Dense(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  if (n > dense_max()) {
    state.SkipWithError("dense baseline above DODECA_BENCH_DENSE_MAX");
    for (auto _ : state) {
    }
    return;
  }
  const Configuration c = block_of(n);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto fa = make_frame_analysis(c);
    const DenseIndicators d = dense_indicators(*fa, false, false);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(s);
    g_dense[n] = {s, d.sigma1, d.sigma2, fa->num_joints(), peak_rss_kb(), true};
    state.counters["joints"] = fa->num_joints();
  }
}

BENCHMARK(BM_Sparse)->Arg(1000)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_Sparse)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Dense)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\n%8s %8s %12s %12s %9s %14s %14s %10s\n", "modules", "joints", "sparse (s)", "dense (s)", "speed-up",
              "sigma1 rel.err", "sigma2 rel.err", "RSS (MiB)");
  double prev_s = 0.0, prev_d = 0.0;
  int prev_j = 0;
  double dense_exp = 0.0;
  for (const auto& [n, s] : g_sparse) {
    const auto it = g_dense.find(n);
    if (it == g_dense.end() && prev_d > 0.0 && dense_exp > 0.0 && n <= 100) {
      const double d_est = prev_d * std::pow(static_cast<double>(s.joints) / prev_j, dense_exp);
      std::printf("%8d %8d %12.3f %12.1f %8.1fx %14s %14s   (dense extrap., exponent %.2f)\n", n, s.joints, s.seconds,
                  d_est, d_est / s.seconds, "-", "-", dense_exp);
      continue;
    }
    if (it == g_dense.end()) {
      std::printf("%8d %8d %12.3f %12s %9s %14s %14s %10.0f%s\n", n, s.joints, s.seconds, "-", "-", "-", "-",
                  s.peak_rss_kb / 1024.0, s.certified ? "" : "  (sigma2 screened, not certified)");
      continue;
    }
    const Record& d = it->second;
    std::printf("%8d %8d %12.3f %12.3f %8.1fx %14.2e %14.2e %10s\n", n, s.joints, s.seconds, d.seconds,
                d.seconds / s.seconds, std::abs(s.sigma1 - d.sigma1) / d.sigma1, std::abs(s.sigma2 - d.sigma2) / d.sigma2,
                "");
    if (prev_j > 0) {
      dense_exp = std::log(d.seconds / prev_d) / std::log(static_cast<double>(s.joints) / prev_j);
      std::printf("%8s growth exponent vs joints: sparse %.2f, dense %.2f\n", "",
                  std::log(s.seconds / prev_s) / std::log(static_cast<double>(s.joints) / prev_j), dense_exp);
    }
    prev_s = s.seconds;
    prev_d = d.seconds;
    prev_j = s.joints;
  }
  return 0;
}
