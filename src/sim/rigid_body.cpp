#include "dodeca/sim/rigid_body.hpp"

#include <cmath>
#include <string>

#include "dodeca/config/configuration.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/status.hpp"

namespace dodeca::sim {

std::string PlantModel::validate() const {
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg))
    return "plant.mass_kg: must be finite and > 0, got " + std::to_string(mass_kg);
  if (!inertia_kgm2.allFinite()) return "plant.inertia_kgm2: contains a non-finite entry";
  const Eigen::SelfAdjointEigenSolver<Matrix3> es(0.5 * (inertia_kgm2 + inertia_kgm2.transpose()));
  if (!(es.eigenvalues().minCoeff() > 0.0)) return "plant.inertia_kgm2: must be positive definite";
  if (M_tt.cols() == 0) return "plant.M_tt: has no columns (no rotors)";
  if (!M_tt.allFinite()) return "plant.M_tt: contains a non-finite entry";
  if (!(u_max > u_min)) return "plant.u_max: must exceed u_min";
  const auto n = static_cast<std::size_t>(M_tt.cols());
  if (!rotor_positions_m.empty() && rotor_positions_m.size() != n)
    return "plant.rotor_positions_m: expected " + std::to_string(n) + " entries, got " +
           std::to_string(rotor_positions_m.size());
  if (!rotor_directions.empty() && rotor_directions.size() != n)
    return "plant.rotor_directions: expected " + std::to_string(n) + " entries, got " +
           std::to_string(rotor_directions.size());
  return {};
}

PlantModel plant_from_configuration(const Configuration& c) {
  PlantModel p;
  p.mass_kg = vehicle_mass(c);
  p.inertia_kgm2 = vehicle_inertia(c);
  p.M_tt = actuation_matrix(c);
  p.u_min = c.params().u_min;
  p.u_max = c.params().u_max;
  for (int i = 0; i < c.size(); ++i) {
    p.rotor_positions_m.push_back(c.position_m(i));
    p.rotor_directions.push_back(c.rotor(i));
    p.layers.push_back(c.layer(i));
  }
  return p;
}

Eigen::Vector4d quat_to_vec(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
Eigen::Quaterniond vec_to_quat(const Eigen::Vector4d& v) { return {v(0), v(1), v(2), v(3)}; }

RigidBodyIntegrator::RigidBodyIntegrator(PlantModel plant, double motor_time_constant_s)
    : plant_(std::move(plant)), tau_m_(motor_time_constant_s) {
  if (const std::string why = plant_.validate(); !why.empty()) throw InputError(why);
  if (!(tau_m_ > 0.0) || !std::isfinite(tau_m_))
    throw InputError("motor_time_constant_s: must be finite and > 0, got " + std::to_string(tau_m_));
  J_inv_ = plant_.inertia_kgm2.inverse();
  const int n = plant_.rotors();
  w_ = VectorX::Ones(n);
  M_eff_ = plant_.M_tt;
  u_sat_.resize(n);
  u_tmp_.resize(n);
  for (auto& k : k_) k.u_dot.resize(n);
}

void RigidBodyIntegrator::set_effectiveness(const VectorX& w) {
  if (w.size() != plant_.rotors())
    throw InputError("effectiveness: expected " + std::to_string(plant_.rotors()) + " entries, got " +
                     std::to_string(w.size()));
  w_ = w;
  M_eff_ = plant_.M_tt * w_.asDiagonal();
}

Wrench RigidBodyIntegrator::wrench(const VectorX& u) const { return M_eff_ * u; }

// Implements eqs. (7)–(9): m ẍ = R M_th u + m G (+ external force),
// J Ω̇ = −Ω × J Ω + M_to u (+ external torque), Ṙ = R [Ω]_× (as q̇ = ½ q ⊗ (0, Ω)).
void RigidBodyIntegrator::derivative(const Vector3& v, const Eigen::Vector4d& qv, const Vector3& omega,
                                     const VectorX& u, const ExternalLoads& loads, Derivative& d) {
  const Eigen::Quaterniond q = vec_to_quat(qv);
  const Wrench t = M_eff_ * u;
  const double m = plant_.mass_kg + loads.extra_mass_kg;
  const Vector3 f_I = q * t.head<3>() + loads.force_I;
  d.x_dot = v;
  d.v_dot = f_I / m - Vector3(0.0, 0.0, kGravity);
  // Deviation: a payload is carried at the centre of mass (no inertia or CoM change); an
  // offset payload's moment is passed as loads.torque_B.
  const Vector3 Jw = plant_.inertia_kgm2 * omega;
  d.omega_dot = J_inv_ * (t.tail<3>() + loads.torque_B - omega.cross(Jw));
  // q̇ = ½ q ⊗ (0, Ω): quaternion form of eq. (9).
  d.q_dot(0) = -0.5 * (qv(1) * omega(0) + qv(2) * omega(1) + qv(3) * omega(2));
  d.q_dot(1) = 0.5 * (qv(0) * omega(0) + qv(2) * omega(2) - qv(3) * omega(1));
  d.q_dot(2) = 0.5 * (qv(0) * omega(1) + qv(3) * omega(0) - qv(1) * omega(2));
  d.q_dot(3) = 0.5 * (qv(0) * omega(2) + qv(1) * omega(1) - qv(2) * omega(0));
  d.u_dot = (u_sat_ - u) / tau_m_;
}

void RigidBodyIntegrator::step(RigidBodyState& s, const VectorX& u_cmd, const ExternalLoads& loads, double dt) {
  const int n = plant_.rotors();
  if (u_cmd.size() != n || s.u.size() != n)
    throw InputError("u_cmd: expected " + std::to_string(n) + " entries, got " + std::to_string(u_cmd.size()));
  u_sat_ = u_cmd.cwiseMax(plant_.u_min).cwiseMin(plant_.u_max);
  const Eigen::Vector4d q0 = quat_to_vec(s.q);
  derivative(s.v, q0, s.omega, s.u, loads, k_[0]);
  const double h2 = 0.5 * dt;
  u_tmp_ = s.u + h2 * k_[0].u_dot;
  derivative(s.v + h2 * k_[0].v_dot, q0 + h2 * k_[0].q_dot, s.omega + h2 * k_[0].omega_dot, u_tmp_, loads, k_[1]);
  u_tmp_ = s.u + h2 * k_[1].u_dot;
  derivative(s.v + h2 * k_[1].v_dot, q0 + h2 * k_[1].q_dot, s.omega + h2 * k_[1].omega_dot, u_tmp_, loads, k_[2]);
  u_tmp_ = s.u + dt * k_[2].u_dot;
  derivative(s.v + dt * k_[2].v_dot, q0 + dt * k_[2].q_dot, s.omega + dt * k_[2].omega_dot, u_tmp_, loads, k_[3]);
  const double h6 = dt / 6.0;
  s.x += h6 * (k_[0].x_dot + 2.0 * k_[1].x_dot + 2.0 * k_[2].x_dot + k_[3].x_dot);
  s.v += h6 * (k_[0].v_dot + 2.0 * k_[1].v_dot + 2.0 * k_[2].v_dot + k_[3].v_dot);
  s.omega += h6 * (k_[0].omega_dot + 2.0 * k_[1].omega_dot + 2.0 * k_[2].omega_dot + k_[3].omega_dot);
  s.u += h6 * (k_[0].u_dot + 2.0 * k_[1].u_dot + 2.0 * k_[2].u_dot + k_[3].u_dot);
  const Eigen::Vector4d q1 = q0 + h6 * (k_[0].q_dot + 2.0 * k_[1].q_dot + 2.0 * k_[2].q_dot + k_[3].q_dot);
  s.q = vec_to_quat(q1.normalized());  // stay on SO(3)
}

}  // namespace dodeca::sim
