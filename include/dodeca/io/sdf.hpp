#pragma once
/// @file SDFormat 1.9 for Gazebo (gz sim) and PX4's gz SITL: the vehicle's frame as `base_link`,
/// one spinning propeller link per module on a revolute joint about its rotor axis, and Gazebo's
/// multicopter motor plugin per rotor. Validated by libsdformat (parse_sdf).

#include <string>

#include "dodeca/config/configuration.hpp"
#include "dodeca/types.hpp"

namespace dodeca::io {

/// The model (docs/exports.md):
/// - model pose: start_height_m(c) above the ground, body frame x forward, y left, z up (Gazebo's
///   FLU); `base_link` at the centre of mass with the frame's part of spinning_rotor_split(c) and
///   per module a visual and a collision sphere of the frame inradius;
/// - per module i: link `rotor_i` (the propeller disc) at p_i with z = η_i, joint `rotor_i_joint`
///   (revolute about its z), and a `gz-sim-multicopter-motor-model-system` plugin with
///   motorNumber i (the order of the px4-params CA_ROTORs and of the ardupilot-lua motors),
///   turningDirection cw for spin +1, and the constants of rotor_speed_model().
/// The parts add up to m_κ and J_κ (eqs. 3–4).
[[nodiscard]] std::string sdf(const Configuration& c, double motor_time_constant_s);

/// What libsdformat found in an SDF document.
struct SdfSummary {
  std::string model;
  int links = 0;
  int joints = 0;
  int motor_plugins = 0;
  double total_mass_kg = 0.0;
};
/// Loads `text` with libsdformat (sdf::Root::LoadSdfString). @throws InputError with its errors.
[[nodiscard]] SdfSummary parse_sdf(const std::string& text);

}  // namespace dodeca::io
