#pragma once
/// @file The ArduPilot parameter file of a configuration (`export --format ardupilot-params`), for
/// `sim_vehicle.py --add-param-file` and for ground stations: the scripting frame, the motor
/// outputs, the PWM → input mapping with a linear thrust curve, the hover throttle, and dodeca's
/// model-based rate and angle gains in ArduPilot's units. The derivation is in docs/flight.md.
///
/// ArduPilot's chain (AP_MotorsMatrix, AP_MotorsMulticopter): the rate loops output normalised
/// roll, pitch, yaw o_a; motor i gets the thrust command t_i = throttle·f_thr,i + Σ_a o_a f_a,i
/// (the scripting frame's factors, ardupilot_factors); thrust_to_actuator maps t to the output with
/// MOT_SPIN_MIN 0, MOT_SPIN_MAX 1 and MOT_THST_EXPO 0 (linear) unchanged, and the output to
/// MOT_PWM_MIN..MAX, which `dodeca sitl` maps back to u_min..u_max. So a unit output o_a changes
/// the inputs by Δu = (u_max − u_min) f_a and the torque by M_tt Δu: its FRD component a is the
/// torque per unit output T_a (N m), from k_th, k_to, the lever arms (in M_tt) and the factors.
/// dodeca's rate loop commands J_a (k_rate e_ω + ki_rate ∫e_ω); ArduPilot's P and I are these
/// over T_a.

#include <array>
#include <string>

#include "dodeca/config/configuration.hpp"
#include "dodeca/types.hpp"

namespace dodeca::io {

/// The motor factors of the scripting frame, from the allocation matrix C (n × 6): its columns in
/// FRD, roll/pitch/yaw scaled to a largest magnitude of 0.5 (AP_MotorsMatrix's normalisation),
/// throttle to 1, and for 6DOF forward/right together to 1 (zero columns stay zero).
struct ArdupilotFactors {
  VectorX roll, pitch, yaw, throttle, forward, right;
};
/// @throws InputError if C is not n × 6 for n = c.size() or not finite.
[[nodiscard]] ArdupilotFactors ardupilot_factors(const Configuration& c, const AllocationMatrix& C, int dof);

/// What dodeca's tuning chose for one FRD axis (roll, pitch, yaw), in dodeca's units.
struct AxisTuning {
  double inertia_kgm2 = 0.0;           ///< J_aa (the same in FLU and FRD)
  double k_att = 0.0;                  ///< attitude P (1/s)
  double k_rate = 0.0;                 ///< rate P (1/s): torque = J k_rate e_ω
  double ki_rate = 0.0;                ///< rate I (1/s²)
  double rate_integral_limit_nm = 0.0; ///< largest torque of the rate integral
  double torque_authority_nm = 0.0;    ///< symmetric torque margin around hover
};

/// The inputs of the parameter file beyond the configuration.
struct ArdupilotParamInput {
  int dof = 4;
  std::string allocation_name = "pinv";
  int pwm_min = 1000;
  int pwm_max = 2000;
  VectorX hover_input;                 ///< u^h (n)
  std::array<AxisTuning, 3> axes{};    ///< roll, pitch, yaw
  double rate_bandwidth[3] = {0, 0, 0};  ///< ω of each rate loop (rad/s), for the comments
};

/// ArduPilot's gains of one axis.
struct ArdupilotAxisGains {
  double torque_per_output_nm = 0.0;   ///< T_a
  double rat_p = 0.0, rat_i = 0.0, rat_d = 0.0, rat_ff = 0.0, rat_imax = 0.0;
  double ang_p = 0.0;                  ///< ATC_ANG_*_P (1/s)
  double accel_max_cdss = 0.0;         ///< ATC_ACCEL_*_MAX (cdeg/s²), clipped to ArduPilot's 0..180000
};

/// ArduPilot's largest ATC_ACCEL_*_MAX (cdeg/s², AC_AttitudeControl.cpp's @Range).
inline constexpr double kArdupilotAccelMaxCdss = 180000.0;

/// T_a of the three FRD axes: the FRD torque component a of M_tt (u_max − u_min) f_a.
[[nodiscard]] Vector3 torque_per_output(const Configuration& c, const ArdupilotFactors& f);

/// The rate and angle gains: rat_p = J k_rate / T, rat_i = J ki_rate / T, rat_d = rat_ff = 0
/// (dodeca's rate loop is a PI), rat_imax = min(1, integral limit / T), ang_p = k_att,
/// accel_max = authority / J in cdeg/s².
[[nodiscard]] ArdupilotAxisGains ardupilot_axis_gains(const AxisTuning& a, double torque_per_output_nm);

/// MOT_THST_HOVER: the throttle t whose throttle-only command t f_thr best reproduces u^h
/// (least squares of (u^h − u_min)/(u_max − u_min) ≈ t f_thr; exact for the pseudo-inverse when
/// u_min = 0).
[[nodiscard]] double ardupilot_hover_throttle(const Configuration& c, const ArdupilotFactors& f, const VectorX& u_h);

/// SERVOn_FUNCTION of motor k (1-based): 33..40 for motors 1..8, 82..85 for 9..12, 160.. for
/// 13..32 (SRV_Channel.h, k_motor1.. k_motor32). @throws InputError for k outside 1..32.
[[nodiscard]] int ardupilot_motor_function(int k);

/// The file: "NAME VALUE" lines (sim_vehicle.py and Mission Planner read them), '#' comments.
/// @throws InputError for more than 32 modules (ArduPilot's motor limit) or bad inputs.
[[nodiscard]] std::string ardupilot_param_text(const Configuration& c, const ArdupilotFactors& f,
                                               const ArdupilotParamInput& in);

}  // namespace dodeca::io
