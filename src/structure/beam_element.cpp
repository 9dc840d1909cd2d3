#include "dodeca/structure/beam_element.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "dodeca/status.hpp"

namespace dodeca::structure {

namespace {

std::string positive_field(const char* name, double v) {
  if (std::isfinite(v) && v > 0.0) return {};
  std::ostringstream os;
  os << "section." << name << ": must be finite and > 0, got " << v;
  return os.str();
}

}  // namespace

std::string BeamSection::validate() const {
  for (const auto& [name, v] :
       {std::pair{"area_m2", area_m2}, std::pair{"moment_y_m4", moment_y_m4},
        std::pair{"moment_z_m4", moment_z_m4}, std::pair{"torsion_m4", torsion_m4},
        std::pair{"youngs_modulus_pa", youngs_modulus_pa}, std::pair{"shear_modulus_pa", shear_modulus_pa}}) {
    if (auto why = positive_field(name, v); !why.empty()) return why;
  }
  if (!std::isfinite(density_kg_m3) || density_kg_m3 < 0.0) {
    std::ostringstream os;
    os << "section.density_kg_m3: must be finite and >= 0, got " << density_kg_m3;
    return os.str();
  }
  return {};
}

BeamSection tube_section(const TubeParams& tube, double density_kg_m3) {
  auto fail = [](const std::string& field, const std::string& what, double got) {
    std::ostringstream os;
    os << "module.tube." << field << ": " << what << ", got " << got;
    throw InputError(os.str());
  };
  const double D = tube.outer_diameter_m;
  const double w = tube.wall_m;
  if (!std::isfinite(D) || D <= 0.0) fail("outer_diameter_m", "must be finite and > 0", D);
  if (!std::isfinite(w) || w <= 0.0) fail("wall_m", "must be finite and > 0", w);
  if (2.0 * w > D) fail("wall_m", "must be at most half the outer diameter (" + std::to_string(D / 2.0) + " m)", w);
  if (!std::isfinite(tube.youngs_modulus_pa) || tube.youngs_modulus_pa <= 0.0)
    fail("youngs_modulus_pa", "must be finite and > 0", tube.youngs_modulus_pa);
  if (!std::isfinite(tube.shear_modulus_pa) || tube.shear_modulus_pa <= 0.0)
    fail("shear_modulus_pa", "must be finite and > 0", tube.shear_modulus_pa);
  const double d = D - 2.0 * w;
  constexpr double pi = std::numbers::pi;
  BeamSection s;
  s.area_m2 = pi * (D * D - d * d) / 4.0;
  s.moment_y_m4 = pi * (D * D * D * D - d * d * d * d) / 64.0;
  s.moment_z_m4 = s.moment_y_m4;
  s.torsion_m4 = 2.0 * s.moment_y_m4;  // J = 2I, exact for a circular (thick) tube
  s.youngs_modulus_pa = tube.youngs_modulus_pa;
  s.shear_modulus_pa = tube.shear_modulus_pa;
  s.density_kg_m3 = density_kg_m3;
  return s;
}

Matrix3 member_axes(const Vector3& a, const Vector3& b) {
  const Vector3 d = b - a;
  const double L = d.norm();
  if (!std::isfinite(L) || L <= 0.0) {
    std::ostringstream os;
    os << "member: end joints must be distinct finite points, got |b - a| = " << L;
    throw InputError(os.str());
  }
  const Vector3 x = d / L;
  const Vector3 ref = std::abs(x.z()) > kVerticalCosine ? Vector3::UnitX() : Vector3::UnitZ();
  const Vector3 y = ref.cross(x).normalized();
  const Vector3 z = x.cross(y);
  Matrix3 R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  return R;
}

BeamMatrix local_beam_stiffness(const BeamSection& s, double L) {
  BeamMatrix k = BeamMatrix::Zero();
  const double E = s.youngs_modulus_pa;
  const double EA = E * s.area_m2 / L;
  const double GJ = s.shear_modulus_pa * s.torsion_m4 / L;
  const double L2 = L * L;
  const double L3 = L2 * L;
  // Axial.
  k(0, 0) = EA; k(0, 6) = -EA; k(6, 6) = EA;
  // Torsion.
  k(3, 3) = GJ; k(3, 9) = -GJ; k(9, 9) = GJ;
  // Bending in the local x–y plane (about z, I_z): DOFs u_y(1), r_z(5), u_y(7), r_z(11).
  const double Iz = E * s.moment_z_m4;
  k(1, 1) = 12 * Iz / L3; k(1, 5) = 6 * Iz / L2; k(1, 7) = -12 * Iz / L3; k(1, 11) = 6 * Iz / L2;
  k(5, 5) = 4 * Iz / L; k(5, 7) = -6 * Iz / L2; k(5, 11) = 2 * Iz / L;
  k(7, 7) = 12 * Iz / L3; k(7, 11) = -6 * Iz / L2;
  k(11, 11) = 4 * Iz / L;
  // Bending in the local x–z plane (about y, I_y): DOFs u_z(2), r_y(4), u_z(8), r_y(10).
  const double Iy = E * s.moment_y_m4;
  k(2, 2) = 12 * Iy / L3; k(2, 4) = -6 * Iy / L2; k(2, 8) = -12 * Iy / L3; k(2, 10) = -6 * Iy / L2;
  k(4, 4) = 4 * Iy / L; k(4, 8) = 6 * Iy / L2; k(4, 10) = 2 * Iy / L;
  k(8, 8) = 12 * Iy / L3; k(8, 10) = 6 * Iy / L2;
  k(10, 10) = 4 * Iy / L;
  // Symmetrise from the upper triangle.
  return k.selfadjointView<Eigen::Upper>();
}

BeamMatrix beam_transformation(const Matrix3& R_LG) {
  BeamMatrix T = BeamMatrix::Zero();
  for (int b = 0; b < 4; ++b) T.block<3, 3>(3 * b, 3 * b) = R_LG;
  return T;
}

BeamMatrix global_beam_stiffness(const BeamSection& s, const Vector3& a, const Vector3& b) {
  const BeamMatrix T = beam_transformation(member_axes(a, b));
  const BeamMatrix k = local_beam_stiffness(s, (b - a).norm());
  const BeamMatrix K = T.transpose() * k * T;
  return 0.5 * (K + K.transpose());
}

MemberLoadMatrix member_load_matrix(const BeamSection& s, const Vector3& a, const Vector3& b) {
  const BeamMatrix T = beam_transformation(member_axes(a, b));
  const BeamMatrix k = local_beam_stiffness(s, (b - a).norm());
  return (k * T).bottomRows<6>();
}

BeamMatrix local_beam_mass(const BeamSection& s, double L) {
  BeamMatrix m = BeamMatrix::Zero();
  const double c = s.density_kg_m3 * s.area_m2 * L / 420.0;
  const double L2 = L * L;
  m(0, 0) = 140 * c; m(0, 6) = 70 * c; m(6, 6) = 140 * c;
  const double Ip = s.density_kg_m3 * (s.moment_y_m4 + s.moment_z_m4) * L;  // polar rotary inertia
  m(3, 3) = Ip / 3.0; m(3, 9) = Ip / 6.0; m(9, 9) = Ip / 3.0;
  // x–y plane: u_y(1), r_z(5), u_y(7), r_z(11).
  m(1, 1) = 156 * c; m(1, 5) = 22 * L * c; m(1, 7) = 54 * c; m(1, 11) = -13 * L * c;
  m(5, 5) = 4 * L2 * c; m(5, 7) = 13 * L * c; m(5, 11) = -3 * L2 * c;
  m(7, 7) = 156 * c; m(7, 11) = -22 * L * c;
  m(11, 11) = 4 * L2 * c;
  // x–z plane: u_z(2), r_y(4), u_z(8), r_y(10).
  m(2, 2) = 156 * c; m(2, 4) = -22 * L * c; m(2, 8) = 54 * c; m(2, 10) = 13 * L * c;
  m(4, 4) = 4 * L2 * c; m(4, 8) = -13 * L * c; m(4, 10) = -3 * L2 * c;
  m(8, 8) = 156 * c; m(8, 10) = 22 * L * c;
  m(10, 10) = 4 * L2 * c;
  return m.selfadjointView<Eigen::Upper>();
}

BeamMatrix global_beam_mass(const BeamSection& s, const Vector3& a, const Vector3& b) {
  const BeamMatrix T = beam_transformation(member_axes(a, b));
  const BeamMatrix M = T.transpose() * local_beam_mass(s, (b - a).norm()) * T;
  return 0.5 * (M + M.transpose());
}

}  // namespace dodeca::structure
