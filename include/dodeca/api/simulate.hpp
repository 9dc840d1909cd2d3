#pragma once
/// @file Capability "simulate": closed-loop flight of a configuration (eqs. 7–9, Sections II.C and
/// VI) in one scenario, with the controller tuned from the vehicle and the allocation library's
/// matrices in the loop; the summary metrics, the time series, and its CSV and fig. 18 plot.

#include <nlohmann/json.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "dodeca/api/schema.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/sim/simulator.hpp"

namespace dodeca::api {

/// Default durations: hover long enough for Table II-like statistics, manoeuvres to settle.
inline constexpr double kDefaultHoverDuration = 30.0;
inline constexpr double kDefaultManoeuvreDuration = 20.0;
/// Samples kept in memory for the plot, the JSON series and Python (SimOptions::max_kept_samples):
/// 655 s at the 100 Hz log rate in full, evenly decimated beyond; about 20 MB for 16 rotors.
inline constexpr std::size_t kMaxKeptSamples = std::size_t{1} << 16;

struct SimulateRequest {
  std::string scenario = "hover";      ///< hover | step | yaw-step | translate | failure
  std::optional<double> duration;      ///< seconds (> 0); default kDefaultHoverDuration / kDefaultManoeuvreDuration
  bool wake = false;                   ///< rotor-wake thrust-loss model
  double wake_loss = sim::kDefaultWakeLoss;
  std::string allocation = "pinv";     ///< pinv | sphere | ellipse | power (allocation library)
  std::string allocator = "matrix";    ///< matrix | sequential | wls (real-time allocator in the loop)
  double motor_tau = sim::kDefaultMotorTimeConstant;
  double dt = 0.001;                   ///< integration step (s)
  std::string engine = "rk4";          ///< rk4 (dodeca's own) | mujoco (MuJoCo steps the vehicle's MJCF)
  int failed_rotor = 0;                ///< failure scenario
  double event_time = 1.0;             ///< step / failure time (s)
  bool noise = false;
  std::uint64_t seed = 1;
  std::optional<Vector3> wind;         ///< constant wind force (N, inertial frame)
  double payload_kg = 0.0;             ///< added at payload_time (0: none)
  double payload_time = 1.0;
  std::string csv;                     ///< non-empty: every sample streamed to this CSV file during the run
  std::size_t max_kept_samples = kMaxKeptSamples;
  CancelToken cancel;                  ///< request(): the run stops with what it has (result.interrupted)
  std::function<void(std::uint64_t, std::uint64_t)> progress;  ///< (steps done, steps), or empty
};

/// The computation options of SimulateRequest (the outputs and callbacks are the front ends' own):
/// scenario, duration, wake, wake_loss, allocation, allocator, engine, motor_tau, dt, failed_rotor,
/// event_time, noise, seed, wind, payload_kg (alias payload), payload_time.
[[nodiscard]] const Schema<SimulateRequest>& simulate_schema();

/// The model the flight engine `engine` needs: for mujoco the vehicle's MJCF (io::mjcf, one free
/// body, hover keyframe) at `timestep_s`; empty for rk4.
[[nodiscard]] std::string engine_model(const Configuration& c, sim::Engine engine, double timestep_s);

/// The fields of the flight engine that other verbs share with simulate (sitl): engine (rk4 |
/// mujoco), motor_tau, wake and wake_loss, each written once.
[[nodiscard]] FieldInfo engine_field();
[[nodiscard]] FieldInfo motor_tau_field();
[[nodiscard]] FieldInfo wake_field();
[[nodiscard]] FieldInfo wake_loss_field();

struct SimulateReport {
  std::string name;
  SimulateRequest request;
  sim::SimOptions options;  ///< as run (duration resolved)
  sim::SimResult result;
};

/// Runs the scenario. @throws InputError for bad options (naming the option); InfeasibleError
/// when the vehicle cannot be flown at all (no sample recorded: the message says why).
[[nodiscard]] SimulateReport simulate(const Configuration& c, const SimulateRequest& request = {});

/// The `dodeca simulate --json` summary: name, scenario, duration_s, stable, mean_motor_input,
/// motor_input_std, max_position_error_m, max_attitude_error_deg, saturated_fraction,
/// failed_rotors, dof, control_mode, allocator, engine, ..., wake, gains.
[[nodiscard]] nlohmann::json to_json(const SimulateReport& r);

/// The recorded time series decimated to at most `max_points` samples (first and last kept):
/// {t, position (k × 3), position_ref, rpy_deg (k × 3), yaw_ref_deg, inputs (k × n), saturated}.
[[nodiscard]] nlohmann::json series_json(const SimulateReport& r, int max_points);

/// Writes what the user asked for after the run: the kept time series as CSV (prefer
/// SimulateRequest::csv, which streams every sample) and a fig. 18-style plot (.png/.svg)
/// titled "<name>: <scenario>" (each skipped when its path is empty). @throws InputError naming a
/// file that cannot be written.
void write_flight_files(const SimulateReport& r, const std::string& csv, const std::string& plot);

/// Unit quaternion [w, x, y, z] of the attitude R = Rz(yaw) Ry(pitch) Rx(roll) of a sample
/// (angles in degrees as recorded).
[[nodiscard]] Eigen::Vector4d attitude_quaternion(const sim::SimSample& s);

}  // namespace dodeca::api
