// Long runs: the kept series is capped and evenly decimated while every sample still streams,
// the metrics do not depend on the cap, and a cancelled run stops with what it has.

#include <gtest/gtest.h>

#include <cmath>

#include "dodeca/config/builtins.hpp"
#include "dodeca/sim/simulator.hpp"

namespace dodeca::sim {
namespace {

SimOptions step_run(std::size_t cap) {
  SimOptions o;
  o.scenario = Scenario::kStep;
  o.duration_s = 6.0;
  o.max_kept_samples = cap;
  return o;
}

TEST(LongRun, CappedSeriesIsEvenlyDecimatedAndMetricsAreUnchanged) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  const SimResult all = simulate(p, step_run(0));
  long streamed = 0;
  double last_t = -1.0;
  SimOptions o = step_run(64);
  o.on_sample = [&](const SimSample& s) {
    EXPECT_GT(s.t, last_t);  // in time order, each once
    last_t = s.t;
    ++streamed;
  };
  const SimResult capped = simulate(p, o);
  ASSERT_EQ(all.samples.size(), 601u);  // 6 s at 100 Hz, both ends
  EXPECT_EQ(capped.recorded_samples, 601);
  EXPECT_EQ(streamed, 601);
  EXPECT_LE(capped.samples.size(), 65u);  // the cap plus the closing sample
  EXPECT_GE(capped.samples.size(), 32u);
  EXPECT_EQ(capped.samples.front().t, 0.0);
  EXPECT_DOUBLE_EQ(capped.samples.back().t, all.samples.back().t);
  // Evenly spaced up to the closing sample: every kept sample is one of the full series.
  const double spacing = capped.samples[1].t - capped.samples[0].t;
  for (std::size_t i = 1; i + 1 < capped.samples.size(); ++i)
    EXPECT_NEAR(capped.samples[i].t - capped.samples[i - 1].t, spacing, 1e-9) << i;
  // The metrics are accumulated sample by sample, not from the kept series.
  EXPECT_EQ(capped.metrics.settling_time_s, all.metrics.settling_time_s);
  EXPECT_EQ(capped.metrics.rise_time_s, all.metrics.rise_time_s);
  EXPECT_EQ(capped.metrics.overshoot_percent, all.metrics.overshoot_percent);
  EXPECT_EQ(capped.metrics.mean_motor_input, all.metrics.mean_motor_input);
  EXPECT_TRUE(all.metrics.settling_time_s > 0.0);
  EXPECT_FALSE(all.interrupted);
}

TEST(LongRun, ACancelledRunStopsWithWhatItHas) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  SimOptions o = step_run(0);
  o.duration_s = 1000.0;
  long seen = 0;
  o.on_sample = [&](const SimSample&) {
    if (++seen == 50) o.cancel.request();  // as Ctrl-C would, part-way
  };
  const SimResult r = simulate(p, o);
  EXPECT_TRUE(r.interrupted);
  EXPECT_GE(r.recorded_samples, 50);
  EXPECT_LT(r.recorded_samples, 100000);  // far from the 100001 samples of the full run
  EXPECT_NE(r.message.find("interrupted"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace dodeca::sim
