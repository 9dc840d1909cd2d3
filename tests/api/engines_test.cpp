// The two flight engines on the same flights: every built-in × {hover, step, translate, failure},
// 10 s at 1 kHz, rk4 (dodeca's own integrator) against mujoco (MuJoCo stepping the vehicle's
// MJCF). The controller, the allocator and the scenario are the same; the engines differ in how
// they integrate (docs/flight.md), so the trajectories agree to the tolerances stated here.

#include <gtest/gtest.h>

#include <cstdio>

#include "dodeca/api/simulate.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {
namespace {

/// Largest distance between the engines' positions over a 10 s flight at 1 kHz (measured: hover
/// below 1e-11 m, steps and translations 1e-7 m, failures 4e-6 m; the engines part only where the
/// vehicle turns, by MuJoCo's second-order rotation update).
constexpr double kHoverPositionAgreement = 1e-6;      // m
constexpr double kManoeuvrePositionAgreement = 1e-4;  // m
/// Step figures: relative agreement, or one log interval for the times.
constexpr double kMetricRelative = 1e-3;
constexpr double kLogInterval = 0.01;  // s (100 Hz)

double max_position_difference(const SimulateReport& a, const SimulateReport& b) {
  const auto& sa = a.result.samples;
  const auto& sb = b.result.samples;
  EXPECT_EQ(sa.size(), sb.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < std::min(sa.size(), sb.size()); ++k) {
    EXPECT_EQ(sa[k].t, sb[k].t);
    worst = std::max(worst, (sa[k].x - sb[k].x).norm());
  }
  return worst;
}

void expect_close(double a, double b, double slack, const char* what) {
  EXPECT_LE(std::abs(a - b), std::max(kMetricRelative * std::abs(a), slack)) << what << ": rk4 " << a << ", mujoco " << b;
}

TEST(FlightEngines, EveryBuiltinFliesAlikeInBothEngines) {
  for (const BuiltinInfo& info : builtin_list()) {
    const Configuration c = builtin(info.name);
    for (const char* scenario : {"hover", "step", "translate", "failure"}) {
      SCOPED_TRACE(info.name + " " + scenario);
      SimulateRequest q;
      q.scenario = scenario;
      q.duration = 10.0;
      q.dt = 0.001;
      SimulateReport rk4, mj;
      try {
        rk4 = simulate(c, q);
      } catch (const InfeasibleError& e) {
        q.engine = "mujoco";
        EXPECT_THROW((void)simulate(c, q), InfeasibleError) << "rk4: " << e.what();
        continue;
      }
      q.engine = "mujoco";
      mj = simulate(c, q);
      EXPECT_EQ(to_json(mj)["engine"], "mujoco");
      EXPECT_EQ(to_json(rk4)["engine"], "rk4");
      const auto& a = rk4.result.metrics;
      const auto& b = mj.result.metrics;
      EXPECT_EQ(a.stable, b.stable) << rk4.result.message << " | " << mj.result.message;
      EXPECT_EQ(rk4.result.failed_rotors, mj.result.failed_rotors);
      EXPECT_EQ(rk4.result.reallocated, mj.result.reallocated);
      const double dx = max_position_difference(rk4, mj);
      std::printf("engines %-16s %-9s max |x_rk4 - x_mujoco| = %.3g m, overshoot %.4g / %.4g %%, settling %.3g / %.3g s, "
                  "mean input %.6g / %.6g\n",
                  info.name.c_str(), scenario, dx, a.overshoot_percent, b.overshoot_percent, a.settling_time_s,
                  b.settling_time_s, a.mean_motor_input, b.mean_motor_input);
      if (!a.stable) continue;
      EXPECT_LE(dx, std::string(scenario) == "hover" ? kHoverPositionAgreement : kManoeuvrePositionAgreement);
      expect_close(a.mean_motor_input, b.mean_motor_input, 1e-6, "mean motor input");
      expect_close(a.overshoot_percent, b.overshoot_percent, 0.05, "overshoot (%)");
      expect_close(a.settling_time_s, b.settling_time_s, kLogInterval, "settling time");
      expect_close(a.max_attitude_error_deg, b.max_attitude_error_deg, 1e-3, "max attitude error");
    }
  }
}

TEST(FlightEngines, AnUnknownEngineNamesTheAllowedOnes) {
  SimulateRequest q;
  q.engine = "bullet";
  try {
    (void)simulate(builtin("quadrotor"), q);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--engine: unknown engine 'bullet' (expected rk4 or mujoco)");
  }
}

}  // namespace
}  // namespace dodeca::api
