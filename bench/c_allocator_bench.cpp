// The generated C allocator (`dodeca export --format c`), on the vehicles of n = 4, 12, 16 and 48
// rotors, on the 1 kHz trajectory of its tests (tests/exports/c_allocator/harness.hpp: calm, then
// saturating):
//   1. host: nanoseconds per call of the generated WLS (float and double builds, gcc -O2, loaded
//      with dlopen) next to the library's allocation::WlsAllocator in the same run, as Google
//      Benchmark fixtures (each iteration one call on the next demand, the state carried along as
//      in a control loop);
//   2. Cortex-M7: instructions per call of the float build on qemu-system-arm's MPS2 AN500 board
//      (counted by tests/exports/c_allocator/count_plugin.c), median and worst over the trajectory,
//      with .text/.rodata/.bss and the stack of each function (-fstack-usage). QEMU counts
//      instructions, not cycles: it models no pipeline, no caches or flash wait states and no FPU
//      latencies (vdiv.f32 and vsqrt.f32 take 14 cycles on a Cortex-M7, a load from flash more
//      than one), so a cycle count is the instruction count times the core's CPI on that code.
//
//   build/bench/c_allocator_bench            (about 30 s)
#include <benchmark/benchmark.h>
#include <dlfcn.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "../tests/exports/c_allocator/harness.hpp"
#include "../tests/support/random_vehicles.hpp"
#include "dodeca/config/builtins.hpp"

namespace {

using namespace dodeca;
namespace ct = dodeca::c_allocator_testing;

/// Demands of the host trajectory (10 s at 1 kHz) and of the Cortex-M7 one (2 s).
constexpr int kHostDemands = 10000;
constexpr int kArmDemands = 2000;
/// Cortex-M7 clock of the Pixhawk 4's STM32F765, for the table's "µs at one instruction a cycle".
constexpr double kCortexM7Hz = 216e6;

struct Vehicle {
  std::string label;
  Configuration config;
};

const std::vector<Vehicle>& vehicles() {
  static const std::vector<Vehicle> v{{"quadrotor", builtin("quadrotor")},
                                      {"omni-12", builtin("omni-12")},
                                      {"array-4x4 (4DOF)", builtin("array-4x4")},
                                      {"random 16 (6DOF)", testing::random_configuration(2, 16)},
                                      {"random 48 (6DOF)", testing::random_configuration(148, 48)}};
  return v;
}

/// A generated allocator compiled into a shared object and loaded.
class Loaded {
 public:
  Loaded(const Configuration& c, const std::string& precision)
      : case_(ct::make_case(c, precision)), dir_("bench"), double_(precision == "double") {
    ct::write_case(case_, dir_.path());
    std::string out;
    const std::string so = dir_ / "liballocator.so";
    if (ct::run(std::string(DODECA_HOST_CC) + " -std=c99 -O2 -fPIC -shared " + (dir_ / "dodeca_allocator.c") + " -o " +
                    so + " -lm",
                &out) != 0)
      throw std::runtime_error("compiling the generated allocator: " + out);
    handle_ = ::dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_) throw std::runtime_error(std::string("dlopen: ") + ::dlerror());
    init_ = reinterpret_cast<void (*)(void*)>(::dlsym(handle_, "dodeca_wls_init"));
    wls_ = reinterpret_cast<int (*)(const void*, void*, void*)>(::dlsym(handle_, "dodeca_allocate_wls"));
    if (!init_ || !wls_) throw std::runtime_error("the allocator's functions are missing");
    const int n = c.size();
    // dodeca_wls_state: n signed chars, then n reals (aligned as a real).
    const std::size_t real = double_ ? sizeof(double) : sizeof(float);
    state_.assign((n + real - 1) / real * real + n * real + 64, 0);
    u_.assign(n * real, 0);
    demands_ = ct::demand_bytes(ct::trajectory(case_, kHostDemands), double_);
    init_(state_.data());
  }
  ~Loaded() {
    if (handle_) ::dlclose(handle_);
  }
  Loaded(const Loaded&) = delete;
  Loaded& operator=(const Loaded&) = delete;
  /// One call on demand j (mod the trajectory).
  int call(std::size_t j) {
    const std::size_t row = 6 * (double_ ? sizeof(double) : sizeof(float));
    return wls_(demands_.data() + (j % kHostDemands) * row, u_.data(), state_.data());
  }
  [[nodiscard]] const ct::Case& the_case() const { return case_; }

 private:
  ct::Case case_;
  ct::ScratchDir dir_;
  bool double_;
  void* handle_ = nullptr;
  void (*init_)(void*) = nullptr;
  int (*wls_)(const void*, void*, void*) = nullptr;
  std::vector<char> state_, u_;
  std::string demands_;
};

Loaded& loaded(int v, const std::string& precision) {
  static std::map<std::pair<int, std::string>, std::unique_ptr<Loaded>> cache;
  auto& p = cache[{v, precision}];
  if (!p) p = std::make_unique<Loaded>(vehicles()[static_cast<std::size_t>(v)].config, precision);
  return *p;
}

void generated_wls(benchmark::State& state, const std::string& precision) {
  Loaded& a = loaded(static_cast<int>(state.range(0)), precision);
  std::size_t j = 0;
  for (auto _ : state) benchmark::DoNotOptimize(a.call(j++));
  state.SetLabel(vehicles()[static_cast<std::size_t>(state.range(0))].label);
}
void BM_GeneratedWlsFloat(benchmark::State& state) { generated_wls(state, "float"); }
void BM_GeneratedWlsDouble(benchmark::State& state) { generated_wls(state, "double"); }

void BM_LibraryWls(benchmark::State& state) {
  const ct::Case& k = loaded(static_cast<int>(state.range(0)), "float").the_case();
  const std::vector<Wrench> demands = ct::trajectory(k, kHostDemands);
  allocation::WlsAllocator w(k.M, k.u_h, k.u_min, k.u_max);
  VectorX u(k.M.cols());
  std::size_t j = 0;
  for (auto _ : state) benchmark::DoNotOptimize(w.allocate(demands[j++ % demands.size()], u));
  state.SetLabel(vehicles()[static_cast<std::size_t>(state.range(0))].label);
}

BENCHMARK(BM_GeneratedWlsFloat)->DenseRange(0, 4);
BENCHMARK(BM_GeneratedWlsDouble)->DenseRange(0, 4);
BENCHMARK(BM_LibraryWls)->DenseRange(0, 4);

/// The q-quantile (0.5: median) of v.
long quantile(std::vector<long> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

void cortex_m7_table() {
  const ct::ScratchDir plugin_dir("plugin");
  const std::string plugin = ct::build_count_plugin(plugin_dir.path());
  std::printf("\nCortex-M7 (qemu-system-arm -M mps2-an500, float build, %s), %d demands of the trajectory:\n",
              ct::kCortexM7Flags, kArmDemands);
  std::printf("%-18s %4s %4s | %10s %10s %10s %9s | %10s | %6s %7s %4s | %s\n", "vehicle", "n", "DOF", "WLS median",
              "WLS p99", "WLS worst", "worst us*", "matrix", ".text", ".rodata", ".bss", "stack (bytes)");
  for (const Vehicle& v : vehicles()) {
    const ct::Case k = ct::make_case(v.config);
    const ct::ScratchDir dir("arm");
    ct::write_case(k, dir.path());
    const std::vector<Wrench> demands = ct::trajectory(k, kArmDemands);
    const ct::ArmBuild b = ct::build_arm(dir.path(), demands);
    if (!b.error.empty()) throw std::runtime_error(b.error);
    const ct::ArmRun r = ct::run_arm(b, plugin, demands.size());
    const long worst = *std::max_element(r.wls_instructions.begin(), r.wls_instructions.end());
    // dodeca_allocate_wls calls the helpers that are not inlined and, as its fallback, the matrix
    // method; none of them calls another, so its worst stack is its frame plus the largest of theirs.
    long callee = 0;
    for (const auto& [fn, bytes] : b.stack)
      if (fn != "dodeca_allocate_wls" && fn != "dodeca_hover" && fn != "dodeca_wrench" && fn != "dodeca_wls_init")
        callee = std::max(callee, bytes);
    const std::string stack = "matrix " + std::to_string(b.stack.at("dodeca_allocate_matrix")) + ", wls " +
                              std::to_string(b.stack.at("dodeca_allocate_wls")) + " + " + std::to_string(callee) +
                              " = " + std::to_string(b.stack.at("dodeca_allocate_wls") + callee);
    auto sec = [&](const char* s) { return b.sections.count(s) ? b.sections.at(s) : 0L; };
    std::printf("%-18s %4d %4d | %10ld %10ld %10ld %9.1f | %10ld | %6ld %7ld %4ld | %s\n", v.label.c_str(),
                v.config.size(), k.report.dof, quantile(r.wls_instructions, 0.5), quantile(r.wls_instructions, 0.99),
                worst, worst / kCortexM7Hz * 1e6, quantile(r.matrix_instructions, 0.5), sec(".text"), sec(".rodata"),
                sec(".bss"), stack.c_str());
  }
  std::printf("* at one instruction a cycle, 216 MHz (the Pixhawk 4's STM32F765). QEMU counts instructions,\n"
              "  not cycles: no pipeline, caches, flash wait states or FPU latencies (vdiv/vsqrt 14 cycles).\n");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  cortex_m7_table();
  return 0;
}
