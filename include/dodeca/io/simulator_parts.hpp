#pragma once
/// @file How the simulator exports (MJCF, URDF, SDF) describe a vehicle: the propeller disc that
/// spins on a joint in URDF and SDF, the frame body that carries the rest of the mass, the
/// rotor-speed model of Gazebo's motor plugin, and where the vehicle starts above the ground.
///
/// Mass properties stay exact: whatever a format splits off the modules (the propeller links) is
/// taken out of the frame body again, so the parts add up to m_κ (eq. 3) and J_κ (eq. 4).

#include "dodeca/config/configuration.hpp"
#include "dodeca/types.hpp"

namespace dodeca::io {

/// Radius of the prototype's 39.3 cm propeller (Section VI.A), m.
inline constexpr double kPropellerRadius = 0.393 / 2.0;
/// Thickness of the drawn propeller disc, m.
inline constexpr double kPropellerDiscThickness = 0.004;
/// Share of a module's mass given to its propeller link in URDF and SDF (a 17 g propeller on the
/// 1.7 kg prototype module). Scaled down when the module inertia is too small to give it up.
inline constexpr double kPropellerMassFraction = 0.01;
/// Height of the lowest frame point above the ground plane z = 0 where the MJCF and SDF models
/// start, m.
inline constexpr double kStartClearance = 0.5;

/// A propeller as a uniform thin disc of radius kPropellerRadius, in its own frame (z = spin axis).
struct PropellerDisc {
  double mass_kg = 0.0;
  Vector3 principal_inertia_kgm2 = Vector3::Zero();  ///< (I_xx, I_yy, I_zz) about its centre
};

/// The vehicle as a frame body at the centre of mass plus n propeller discs at the module centres,
/// their axes along η_i. frame + Σ discs = (m_κ, J_κ) exactly (eqs. 3–4).
struct SpinningRotorSplit {
  double frame_mass_kg = 0.0;
  Matrix3 frame_inertia_kgm2 = Matrix3::Zero();  ///< about the centre of mass, body axes
  PropellerDisc propeller;
};

/// The split used by URDF and SDF. The disc takes kPropellerMassFraction of a module's mass, or
/// less so that J^mdl minus the disc keeps at least half of its smallest principal moment.
[[nodiscard]] SpinningRotorSplit spinning_rotor_split(const Configuration& c);

/// Rotation whose z axis is `eta` (shortest arc from +z; 180° about x for −z): the frame of a
/// rotor site, link or joint.
[[nodiscard]] Matrix3 rotor_frame(const Vector3& eta);

/// An inertia tensor as principal moments in a rotated frame: J = frame diag(moments) frameᵀ, frame
/// a proper rotation. The exports write inertias this way so that a reader's own eigen solver (MuJoCo
/// diagonalises a full inertia to about 1e-8) adds no error.
struct PrincipalInertia {
  Vector3 moments = Vector3::Zero();
  Matrix3 frame = Matrix3::Identity();
};
[[nodiscard]] PrincipalInertia principal_inertia(const Matrix3& J);

/// Fixed-axis roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation: URDF's `rpy` and the
/// angles of an SDF `<pose>`.
[[nodiscard]] Vector3 fixed_axis_rpy(const Matrix3& R);

/// Height of the centre of mass at which the lowest frame vertex is kStartClearance above z = 0, m.
[[nodiscard]] double start_height_m(const Configuration& c);

/// Gazebo's multicopter motor model (thrust = motorConstant ω², drag torque = momentConstant ·
/// thrust) matched to dodeca's u = (ω / ω_1)², ω_1 the speed at u = 1 (docs/exports.md): ω_1 from
/// the static thrust coefficient kPropellerThrustCoefficient of a propeller of kPropellerRadius at
/// sea level, then motorConstant = k_th / ω_1² and momentConstant = k_to / k_th, so that the thrust
/// and torque at every u are dodeca's exactly whatever ω_1 is. maxRotVelocity = ω_1 √u_max.
struct RotorSpeedModel {
  double unit_input_rot_velocity_radps = 0.0;  ///< ω_1
  double max_rot_velocity_radps = 0.0;         ///< ω_1 √u_max
  double motor_constant = 0.0;   ///< N / (rad/s)²
  double moment_constant = 0.0;  ///< m
};
/// C_T = T / (ρ n² D⁴) of a 15–16 inch two-blade propeller at rest (n in rev/s).
inline constexpr double kPropellerThrustCoefficient = 0.10;
/// Air density at sea level, kg/m³.
inline constexpr double kAirDensity = 1.225;
[[nodiscard]] RotorSpeedModel rotor_speed_model(const ModuleParams& p);

}  // namespace dodeca::io
