#pragma once
/// @file MJCF, MuJoCo's model format: the vehicle as one free body whose generalised force for a
/// control vector u is the wrench M_tt u (Fact II.6, eqs. 7–8). Text out; MuJoCo itself validates
/// and simulates it (sim/mujoco_engine.hpp, api export).

#include <string>

#include "dodeca/config/configuration.hpp"
#include "dodeca/types.hpp"

namespace dodeca::io {

struct MjcfOptions {
  /// The exported model: per module a child body with the module's mass and inertia and its visual
  /// geoms (frame tubes, rotor disc, a hull sphere that collides with the scene). false: the form
  /// the flight engine integrates, one body holding m_κ and J_κ (eqs. 3–4) with the rotor sites on
  /// it and no geoms, so that a payload at the centre of mass is a change of that body's mass.
  bool modules_as_bodies = true;
  double timestep_s = 0.001;  ///< <option timestep>
};

/// The vehicle in MJCF (docs/exports.md):
/// - body `vehicle` with a `freejoint`, its origin at the centre of mass, axes the body frame
///   (x forward, y left, z up), starting at start_height_m(c) above z = 0;
/// - per module i a site `rotor_i` at the rotor centre with z = η_i, and a `general` actuator
///   `motor_i` on it (actuator i = module i): ctrl = u_i in [u_min, u_max], gear
///   (0, 0, k_th, 0, 0, ε_i k_to) in the site frame, so thrust k_th u_i along η_i at p_i and drag
///   torque ε_i k_to u_i η_i;
/// - gravity (0, 0, −9.80665), RK4 at options.timestep_s, a site `imu` at the centre of mass with a
///   gyro and an accelerometer;
/// - keyframe `hover`: ctrl = `hover_input` (n entries), at rest.
/// @throws InputError if hover_input has the wrong size.
[[nodiscard]] std::string mjcf(const Configuration& c, const VectorX& hover_input, const MjcfOptions& options = {});

/// The hover input the exports write (MJCF keyframe, SDF comment): u^h = M_tt⁺ t^h when it lies in
/// [u_min, u_max], else the hover-feasibility LP's input. Neither: `warning` says so and the
/// clipped u^h is returned.
[[nodiscard]] VectorX export_hover_input(const Configuration& c, std::string* warning = nullptr);

}  // namespace dodeca::io
