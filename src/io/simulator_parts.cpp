#include "dodeca/io/simulator_parts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/dodecahedron.hpp"

namespace dodeca::io {

Matrix3 rotor_frame(const Vector3& eta) {
  return Eigen::Quaterniond::FromTwoVectors(Vector3::UnitZ(), eta).toRotationMatrix();
}

PrincipalInertia principal_inertia(const Matrix3& J) {
  const Eigen::SelfAdjointEigenSolver<Matrix3> es(0.5 * (J + J.transpose()));
  PrincipalInertia p;
  p.moments = es.eigenvalues();
  p.frame = es.eigenvectors();
  if (p.frame.determinant() < 0.0) p.frame.col(2) *= -1.0;  // a rotation, not a reflection
  return p;
}

Vector3 fixed_axis_rpy(const Matrix3& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0))};
}

SpinningRotorSplit spinning_rotor_split(const Configuration& c) {
  const ModuleParams& p = c.params();
  const double r2 = kPropellerRadius * kPropellerRadius, h2 = kPropellerDiscThickness * kPropellerDiscThickness;
  // Thin disc of unit mass: I_zz = r²/2, I_xx = I_yy = r²/4 + h²/12.
  const Vector3 unit_disc(0.25 * r2 + h2 / 12.0, 0.25 * r2 + h2 / 12.0, 0.5 * r2);
  const double module_min = Eigen::SelfAdjointEigenSolver<Matrix3>(p.inertia_kgm2).eigenvalues().minCoeff();
  // J^mdl − R J_disc Rᵀ ⪰ J^mdl − λ_max(J_disc) I: keeping λ_max(J_disc) ≤ λ_min(J^mdl) / 2 keeps
  // the frame's share of each module positive definite for every rotor direction.
  const double mass = std::min(kPropellerMassFraction * p.mass_kg, 0.5 * module_min / unit_disc.maxCoeff());
  SpinningRotorSplit s;
  s.propeller.mass_kg = mass;
  s.propeller.principal_inertia_kgm2 = mass * unit_disc;
  s.frame_mass_kg = vehicle_mass(c) - c.size() * mass;
  s.frame_inertia_kgm2 = vehicle_inertia(c);
  const Matrix3 J_disc = s.propeller.principal_inertia_kgm2.asDiagonal();
  for (int i = 0; i < c.size(); ++i) {
    const Matrix3 R = rotor_frame(c.rotor(i));
    const Vector3 r = c.position_m(i);
    // Parallel-axis theorem as in eq. (4), for the disc at the module centre.
    s.frame_inertia_kgm2 -= R * J_disc * R.transpose() + mass * (r.squaredNorm() * Matrix3::Identity() - r * r.transpose());
  }
  s.frame_inertia_kgm2 = 0.5 * (s.frame_inertia_kgm2 + s.frame_inertia_kgm2.transpose());
  return s;
}

double start_height_m(const Configuration& c) {
  const auto& D = geometry::dodecahedron();
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < c.size(); ++i)
    for (const Vector3& v : D.vertices) lowest = std::min(lowest, c.position_m(i).z() + c.params().inradius_m * v.z());
  return kStartClearance - lowest;
}

RotorSpeedModel rotor_speed_model(const ModuleParams& p) {
  const double D = 2.0 * kPropellerRadius;
  // T = C_T ρ n² D⁴ at the thrust k_th of u = 1 gives that input's speed n_1 (rev/s); u = (ω/ω_1)².
  const double n_1 = std::sqrt(p.thrust_coefficient_n / (kPropellerThrustCoefficient * kAirDensity * std::pow(D, 4)));
  RotorSpeedModel m;
  m.unit_input_rot_velocity_radps = 2.0 * std::numbers::pi * n_1;
  m.max_rot_velocity_radps = m.unit_input_rot_velocity_radps * std::sqrt(p.u_max);
  m.motor_constant = p.thrust_coefficient_n / (m.unit_input_rot_velocity_radps * m.unit_input_rot_velocity_radps);
  m.moment_constant = p.torque_coefficient_nm / p.thrust_coefficient_n;
  return m;
}

}  // namespace dodeca::io
