#pragma once
/// @file Cascaded multirotor flight controller (position → attitude → rate, PID; Fig. 6) for
/// 4DOF vehicles, a fully actuated mode for 6DOF vehicles, and automatic model-based gains.
///
/// Automatic tuning (the paper's Section VI.B asks for it instead of per-configuration hand
/// tuning): every loop is designed by pole placement on the hover linearisation, including the
/// first-order motor lag τ_m, and its bandwidth is then lowered, if needed, until the command
/// produced by a nominal error uses at most a fixed fraction of the authority that the chosen
/// allocation leaves around hover on that axis. The same rules apply to every configuration.
///
/// Conventions: attitude error e_R = ½ (R_dᵀR − RᵀR_d)^∨ (body frame), rates in the body frame,
/// position loops in the inertial frame (z up). Gains are per axis.

#include <array>
#include <memory>
#include <string>

#include "dodeca/sim/allocator.hpp"
#include "dodeca/sim/rigid_body.hpp"

namespace dodeca::sim {

/// How the controller uses the actuation: thrust along body z + torques (4DOF), or independent
/// 3-D force and torque (6DOF: translates without tilting).
enum class ControlMode { kUnderactuated, kFullyActuated };

[[nodiscard]] const char* to_string(ControlMode m) noexcept;

/// Rules of the automatic tuning. All are dimensionless ratios or nominal manoeuvre sizes, the
/// same for every configuration.
struct TuningOptions {
  /// Rate loop (PI, plant J s (τ_m s + 1)): closed-loop poles (s + ω)²(s + 1/τ_m − 2ω), with
  /// ω ≤ rate_pole_factor / τ_m (at 1/3 the three poles coincide).
  double rate_pole_factor = 1.0 / 3.0;
  /// Attitude P gain K_θ = ω_rate / attitude_separation (time-scale separation).
  double attitude_separation = 4.0;
  /// 4DOF lateral position loop: triple pole at ω = min K_θ(x, y) / position_separation.
  double position_separation = 4.0;
  /// Force loops (vertical; lateral in 6DOF; PID on m s² (τ_m s + 1)): poles (s + ω)³(s + 1/τ_m − 3ω)
  /// with ω ≤ force_pole_factor / τ_m (at 1/4 the four poles coincide).
  double force_pole_factor = 0.25;
  /// Nominal attitude error (rad) whose rate-loop torque must fit in the authority fraction.
  double nominal_attitude_error_rad = 0.35;
  /// Nominal position error (m) whose force command must fit in the authority fraction.
  double nominal_position_error_m = 0.5;
  /// Fraction of the axis authority around hover that a nominal error may use.
  double authority_fraction = 0.5;
  /// Largest commanded tilt of a 4DOF vehicle (rad).
  double max_tilt_rad = 0.4363323129985824;  // 25°
  /// Bound on the position integral's contribution (m/s²) and on the rate integral's torque
  /// (as a fraction of the axis authority).
  double max_integral_accel = 3.0;
  double max_rate_integral_fraction = 0.5;

  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Gains and the quantities they were derived from.
struct ControllerGains {
  ControlMode mode = ControlMode::kUnderactuated;
  Vector3 k_att = Vector3::Zero();      ///< attitude P (1/s), body axes
  Vector3 k_rate = Vector3::Zero();     ///< rate P (1/s), body axes (torque = J k_rate e_Ω)
  Vector3 ki_rate = Vector3::Zero();    ///< rate I (1/s²)
  Vector3 kp_pos = Vector3::Zero();     ///< position P (1/s²), inertial axes
  Vector3 kd_pos = Vector3::Zero();     ///< position D (1/s)
  Vector3 ki_pos = Vector3::Zero();     ///< position I (1/s³)
  Vector3 rate_bandwidth = Vector3::Zero();      ///< ω of the rate loop per body axis (rad/s)
  Vector3 position_bandwidth = Vector3::Zero();  ///< ω of the position loops (rad/s)
  Vector3 torque_authority = Vector3::Zero();    ///< symmetric torque margin around hover (N m)
  Vector3 force_authority = Vector3::Zero();     ///< symmetric force margin (N): fx, fy (6DOF), fz
  std::array<bool, 3> torque_limited{};          ///< bandwidth lowered by the authority rule
  std::array<bool, 3> force_limited{};
  double max_tilt_rad = 0.0;
  double max_lateral_accel = 0.0;                ///< m/s², 4DOF: g tan(max tilt)
  double max_integral_accel = 0.0;
  double max_rate_integral_fraction = 0.0;
};

/// Symmetric authority of the allocation around its hover input along wrench axis `axis`:
/// the largest a with u^h ± C e_axis a ∈ U_n (0 if none).
[[nodiscard]] double axis_authority(const Allocator& alloc, int axis, double u_min, double u_max);

/// Derives all gains from mass, inertia, motor lag and the authority of `alloc` (see file doc).
/// @throws InputError if the options are invalid (message names the field).
[[nodiscard]] ControllerGains tune_gains(const PlantModel& plant, const Allocator& alloc, ControlMode mode,
                                         double motor_time_constant_s, const TuningOptions& opt = {});

/// Closed-loop poles of one rate+attitude axis with the motor lag (for reports and tests):
/// roots of τ_m s⁴ + s³ + k_rate s² + (k_rate k_att + ki_rate) s + ki_rate k_att.
[[nodiscard]] Eigen::VectorXcd attitude_axis_poles(double k_att, double k_rate, double ki_rate,
                                                   double motor_time_constant_s);

/// Reference of the outer loop: position, velocity, acceleration feed-forward, yaw.
struct Reference {
  Vector3 x = Vector3::Zero();
  Vector3 v = Vector3::Zero();
  Vector3 a = Vector3::Zero();
  double yaw = 0.0;
};

/// What the controller sees (possibly noisy).
struct Measurement {
  Vector3 x = Vector3::Zero();
  Vector3 v = Vector3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vector3 omega = Vector3::Zero();
};

/// The cascade controller. Holds its integrators; `update` does not allocate.
class FlightController {
 public:
  FlightController(double mass_kg, const Matrix3& inertia_kgm2, std::unique_ptr<Allocator> alloc,
                   ControllerGains gains);

  /// One control step: position loop → desired attitude and force → attitude loop → rate loop →
  /// wrench → allocation. Writes the motor command into `u_cmd` (size n).
  void update(const Reference& ref, const Measurement& meas, double dt, VectorX& u_cmd);

  /// Swaps in a new allocator and gains (re-allocation after a failure); integrators are kept.
  void replace_allocator(std::unique_ptr<Allocator> alloc, ControllerGains gains);

  [[nodiscard]] const Allocator& allocator() const { return *alloc_; }
  [[nodiscard]] const ControllerGains& gains() const noexcept { return gains_; }
  [[nodiscard]] const Wrench& last_wrench() const noexcept { return wrench_; }
  [[nodiscard]] const AllocationFlags& last_flags() const noexcept { return flags_; }
  [[nodiscard]] const Matrix3& desired_attitude() const noexcept { return R_d_; }

 private:
  double m_;
  Matrix3 J_;
  std::unique_ptr<Allocator> alloc_;
  ControllerGains gains_;
  Vector3 int_pos_ = Vector3::Zero();
  Vector3 int_rate_ = Vector3::Zero();
  Wrench wrench_ = Wrench::Zero();
  AllocationFlags flags_;
  Matrix3 R_d_ = Matrix3::Identity();
};

/// Attitude error e_R = ½ (R_dᵀR − RᵀR_d)^∨.
[[nodiscard]] Vector3 attitude_error(const Matrix3& R_d, const Matrix3& R);

/// Angle (rad) of the rotation R_aᵀ R_b.
[[nodiscard]] double rotation_angle(const Matrix3& R_a, const Matrix3& R_b);

}  // namespace dodeca::sim
