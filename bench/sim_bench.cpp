// Real-time factor of the flight simulator (target >= 1000x real time): simulated
// seconds per wall-clock second for 16-module vehicles at 1 kHz with the constrained allocator
// (matrix allocation with a-posteriori scaling into [u_min, u_max]) in the loop, for both flight
// engines: rk4 (dodeca's own) and mujoco (MuJoCo steps the vehicle's MJCF), the same flights.

#include <benchmark/benchmark.h>

#include "dodeca/api/simulate.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/io/mjcf.hpp"
#include "dodeca/sim/allocation_bridge.hpp"
#include "dodeca/sim/simulator.hpp"

namespace {

using namespace dodeca;

constexpr double kSimulated = 10.0;  // s per iteration

void run(benchmark::State& state, const char* name, sim::Scenario sc, bool wake, bool noise,
         allocation::Method method = allocation::Method::kPinv,
         sim::RealtimeAllocator rt = sim::RealtimeAllocator::kMatrix, sim::Engine engine = sim::Engine::kRk4) {
  const Configuration c = builtin(name);
  const sim::PlantModel plant = sim::plant_from_configuration(c);
  sim::SimOptions o;
  o.engine = engine;
  if (engine == sim::Engine::kMujoco) {
    io::MjcfOptions mo;
    mo.modules_as_bodies = false;
    o.mujoco_model = io::mjcf(c, io::export_hover_input(c), mo);
  }
  o.scenario = sc;
  o.duration_s = kSimulated;
  o.log_rate_hz = 10.0;
  o.wake.enabled = wake;
  o.noise.enabled = noise;
  o.allocator_factory = sim::realtime_allocator_factory(rt, sim::method_allocator_factory(c, method));
  for (auto _ : state) {
    const sim::SimResult r = sim::simulate(plant, o);
    benchmark::DoNotOptimize(r.metrics.mean_motor_input);
  }
  // Simulated seconds per wall-clock second = the real-time factor.
  state.counters["real_time_factor"] =
      benchmark::Counter(kSimulated * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(kSimulated * 1000.0 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}

void BM_Hover_Array4x4_1kHz(benchmark::State& s) { run(s, "array-4x4", sim::Scenario::kHover, false, false); }
void BM_Translate_Array4x4_1kHz(benchmark::State& s) { run(s, "array-4x4", sim::Scenario::kTranslate, false, false); }
void BM_Hover_TetraHexadeca_WakeNoise_1kHz(benchmark::State& s) {
  run(s, "tetra-hexadeca", sim::Scenario::kHover, true, true);
}
void BM_Failure_TetraHexadeca_1kHz(benchmark::State& s) { run(s, "tetra-hexadeca", sim::Scenario::kFailure, false, false); }
void BM_Hover_Array4x4_SphereAllocation_1kHz(benchmark::State& s) {
  run(s, "array-4x4", sim::Scenario::kHover, false, false, allocation::Method::kSphere);
}
void BM_Translate_Array4x4_Wls_1kHz(benchmark::State& s) {
  run(s, "array-4x4", sim::Scenario::kTranslate, false, false, allocation::Method::kPinv, sim::RealtimeAllocator::kWls);
}
void BM_Translate_Array4x4_Sequential_1kHz(benchmark::State& s) {
  run(s, "array-4x4", sim::Scenario::kTranslate, false, false, allocation::Method::kPinv,
      sim::RealtimeAllocator::kSequential);
}
void BM_Hover_Quadrotor_1kHz(benchmark::State& s) { run(s, "quadrotor", sim::Scenario::kHover, false, false); }
// The same flights with the mujoco engine (BM_..._Mujoco next to its rk4 twin above).
constexpr auto kMujoco = sim::Engine::kMujoco;
void BM_Hover_Quadrotor_1kHz_Mujoco(benchmark::State& s) {
  run(s, "quadrotor", sim::Scenario::kHover, false, false, allocation::Method::kPinv, sim::RealtimeAllocator::kMatrix,
      kMujoco);
}
void BM_Hover_Array4x4_1kHz_Mujoco(benchmark::State& s) {
  run(s, "array-4x4", sim::Scenario::kHover, false, false, allocation::Method::kPinv, sim::RealtimeAllocator::kMatrix,
      kMujoco);
}
void BM_Translate_Array4x4_1kHz_Mujoco(benchmark::State& s) {
  run(s, "array-4x4", sim::Scenario::kTranslate, false, false, allocation::Method::kPinv,
      sim::RealtimeAllocator::kMatrix, kMujoco);
}
void BM_Hover_TetraHexadeca_WakeNoise_1kHz_Mujoco(benchmark::State& s) {
  run(s, "tetra-hexadeca", sim::Scenario::kHover, true, true, allocation::Method::kPinv,
      sim::RealtimeAllocator::kMatrix, kMujoco);
}
void BM_Failure_TetraHexadeca_1kHz_Mujoco(benchmark::State& s) {
  run(s, "tetra-hexadeca", sim::Scenario::kFailure, false, false, allocation::Method::kPinv,
      sim::RealtimeAllocator::kMatrix, kMujoco);
}

// Memory of the series a long run keeps (1000 s of hover at the 100 Hz log rate, 100 001 samples):
// every sample (cap 0, the behaviour before the cap) against the api's cap kMaxKeptSamples.
// Counter kept_mb: the samples' bytes, their motor-input vectors included.
void series_memory(benchmark::State& state, std::size_t cap) {
  const sim::PlantModel plant = sim::plant_from_configuration(builtin("array-4x4"));
  sim::SimOptions o;
  o.duration_s = 1000.0;
  o.max_kept_samples = cap;
  double bytes = 0.0;
  for (auto _ : state) {
    const sim::SimResult r = sim::simulate(plant, o);
    bytes = static_cast<double>(r.samples.capacity() * sizeof(sim::SimSample));
    for (const auto& s : r.samples) bytes += static_cast<double>(s.u.size() * sizeof(double));
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["kept_mb"] = bytes / 1e6;
}
void BM_SeriesMemory_1000s_AllSamples(benchmark::State& s) { series_memory(s, 0); }
void BM_SeriesMemory_1000s_Capped(benchmark::State& s) { series_memory(s, api::kMaxKeptSamples); }

BENCHMARK(BM_SeriesMemory_1000s_AllSamples)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_SeriesMemory_1000s_Capped)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Hover_Quadrotor_1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Hover_Array4x4_1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Translate_Array4x4_1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Hover_Array4x4_SphereAllocation_1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Translate_Array4x4_Wls_1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Translate_Array4x4_Sequential_1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Hover_TetraHexadeca_WakeNoise_1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Failure_TetraHexadeca_1kHz)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Hover_Quadrotor_1kHz_Mujoco)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Hover_Array4x4_1kHz_Mujoco)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Translate_Array4x4_1kHz_Mujoco)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Hover_TetraHexadeca_WakeNoise_1kHz_Mujoco)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Failure_TetraHexadeca_1kHz_Mujoco)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
