#pragma once
/// @file Rigid-body flight dynamics of a modular vehicle (Section II.C, eqs. 7–9) with first-order
/// motor lag and input saturation, integrated by a fixed-step classical Runge–Kutta (RK4) scheme.
///
/// Frames: I is the inertial frame (z up, gravity G = [0 0 −g], eq. 7), B the body frame of the
/// configuration. The attitude is the unit quaternion q_IB (R = R_IB maps body to inertial
/// vectors, eq. 9); it is renormalised after every step so it stays on SO(3).

#include <vector>

#include "dodeca/types.hpp"

namespace dodeca {
class Configuration;
}

namespace dodeca::sim {

/// Default motor time constant (s): the first-order lag between commanded and produced u.
/// A 39.3 cm propeller on a 465 kV motor spins up in roughly this time (documented estimate,
/// docs/flight.md); overridable in SimOptions::motor_time_constant_s.
inline constexpr double kDefaultMotorTimeConstant = 0.05;

/// The physical model the simulator integrates: everything of a configuration that enters
/// eqs. (7)–(8), plus the rotor geometry used by the wake model. SI units.
/// Invariant: M_tt has n columns; rotor_positions_m / rotor_directions have n entries.
struct PlantModel {
  double mass_kg = 0.0;                  ///< m_κ (eq. 3)
  Matrix3 inertia_kgm2 = Matrix3::Zero();  ///< J_κ about the centre of mass (eq. 4)
  ActuationMatrix M_tt;                  ///< actuation matrix (Definition III.1)
  double u_min = 0.0;                    ///< lower input bound (eq. 1)
  double u_max = 1.0;                    ///< upper input bound (eq. 1)
  std::vector<Vector3> rotor_positions_m;  ///< p_i in metres, centred (wake model only)
  std::vector<Vector3> rotor_directions;   ///< η_i (wake model only)
  std::vector<int> layers;                 ///< layer index of each module (reporting only)

  [[nodiscard]] int rotors() const noexcept { return static_cast<int>(M_tt.cols()); }
  /// Reason the model is invalid ("plant.mass_kg: must be > 0, got 0"), or empty.
  [[nodiscard]] std::string validate() const;
};

/// Builds the plant of a configuration from dodeca::vehicle_mass, vehicle_inertia and
/// actuation_matrix (Facts II.5–II.6).
[[nodiscard]] PlantModel plant_from_configuration(const Configuration& c);

/// Rigid-body state: position x and velocity v in I, attitude q_IB, body rate Ω (eqs. 7–9),
/// and the produced (lagged) motor inputs u.
struct RigidBodyState {
  Vector3 x = Vector3::Zero();
  Vector3 v = Vector3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vector3 omega = Vector3::Zero();
  VectorX u;  ///< produced motor inputs (after the lag)
};

/// External loads on the vehicle, constant over one integration step.
struct ExternalLoads {
  Vector3 force_I = Vector3::Zero();   ///< e.g. wind force, inertial frame (N)
  Vector3 torque_B = Vector3::Zero();  ///< e.g. wind or payload torque, body frame (N m)
  double extra_mass_kg = 0.0;          ///< payload mass carried at the centre of mass
};

/// One rigid-body integrator as the flight loop uses it (a flight engine, flight_engine.hpp).
class BodyEngine {
 public:
  virtual ~BodyEngine() = default;
  /// Per-rotor thrust effectiveness w_i in [0, 1]: the produced wrench is M_tt diag(w) u.
  virtual void set_effectiveness(const VectorX& w) = 0;
  /// Advances `s` by `dt` with `u_cmd` held (zero-order hold, saturated to [u_min, u_max] first),
  /// the motor lag u̇ = (sat(u_cmd) − u) / τ_m and the external loads.
  virtual void step(RigidBodyState& s, const VectorX& u_cmd, const ExternalLoads& loads, double dt) = 0;
};

/// Fixed-step RK4 integrator of eqs. (7)–(9) with motor lag u̇ = (sat(u_cmd) − u) / τ_m (the
/// `rk4` flight engine). Holds a workspace so that a step performs no heap allocation.
class RigidBodyIntegrator final : public BodyEngine {
 public:
  /// @param motor_time_constant_s τ_m > 0. @throws InputError on an invalid plant or τ_m.
  RigidBodyIntegrator(PlantModel plant, double motor_time_constant_s);

  /// Per-rotor thrust effectiveness w_i in [0, 1] (1 nominal, 0 failed, <1 wake loss): the
  /// produced wrench is M_tt diag(w) u.
  void set_effectiveness(const VectorX& w) override;
  [[nodiscard]] const VectorX& effectiveness() const noexcept { return w_; }

  /// Advances `s` by `dt` with the command `u_cmd` held constant (zero-order hold); u_cmd is
  /// saturated to [u_min, u_max] first. Implements eqs. (7)–(9).
  void step(RigidBodyState& s, const VectorX& u_cmd, const ExternalLoads& loads, double dt) override;

  /// Body wrench [f; τ] produced by inputs u (with the effectiveness), Fact II.6.
  [[nodiscard]] Wrench wrench(const VectorX& u) const;

  [[nodiscard]] const PlantModel& plant() const noexcept { return plant_; }
  [[nodiscard]] double motor_time_constant() const noexcept { return tau_m_; }

 private:
  struct Derivative {
    Vector3 x_dot, v_dot;
    Eigen::Vector4d q_dot;
    Vector3 omega_dot;
    VectorX u_dot;
  };
  void derivative(const Vector3& v, const Eigen::Vector4d& q, const Vector3& omega, const VectorX& u,
                  const ExternalLoads& loads, Derivative& d);

  PlantModel plant_;
  double tau_m_;
  Matrix3 J_inv_;
  VectorX w_;
  ActuationMatrix M_eff_;  ///< M_tt diag(w)
  VectorX u_sat_;
  Derivative k_[4];
  VectorX u_tmp_;
};

/// Quaternion (w, x, y, z) coefficients as a 4-vector and back.
[[nodiscard]] Eigen::Vector4d quat_to_vec(const Eigen::Quaterniond& q);
[[nodiscard]] Eigen::Quaterniond vec_to_quat(const Eigen::Vector4d& v);

}  // namespace dodeca::sim
