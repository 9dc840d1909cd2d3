// Rotor-wake thrust-loss model (Section VI.C): geometry, calibration, closed-loop effect.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dodeca/config/builtins.hpp"
#include "dodeca/sim/simulator.hpp"
#include "dodeca/sim/wake.hpp"

namespace dodeca::sim {
namespace {

/// Paper, Section VI.C: "Vehicles with rotor overlap required a higher average motor input to
/// hover of about 14%".
constexpr double kPaperWakeIncrease = 0.14;

TEST(Wake, CircleOverlapClosedFormMatchesGridIntegration) {
  const double r = kPropellerRadius;
  EXPECT_NEAR(circle_overlap_area(r, 0.0), std::numbers::pi * r * r, 1e-15);
  EXPECT_EQ(circle_overlap_area(r, 2.0 * r), 0.0);
  EXPECT_EQ(circle_overlap_area(r, 3.0 * r), 0.0);
  // Independent route: count grid cells inside both circles (midpoint rule, error ~ h).
  for (double d : {0.3 * r, r, 1.7 * r}) {
    const int N = 1500;
    const double h = 2.0 * r / N;
    double area = 0.0;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        const double x = -r + (i + 0.5) * h, y = -r + (j + 0.5) * h;
        if (x * x + y * y <= r * r && (x - d) * (x - d) + y * y <= r * r) area += h * h;
      }
    EXPECT_NEAR(circle_overlap_area(r, d), area, 2e-3 * std::numbers::pi * r * r) << "d = " << d;
  }
}

TEST(Wake, PlanarConfigurationsHaveNoOverlapTetrahedraDo) {
  for (const char* name : {"quadrotor", "hexarotor", "array-4x4"}) {
    const VectorX o = wake_overlap(plant_from_configuration(builtin(name)), WakeOptions{});
    EXPECT_EQ(o.maxCoeff(), 0.0) << name;
  }
  for (const char* name : {"tetra-quad", "tetra-deca", "tetra-hexadeca"}) {
    const PlantModel p = plant_from_configuration(builtin(name));
    const VectorX o = wake_overlap(p, WakeOptions{});
    EXPECT_GT(o.maxCoeff(), 0.1) << name;
    // Only modules below another one are affected: the top module of the tetra-quad is free.
    for (int i = 0; i < p.rotors(); ++i) {
      bool has_module_above = false;
      for (int j = 0; j < p.rotors(); ++j)
        if (p.layers[static_cast<std::size_t>(j)] > p.layers[static_cast<std::size_t>(i)]) has_module_above = true;
      if (!has_module_above) {
        EXPECT_EQ(o(i), 0.0) << name << " module " << i;
      }
    }
  }
}

TEST(Wake, DisabledByDefaultIsExactlyNominal) {
  const PlantModel p = plant_from_configuration(builtin("tetra-quad"));
  EXPECT_FALSE(WakeOptions{}.enabled);
  EXPECT_EQ(wake_effectiveness(p, WakeOptions{}), VectorX::Ones(p.rotors()));
}

double mean_tetra_increase(double loss) {
  WakeOptions w;
  w.loss_per_overlap = loss;
  double sum = 0.0;
  for (const char* name : {"tetra-quad", "tetra-deca", "tetra-hexadeca"})
    sum += wake_hover_estimate(plant_from_configuration(builtin(name)), w).increase();
  return sum / 3.0;
}

TEST(Wake, DefaultLossReproducesThePapersFourteenPercent) {
  // Recompute the calibration by bisection on the loss and compare with the shipped constant.
  double lo = 0.0, hi = 0.95;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mean_tetra_increase(mid) < kPaperWakeIncrease ? lo : hi) = mid;
  }
  // The constant is rounded to two digits.
  EXPECT_NEAR(kDefaultWakeLoss, lo, 0.005);
  EXPECT_NEAR(mean_tetra_increase(kDefaultWakeLoss), kPaperWakeIncrease, 0.01);
}

TEST(Wake, ClosedLoopHoverMatchesStaticEstimate) {
  // The controller does not know the wake; its integral action must find the extra input.
  const PlantModel p = plant_from_configuration(builtin("tetra-quad"));
  SimOptions o;
  o.duration_s = 30.0;
  o.wake.enabled = true;
  const SimResult r = simulate(p, o);
  ASSERT_TRUE(r.metrics.stable) << r.message;
  EXPECT_TRUE(r.wake_enabled);
  const WakeHoverEstimate e = wake_hover_estimate(p, o.wake);
  EXPECT_GT(r.metrics.mean_motor_input, e.mean_input_nominal * 1.05);
  // Closed loop may distribute the extra thrust differently from the minimum-norm estimate;
  // the averages agree to a few per cent.
  EXPECT_NEAR(r.metrics.mean_motor_input, e.mean_input_wake, 0.03 * e.mean_input_wake);
}

TEST(Wake, BadOptionsNameTheField) {
  WakeOptions w;
  w.loss_per_overlap = 1.5;
  try {
    (void)wake_overlap(plant_from_configuration(builtin("quadrotor")), w);
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "wake.loss_per_overlap: must be in [0, 1), got 1.500000");
  }
}

}  // namespace
}  // namespace dodeca::sim
