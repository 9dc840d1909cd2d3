// Allocation benchmarks: Program III.2 (our Ipopt route vs cvxopt.solvers.socp on the same
// instances, in the same run, ratio printed) and the real-time allocators (µs per call).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "dodeca/allocation/programs.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/allocation/realtime.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace {

using namespace dodeca;
using namespace dodeca::allocation;

/// A synthetic valid block: the first n lattice points of a cube (i + j + k even) by distance to
/// the origin, rotors cycling through the directions of H with tilt ≤ 41.8° (up and the first tilt group), alternating spins,
/// prototype constants (k_th 55.6 N, k_to 0.89 N m, inradius 0.193 m, 1.7 kg per module).
AllocationProblem lattice_block(int n) {
  std::vector<LatticePoint> pts;
  for (int i = -8; i <= 8; ++i)
    for (int j = -8; j <= 8; ++j)
      for (int k = -8; k <= 8; ++k)
        if (((i + j + k) % 2 + 2) % 2 == 0) pts.push_back({i, j, k});
  std::sort(pts.begin(), pts.end(), [](const LatticePoint& a, const LatticePoint& b) {
    const auto d = [](const LatticePoint& p) { return p[0] * p[0] + p[1] * p[1] + p[2] * p[2]; };
    return d(a) != d(b) ? d(a) < d(b) : a < b;
  });
  std::vector<Vector3> dirs;
  for (const auto& d : geometry::rotor_directions())
    if (d.tilt_deg < 45.0) dirs.push_back(d.eta);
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

void BM_ProgramIII2_Ipopt(benchmark::State& state) {
  const PreparedProblem p = prepare(lattice_block(static_cast<int>(state.range(0))));
  for (auto _ : state) {
    const ProgramResult r = largest_sphere(p);
    benchmark::DoNotOptimize(r.radius);
  }
}
BENCHMARK(BM_ProgramIII2_Ipopt)->Arg(12)->Arg(48)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(3);

/// The two allocators built on the Moore-Penrose matrix (a-posteriori scaling, sequential
/// desaturation), on the same unsaturated torque command.
template <class Allocator>
void BM_PinvAllocator(benchmark::State& state) {
  const PreparedProblem p = prepare(lattice_block(static_cast<int>(state.range(0))));
  Allocator a(pseudo_inverse(p.M_tt), p.u_h, p.t_h, p.u_min, p.u_max);
  VectorX u(p.n());
  Wrench t = p.t_h;
  t(kTx) += 30;
  for (auto _ : state) benchmark::DoNotOptimize(a.allocate(t, u));
}
void BM_MatrixAllocator(benchmark::State& state) { BM_PinvAllocator<MatrixAllocator>(state); }
void BM_SequentialAllocator(benchmark::State& state) { BM_PinvAllocator<SequentialAllocator>(state); }
void BM_WlsAllocator(benchmark::State& state) {
  const PreparedProblem p = prepare(lattice_block(static_cast<int>(state.range(0))));
  WlsAllocator a(p.M_tt, p.u_h, p.u_min, p.u_max);
  VectorX u(p.n());
  Wrench t = p.t_h * 1.8;  // saturating command: active set does real work
  t(kTx) += 100;
  for (auto _ : state) benchmark::DoNotOptimize(a.allocate(t, u));
}
BENCHMARK(BM_MatrixAllocator)->Arg(12)->Arg(24)->Arg(48)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SequentialAllocator)->Arg(12)->Arg(24)->Arg(48)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WlsAllocator)->Arg(12)->Arg(24)->Arg(48)->Arg(100)->Unit(benchmark::kMicrosecond);

/// The same instances through cvxopt (bench/cvxopt_program_iii2.py), ratio printed.
void compare_with_cvxopt() {
  // The driver sits next to this file (CMake passes absolute source paths, so __FILE__ locates it).
  const std::string script = (std::filesystem::path(__FILE__).parent_path() / "cvxopt_program_iii2.py").string();
  std::printf("\nProgram III.2, same instances, same run: dodeca (Ipopt QCQP reduction) vs cvxopt.solvers.socp\n");
  std::printf("%6s %14s %14s %10s %14s\n", "n", "dodeca (s)", "cvxopt (s)", "ratio", "radius rel.diff");
  for (int n : {12, 48, 100, 1000}) {
    const AllocationProblem raw = lattice_block(n);
    const PreparedProblem p = prepare(raw);
    double best = 1e300;
    ProgramResult r;
    for (int rep = 0; rep < 3; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      r = largest_sphere(p);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    nlohmann::json inst = {{"M_tt", nlohmann::json::array()}, {"K", nlohmann::json::array()},
                           {"u_h", std::vector<double>(p.u_h.data(), p.u_h.data() + p.n())},
                           {"u_min", p.u_min}, {"u_max", p.u_max}};
    for (int i = 0; i < 6; ++i) {
      inst["M_tt"].push_back(std::vector<double>(p.n()));
      inst["K"].push_back(std::vector<double>(static_cast<std::size_t>(p.rank)));
      for (int j = 0; j < p.n(); ++j) inst["M_tt"][i][j] = p.M_tt(i, j);
      for (int j = 0; j < p.rank; ++j) inst["K"][i][j] = p.K(i, j);
    }
    const std::string file = "/tmp/dodeca_bench_iii2_" + std::to_string(n) + ".json";
    std::ofstream(file) << inst.dump();
    const std::string cmd = "/usr/bin/python3 " + script + " " + file;
    FILE* pipe = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (pipe != nullptr && std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
    if (pipe != nullptr) pclose(pipe);
    std::remove(file.c_str());
    try {
      const auto j = nlohmann::json::parse(out);
      const double tc = j["seconds"].get<double>();
      const double rc = j["radius"].is_null() ? 0.0 : j["radius"].get<double>();
      std::printf("%6d %14.4f %14.4f %9.1fx %14.2e  (ipopt %s, cvxopt %s)\n", n, best, tc, tc / best,
                  std::abs(rc - r.radius) / r.radius, r.solver_status.c_str(), j["status"].get<std::string>().c_str());
    } catch (const std::exception& e) {
      std::printf("%6d %14.4f   cvxopt failed: %s\n", n, best, out.c_str());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  compare_with_cvxopt();
  return 0;
}
