#pragma once
/// @file Closed-loop flight simulation scenarios (Sections II.C and VI): hover (the Table II
/// quantity), position step, yaw step, lateral translation and rotor failure.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dodeca/cancel.hpp"
#include "dodeca/sim/allocator.hpp"
#include "dodeca/sim/controller.hpp"
#include "dodeca/sim/flight_engine.hpp"
#include "dodeca/sim/rigid_body.hpp"
#include "dodeca/sim/wake.hpp"

namespace dodeca::sim {

enum class Scenario { kHover, kStep, kYawStep, kTranslate, kFailure };

[[nodiscard]] const char* to_string(Scenario s) noexcept;
/// "hover" | "step" | "yaw-step" | "translate" | "failure". @throws InputError listing the valid ones.
[[nodiscard]] Scenario scenario_from_string(const std::string& s);

/// Gaussian sensor noise on the controller's measurements (seeded: reproducible).
struct NoiseOptions {
  bool enabled = false;
  std::uint64_t seed = 1;
  double position_std_m = 0.005;
  double velocity_std_mps = 0.01;
  double attitude_std_rad = 0.002;
  double rate_std_radps = 0.005;
};

/// Constant disturbance: wind force (inertial frame) and torque (body frame).
struct DisturbanceOptions {
  Vector3 force_I = Vector3::Zero();
  Vector3 torque_B = Vector3::Zero();
};

/// A scheduled event.
struct SimEvent {
  enum class Kind { kRotorFailure, kPayloadChange };
  Kind kind = Kind::kRotorFailure;
  double time_s = 0.0;
  int rotor = 0;          ///< kRotorFailure: rotor index
  double mass_kg = 0.0;   ///< kPayloadChange: added mass (negative = dropped)
};

/// Builds the allocator the controller uses, around a given hover input (a real-time constrained
/// allocator from the allocation library can be plugged in here).
using AllocatorFactory = std::function<std::unique_ptr<Allocator>(const ActuationMatrix& M_tt, const Wrench& t_h,
                                                                  double u_min, double u_max, const VectorX& u_h)>;

struct SimSample;

struct SimOptions {
  Scenario scenario = Scenario::kHover;
  double duration_s = 10.0;
  double dt_s = 0.001;                 ///< integration step: 1 kHz
  Engine engine = Engine::kRk4;        ///< what integrates the rigid body (flight_engine.hpp)
  /// Engine::kMujoco: the vehicle's MJCF (io::mjcf with modules_as_bodies = false; api::simulate
  /// writes it from the configuration).
  std::string mujoco_model;
  int control_decimation = 1;          ///< controller runs every k steps
  double motor_time_constant_s = kDefaultMotorTimeConstant;
  double log_rate_hz = 100.0;          ///< rate of the recorded time series
  WakeOptions wake;
  NoiseOptions noise;
  DisturbanceOptions disturbance;
  std::vector<SimEvent> events;        ///< extra events (the failure scenario adds its own)
  TuningOptions tuning;
  /// Scenario parameters.
  double step_time_s = 1.0;            ///< when the step / translation / failure starts
  double step_m = 1.0;                 ///< step (z) and translation (x) distance
  double yaw_step_rad = 0.5235987755982988;  ///< 30°
  int failed_rotor = 0;                ///< failure scenario: which rotor
  double failure_detection_s = 0.05;   ///< delay before the controller re-allocates
  /// Hover statistics are taken over t ≥ stats_start_fraction × duration (after spool-up of the
  /// integrators; the paper averages over the hover time).
  double stats_start_fraction = 0.5;
  /// Stability: the run diverged if the position error exceeds this (m) or the tilt this (rad).
  double divergence_position_m = 5.0;
  double divergence_tilt_rad = 1.3962634015954636;  // 80°
  /// Settling band: fraction of the step size.
  double settling_band = 0.05;
  /// Settled at the end: position error over the last second below this (m).
  double final_position_tolerance_m = 0.25;
  AllocatorFactory allocator_factory;  ///< empty: pseudo-inverse with a-posteriori scaling
  /// Long runs: every recorded sample is passed to on_sample as it is taken (the CSV streams
  /// through it), and SimResult::samples keeps at most max_kept_samples of them (0: all). At the
  /// cap every second kept sample is dropped and the keep interval doubles, so the kept series stays
  /// evenly spaced over the whole run (plus the last sample) and memory does not grow with the
  /// duration. The metrics are computed as the run goes and do not depend on the cap.
  std::function<void(const SimSample&)> on_sample;
  std::size_t max_kept_samples = 0;
  /// Stops the run at the next step with what it has (SimResult::interrupted).
  CancelToken cancel;
  /// (steps done, steps in all), called about 100 times per run; empty: none.
  std::function<void(std::uint64_t, std::uint64_t)> progress;
  [[nodiscard]] std::string validate() const;
};

/// One recorded sample.
struct SimSample {
  double t = 0.0;
  Vector3 x = Vector3::Zero();
  Vector3 x_ref = Vector3::Zero();
  Vector3 rpy_deg = Vector3::Zero();  ///< roll, pitch, yaw (Z-Y-X Euler angles)
  double yaw_ref_deg = 0.0;
  VectorX u;                          ///< produced motor inputs
  bool saturated = false;
};

struct SimMetrics {
  bool stable = false;
  double mean_motor_input = 0.0;      ///< over rotors (not failed) and the statistics window
  double motor_input_std = 0.0;       ///< spread of all those samples
  VectorX mean_input_per_rotor;
  double max_position_error_m = 0.0;  ///< w.r.t. the shaped reference
  double final_position_error_m = 0.0;
  double max_attitude_error_deg = 0.0;  ///< angle between R and the controller's desired R_d
  double max_tilt_deg = 0.0;
  double max_yaw_error_deg = 0.0;       ///< |ψ − ψ_ref| (w.r.t. the raw reference)
  double yaw_rms_error_deg = 0.0;
  double saturated_fraction = 0.0;      ///< fraction of control steps with scaled/clipped inputs
  double settling_time_s = -1.0;        ///< step scenarios: −1 if not settled
  double overshoot_percent = 0.0;
  double rise_time_s = -1.0;            ///< 10 % → 90 % of the step
};

struct SimResult {
  Scenario scenario = Scenario::kHover;
  Engine engine = Engine::kRk4;
  double duration_s = 0.0;
  ControlMode mode = ControlMode::kUnderactuated;
  int dof = 0;
  ControllerGains gains;
  std::string allocator_name;
  SimMetrics metrics;
  std::vector<SimSample> samples;      ///< at most SimOptions::max_kept_samples (+ the last) when capped
  long recorded_samples = 0;           ///< samples taken (passed to on_sample), kept or not
  bool interrupted = false;            ///< stopped by SimOptions::cancel before the end: partial
  std::vector<int> failed_rotors;
  bool reallocated = false;
  std::string message;                 ///< why not stable / what the failure did
  bool wake_enabled = false;
  VectorX wake_effectiveness;          ///< per rotor
  double hover_input_pinv_mean = 0.0;  ///< mean of the allocator's u^h
};

/// Runs one scenario on `plant`. Never throws for numerical trouble (reports it in `message`
/// with stable = false). @throws InputError for invalid options (the message names the field).
[[nodiscard]] SimResult simulate(const PlantModel& plant, const SimOptions& opt);

/// ZYX Euler angles (roll, pitch, yaw) in radians of a rotation matrix.
[[nodiscard]] Vector3 euler_rpy(const Matrix3& R);

}  // namespace dodeca::sim
