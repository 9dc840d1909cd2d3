// Allocation benchmarks, each printed as a table with its baseline measured in the same run:
//   1. Program III.2 (largest sphere): the default certified Lawson back-end against Ipopt, CSDP
//      and cvxopt.solvers.socp (bench/cvxopt_program_iii2.py) on the same instances. A baseline
//      that would run longer than its cap is reported as "> cap".
//   2. The real-time WLS allocator on a 1 kHz command trajectory (smooth, saturating about a third
//      of the time): median and p99 per call, largest iteration count, against the dense
//      active-set route it replaced (tests/allocation/wls_reference.hpp).
//   3. The exact global authority (zonotope facets) against the direct enumeration (one SVD per
//      generator subset), capped.
// Google Benchmark fixtures for the matrix and sequential allocators come first.
//
//   build/bench/allocation_bench                 (everything, about 1 min)
//   DODECA_BENCH_CAP=30 build/bench/allocation_bench   (cap of each baseline run, seconds)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

#include "../tests/allocation/wls_reference.hpp"
#include "../tests/support/synthetic_vehicles.hpp"
#include "dodeca/allocation/programs.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/allocation/realtime.hpp"
#include "dodeca/allocation/zonotope.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace {

using namespace dodeca;
using namespace dodeca::allocation;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double cap_seconds() {
  const char* e = std::getenv("DODECA_BENCH_CAP");
  return e != nullptr ? std::atof(e) : 30.0;
}

/// A synthetic valid block: the first n lattice points of a cube (i + j + k even) by distance to
/// the origin, rotors cycling through the directions of H with tilt ≤ 41.8° (up and the first tilt group), alternating spins,
/// prototype constants (k_th 55.6 N, k_to 0.89 N m, inradius 0.193 m, 1.7 kg per module).
AllocationProblem lattice_block(int n) {
  const std::vector<LatticePoint> pts = dodeca::testing::nearest_lattice_sites(n, 8);
  const std::vector<Vector3> dirs = dodeca::testing::low_tilt_rotor_directions();
  constexpr double kTh = 55.6, kTo = 0.89, kInradius = 0.193, kMass = 1.7;
  std::vector<Vector3> pos;
  Vector3 mean = Vector3::Zero();
  for (int i = 0; i < n; ++i) {
    pos.push_back(geometry::lattice_to_body(pts[static_cast<std::size_t>(i)]) * kInradius);
    mean += pos.back();
  }
  mean /= n;
  AllocationProblem p;
  p.M_tt.resize(6, n);
  for (int i = 0; i < n; ++i) {
    const Vector3 eta = dirs[static_cast<std::size_t>((i * 3 + i / 4) % static_cast<int>(dirs.size()))];
    const double eps = (i % 2 == 0) ? 1.0 : -1.0;
    p.M_tt.col(i).head<3>() = kTh * eta;
    p.M_tt.col(i).tail<3>() = kTo * eps * eta + kTh * (pos[static_cast<std::size_t>(i)] - mean).cross(eta);
  }
  p.t_h << 0, 0, n * kMass * 9.80665, 0, 0, 0;
  return p;
}

/// The two allocators built on the Moore-Penrose matrix (a-posteriori scaling, sequential
/// desaturation), on the same unsaturated torque command.
template <class Allocator>
void BM_PinvAllocator(benchmark::State& state) {
  const PreparedProblem p = prepare(lattice_block(static_cast<int>(state.range(0))));
  Allocator a(dynamics::pseudo_inverse(p.M_tt), p.u_h, p.t_h, p.u_min, p.u_max);
  VectorX u(p.n());
  Wrench t = p.t_h;
  t(kTx) += 30;
  for (auto _ : state) benchmark::DoNotOptimize(a.allocate(t, u));
}
void BM_MatrixAllocator(benchmark::State& state) { BM_PinvAllocator<MatrixAllocator>(state); }
void BM_SequentialAllocator(benchmark::State& state) { BM_PinvAllocator<SequentialAllocator>(state); }
BENCHMARK(BM_MatrixAllocator)->Arg(12)->Arg(24)->Arg(48)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SequentialAllocator)->Arg(12)->Arg(24)->Arg(48)->Arg(100)->Unit(benchmark::kMicrosecond);

/// Runs the cvxopt baseline on instance p with a wall-clock cap; returns seconds and radius, or
/// seconds < 0 when the cap was hit.
std::pair<double, double> run_cvxopt(const PreparedProblem& p, int n, double cap) {
  const std::string script = (std::filesystem::path(DODECA_BENCH_DIR) / "cvxopt_program_iii2.py").string();
  nlohmann::json inst = {{"M_tt", nlohmann::json::array()}, {"K", nlohmann::json::array()},
                         {"u_h", std::vector<double>(p.u_h.data(), p.u_h.data() + p.n())},
                         {"u_min", p.u_min}, {"u_max", p.u_max}};
  for (int i = 0; i < 6; ++i) {
    inst["M_tt"].push_back(std::vector<double>(static_cast<std::size_t>(p.n())));
    inst["K"].push_back(std::vector<double>(static_cast<std::size_t>(p.rank)));
    for (int j = 0; j < p.n(); ++j) inst["M_tt"][i][j] = p.M_tt(i, j);
    for (int j = 0; j < p.rank; ++j) inst["K"][i][j] = p.K(i, j);
  }
  const std::string file = "/tmp/dodeca_bench_iii2_" + std::to_string(n) + ".json";
  std::ofstream(file) << inst.dump();
  const std::string cmd = "timeout " + std::to_string(static_cast<int>(std::ceil(cap))) + " /usr/bin/python3 " +
                          script + " " + file + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (pipe != nullptr && std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  std::remove(file.c_str());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 124) return {-1.0, 0.0};  // timeout: "> cap"
  try {
    const auto j = nlohmann::json::parse(out);
    return {j["seconds"].get<double>(), j["radius"].is_null() ? 0.0 : j["radius"].get<double>()};
  } catch (const std::exception&) {
    std::fprintf(stderr, "cvxopt n = %d failed (exit status %d): %s\n", n, status, out.c_str());
    return {-2.0, 0.0};
  }
}

/// Best of `reps` runs of Program III.2 with back-end b (reps shrink for slow runs).
std::pair<double, ProgramResult> time_program(const PreparedProblem& p, Backend b, int reps) {
  ProgramOptions o;
  o.solver = b;
  double best = 1e300;
  ProgramResult r;
  for (int rep = 0; rep < reps; ++rep) {
    const auto t0 = Clock::now();
    r = largest_sphere(p, o);
    best = std::min(best, seconds_since(t0));
    if (best > 2.0) break;
  }
  return {best, r};
}

void program_iii2_table() {
  const double cap = cap_seconds();
  std::printf("\nProgram III.2 (largest sphere), same instances, same run; time = best of up to 5 cold solves\n");
  std::printf("%6s %12s %12s %12s %12s %9s %9s %9s %12s\n", "n", "lawson (s)", "ipopt (s)", "csdp (s)", "cvxopt (s)",
              "ipopt/l", "csdp/l", "cvxopt/l", "max rel.diff");
  for (int n : {12, 48, 100, 1000}) {
    const PreparedProblem p = prepare(lattice_block(n));
    const auto [tl, rl] = time_program(p, Backend::kLawson, 5);
    const auto [ti, ri] = time_program(p, Backend::kIpopt, 5);
    // CSDP's dense Schur complement grows as (n r)³: n = 100 took 67 s in a loaded run (over the
    // cap), so above n = 48 it is the "> cap" case.
    double tc = -1.0, rc = 0.0;
    if (n <= 48) {
      const auto [t, r] = time_program(p, Backend::kCsdp, 3);
      tc = t;
      rc = r.radius;
    }
    const auto [tx, rx] = run_cvxopt(p, n, cap);
    double diff = std::abs(ri.radius - rl.radius) / ri.radius;
    if (tc > 0) diff = std::max(diff, std::abs(rc - rl.radius) / rl.radius);
    if (tx > 0) diff = std::max(diff, std::abs(rx - rl.radius) / rl.radius);
    auto col = [&](double t) {
      return t > 0 ? std::to_string(t).substr(0, 8) : std::string(t < -1.5 ? "failed" : "> cap");
    };
    auto ratio = [&](double t) { return t > 0 ? std::to_string(t / tl).substr(0, 7) + "x" : std::string("-"); };
    std::printf("%6d %12.5f %12.5f %12s %12s %9s %9s %9s %12.2e  (lawson %s, %d it)\n", n, tl, ti, col(tc).c_str(),
                col(tx).c_str(), ratio(ti).c_str(), ratio(tc).c_str(), ratio(tx).c_str(), diff,
                to_string(rl.status), rl.iterations);
  }
  std::printf("(cap %.0f s per baseline run; cvxopt includes its own problem set-up, not the Python start)\n", cap);
}

/// Per-call timing of an allocator over a command trajectory.
struct CallStats {
  double median_us = 0.0, p99_us = 0.0, max_us = 0.0;
  int max_iterations = 0;
  double saturated = 0.0;
};

template <class Alloc>
CallStats time_calls(Alloc& a, const std::vector<Wrench>& ts, const PreparedProblem& p) {
  std::vector<double> us(ts.size());
  VectorX u(p.n());
  CallStats s;
  int sat = 0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const auto t0 = Clock::now();
    const int it = a.allocate(ts[k], u);
    us[k] = 1e6 * seconds_since(t0);
    s.max_iterations = std::max(s.max_iterations, it);
    if ((p.M_tt * u - ts[k]).norm() > 1e-4 * ts[k].norm()) ++sat;
  }
  std::sort(us.begin(), us.end());
  s.median_us = us[us.size() / 2];
  s.p99_us = us[us.size() * 99 / 100];
  s.max_us = us.back();
  s.saturated = static_cast<double>(sat) / static_cast<double>(ts.size());
  return s;
}

/// A 1 kHz command trajectory: hover plus sinusoids on every axis with amplitudes that saturate
/// part of the time (thrust to ±60 % of hover, torques and lateral forces to about the largest
/// sphere of the pseudo-inverse times 3).
std::vector<Wrench> trajectory(const PreparedProblem& p, int steps) {
  const double rho = ball_radius(p, dynamics::pseudo_inverse(p.M_tt), Matrix6::Identity());
  std::vector<Wrench> ts(static_cast<std::size_t>(steps));
  const std::array<double, 6> f{0.37, 0.53, 0.29, 1.1, 0.83, 0.61};  // Hz
  for (int k = 0; k < steps; ++k) {
    const double t = k * 1e-3;
    Wrench w = p.t_h;
    for (int a = 0; a < 6; ++a) {
      const double amp = a == kFz ? 0.6 * p.t_h(kFz) : 3.0 * rho;
      w(a) += amp * std::sin(2.0 * M_PI * f[static_cast<std::size_t>(a)] * t + a);
    }
    ts[static_cast<std::size_t>(k)] = w;
  }
  return ts;
}

void wls_table() {
  std::printf("\nWLS allocator (γ = 1e6), 20 000 calls of a 1 kHz trajectory (20 s of flight), per call\n");
  std::printf("%6s %11s %11s %11s %8s %11s %11s %8s %9s %10s\n", "n", "median(us)", "p99(us)", "max(us)", "max it",
              "dense med", "dense p99", "dense it", "speed-up", "saturated");
  for (int n : {12, 24, 48, 100}) {
    const PreparedProblem p = prepare(lattice_block(n));
    const std::vector<Wrench> ts = trajectory(p, 20000);
    WlsAllocator fast(p.M_tt, p.u_h, p.u_min, p.u_max);
    const CallStats a = time_calls(fast, ts, p);
    // The dense route costs n³ per iteration: at n = 100 a fifth of the trajectory is enough.
    const std::vector<Wrench> ts_dense(ts.begin(), ts.begin() + (n >= 48 ? 4000 : 20000));
    allocation::testing::DenseWlsReference dense(p.M_tt, p.u_h, p.u_min, p.u_max);
    const CallStats d = time_calls(dense, ts_dense, p);
    std::printf("%6d %11.2f %11.2f %11.1f %8d %11.2f %11.2f %8d %8.1fx %9.0f%%\n", n, a.median_us, a.p99_us, a.max_us,
                a.max_iterations, d.median_us, d.p99_us, d.max_iterations, d.median_us / a.median_us,
                100.0 * a.saturated);
  }
}

void global_authority_table() {
  const double cap = cap_seconds();
  std::printf("\nExact global authority (zonotope facets), same instances, same run\n");
  std::printf("%6s %14s %12s %14s %9s %14s\n", "n", "subsets", "fast (s)", "direct (s)", "speed-up", "rel.diff");
  for (int n : {12, 24, 48, 100}) {
    const PreparedProblem p = prepare(lattice_block(n));
    ZonotopeOptions o;
    int shown = -1;
    o.progress = [&shown, n](std::uint64_t d, std::uint64_t t) {
      const int pct = static_cast<int>(100.0 * static_cast<double>(d) / static_cast<double>(t));
      if (pct / 10 != shown / 10) std::fprintf(stderr, "global authority n = %d: %d%%\n", n, pct);
      shown = pct;
    };
    const GlobalAuthority g = global_authority(p, o);
    // The direct route costs about 5.6 µs per subset on this machine: run it only below the cap.
    const bool run_direct = static_cast<double>(g.total_subsets) * 6e-6 < cap;
    if (run_direct) {
      const GlobalAuthority d = global_authority_by_subsets(p);
      double diff = std::abs(d.sphere_radius - g.sphere_radius) / d.sphere_radius;
      for (int k = 0; k < kNumSubspaces; ++k)
        if (d.authority.radius[k] > 0)
          diff = std::max(diff, std::abs(d.authority.radius[k] - g.authority.radius[k]) / d.authority.radius[k]);
      std::printf("%6d %14llu %12.4f %14.3f %8.1fx %14.2e\n", n, static_cast<unsigned long long>(g.total_subsets),
                  g.seconds, d.seconds, d.seconds / g.seconds, diff);
    } else {
      std::printf("%6d %14llu %12.4f %14s %9s %14s  (direct estimated %.0f s)\n", n,
                  static_cast<unsigned long long>(g.total_subsets), g.seconds, "> cap", "-", "-",
                  static_cast<double>(g.total_subsets) * 5.6e-6);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  program_iii2_table();
  wls_table();
  global_authority_table();
  return 0;
}
