#pragma once
/// @file MuJoCo (Debian's libmujoco) as a flight engine and as the reader of dodeca's MJCF: a
/// model loaded from MJCF text, a summary of what MuJoCo compiled, and the `mujoco` BodyEngine.
/// The header names no MuJoCo type; the library stays private to dodeca_sim.

#include <memory>
#include <string>

#include "dodeca/sim/rigid_body.hpp"

namespace dodeca::sim {

/// What MuJoCo compiled from an MJCF document.
struct MujocoSummary {
  int version = 0;       ///< mj_version(), e.g. 222 for 2.2.2
  int bodies = 0;        ///< nbody, the world included
  int actuators = 0;     ///< nu
  int sites = 0;         ///< nsite
  int geoms = 0;         ///< ngeom
  double mass_kg = 0.0;  ///< mass of the world's subtree (every body)
};

/// Compiles `mjcf` with mj_loadXML (from memory, through MuJoCo's virtual file system).
/// @throws InputError with MuJoCo's own message if it refuses the document.
[[nodiscard]] MujocoSummary load_mujoco_model(const std::string& mjcf);

/// The `mujoco` engine: mj_step of the vehicle's free body. State in and out of MuJoCo's qpos /
/// qvel each step (position and linear velocity in I, the attitude q_IB, the body rate Ω in B: a
/// free joint's angular velocity is body-local), so the flight loop's state stays dodeca's.
/// - Motor lag: the exact solution of u̇ = (sat(u_cmd) − u)/τ_m over the step; ctrl is its mean
///   over the step, so the impulse of each rotor equals the lagged input's.
/// - Effectiveness: each actuator's gain is w_i.
/// - Wind force (I) and body torque (B) as the free joint's applied generalised force; a payload at
///   the centre of mass adds to the body's mass (inertia unchanged, as in the rk4 engine).
class MujocoEngine final : public BodyEngine {
 public:
  /// @throws InputError if the model does not load, or its mass, inertia or actuator count differ
  /// from the plant's (relative tolerance kModelAgreement).
  MujocoEngine(const PlantModel& plant, double motor_time_constant_s, const std::string& mjcf);
  ~MujocoEngine() override;
  MujocoEngine(const MujocoEngine&) = delete;
  MujocoEngine& operator=(const MujocoEngine&) = delete;

  void set_effectiveness(const VectorX& w) override;
  void step(RigidBodyState& s, const VectorX& u_cmd, const ExternalLoads& loads, double dt) override;

  /// Relative agreement of the MuJoCo model's mass and inertia with the plant's: MuJoCo
  /// diagonalises a `fullinertia` to about 1e-8; another vehicle differs by far more.
  static constexpr double kModelAgreement = 1e-6;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dodeca::sim
