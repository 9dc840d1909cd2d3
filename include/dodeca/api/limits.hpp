#pragma once
/// @file The allowed range of every numeric option of the front ends (CLI verbs, Python keywords,
/// HTTP request fields), one named constant each, and the check that names the option, the value
/// and the range. The api entry points check their requests with these, so every front end
/// rejects the same values with the same message.

#include <cstdint>
#include <string>

namespace dodeca::api {

/// A closed interval [min, max] of an option, in `unit` (empty for counts).
struct Limit {
  const char* option;  ///< as the CLI spells it, e.g. "--duration"
  double min;
  double max;
  const char* unit;
};

namespace limits {
// simulate (docs/cli.md): the duration and the step count bound the run's time and memory.
inline constexpr Limit kDuration{"--duration", 1e-3, 86400.0, "s"};
inline constexpr Limit kDt{"--dt", 1e-5, 0.02, "s"};
/// Integration steps of one run (duration / dt): about 10 min of one core at the default model.
inline constexpr double kMaxSimulateSteps = 1e8;
inline constexpr Limit kWakeLoss{"--wake-loss", 0.0, 1.0, ""};
inline constexpr Limit kMotorTau{"--motor-tau", 1e-4, 2.0, "s"};
inline constexpr Limit kEventTime{"--event-time", 0.0, 86400.0, "s"};
inline constexpr Limit kWind{"--wind", -1000.0, 1000.0, "N"};
inline constexpr Limit kPayload{"--payload", -100.0, 100.0, "kg"};
inline constexpr Limit kPayloadTime{"--payload-time", 0.0, 86400.0, "s"};
inline constexpr Limit kFailedRotor{"--failed-rotor", 0.0, 999.0, ""};
// sitl (docs/cli.md): the UDP port (0: a free one), the PWM range of u_min..u_max, the idle exit.
inline constexpr Limit kPort{"--port", 0.0, 65535.0, ""};
inline constexpr Limit kPwmMin{"--pwm-min", 1.0, 2999.0, "µs"};
inline constexpr Limit kPwmMax{"--pwm-max", 2.0, 3000.0, "µs"};
inline constexpr Limit kIdleTimeout{"--idle-timeout", 0.0, 86400.0, "s"};
// allocate
inline constexpr Limit kEllipseS{"--s", 1e-6, 1e6, ""};
inline constexpr Limit kGlobalSeconds{"--global-seconds", 0.0, 86400.0, "s"};
inline constexpr Limit kMaxIter{"--max-iter", 1.0, 1e7, ""};
inline constexpr Limit kLawsonMaxIter{"--lawson-max-iter", 1.0, 1e7, ""};
inline constexpr Limit kSweepPoints{"--sweep-points", 2.0, 10000.0, ""};
inline constexpr Limit kHoverInput{"--hover-input", -1e3, 1e3, ""};
inline constexpr Limit kSigma{"--sigma", -1e12, 1e12, "SI units squared"};
// every verb with CONFIG
inline constexpr Limit kRotorTolerance{"--rotor-tolerance", 1e-9, 30.0, "deg"};
// optimize
inline constexpr Limit kModules{"--modules", 1.0, 100.0, ""};
inline constexpr Limit kDof{"--dof", 4.0, 6.0, ""};
inline constexpr Limit kTimeLimit{"--time-limit", 1e-3, 604800.0, "s"};
inline constexpr Limit kThreads{"--threads", 1.0, 64.0, ""};
inline constexpr Limit kIterations{"--iterations", 1.0, 1e12, ""};
inline constexpr Limit kRounds{"--rounds", 0.0, 1e6, ""};            // 0: until --time-limit
inline constexpr Limit kNodeLimit{"--node-limit", 0.0, 2e9, ""};     // 0: none; Cbc counts nodes in an int
inline constexpr Limit kStartSamples{"--start-samples", 0.0, 1e9, ""};  // 0: only the time share
inline constexpr Limit kRootCutPasses{"--root-cut-passes", 0.0, 1e6, ""};  // 0: no root cut loop
inline constexpr Limit kLayers{"--layers", 0.0, 100.0, ""};
inline constexpr Limit kOptimizeS{"--s", 1e-6, 1e6, ""};
inline constexpr Limit kGraphRadius{"--graph-radius", -1.0, 10.0, ""};
inline constexpr Limit kWarmStart{"--warm-start", -1.0, 604800.0, "s"};
inline constexpr Limit kMaxHoverDeflection{"--max-hover-deflection", 0.0, 10.0, "m"};
inline constexpr Limit kMinAuthority{"--min-authority", 0.0, 1e6, "N or N m"};
inline constexpr Limit kCheckpointInterval{"--checkpoint-interval", 1.0, 86400.0, "s"};
// render
inline constexpr Limit kWidth{"--width", 200.0, 8000.0, "px"};
}  // namespace limits

/// "--duration: 1e+12 is out of range (allowed 0.001 to 86400 s)" unless min <= v <= max (NaN is
/// out of every range). @throws InputError.
void check(const Limit& limit, double v);

/// The same message for an integer option (no rounding of large values in the text).
void check(const Limit& limit, long long v);
inline void check(const Limit& limit, int v) { check(limit, static_cast<long long>(v)); }

/// The message of check(), for callers that collect reasons instead of throwing.
[[nodiscard]] std::string out_of_range_message(const Limit& limit, const std::string& value);
/// The same message naming the option as the user spelled it ("duration", "--duration").
[[nodiscard]] std::string out_of_range_message(const Limit& limit, const std::string& value,
                                               const std::string& spelling);
/// "0.001 to 86400 s": the allowed range as the messages and the docs write it.
[[nodiscard]] std::string range_text(const Limit& limit);

}  // namespace dodeca::api
