// Beam element, sections and sparse assembly: closed forms, symmetry, PSD, rigid modes.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "dodeca/status.hpp"
#include "dodeca/structure/beam_element.hpp"
#include "dodeca/structure/stiffness.hpp"

namespace dodeca::structure {
namespace {

// Closed forms are exact for the Euler–Bernoulli element (cubic shape functions reproduce the
// cantilever solution), so agreement is to round-off: 1e-9 relative.
constexpr double kExact = 1e-9;

BeamSection test_section() {
  BeamSection s;
  s.area_m2 = 3e-5;
  s.moment_y_m4 = 2e-10;  // I_y != I_z to tell the two bending planes apart
  s.moment_z_m4 = 5e-10;
  s.torsion_m4 = 6e-10;
  s.youngs_modulus_pa = 70e9;
  s.shear_modulus_pa = 13.5e9;
  s.density_kg_m3 = 1600.0;
  return s;
}

/// Cantilever: joint a clamped, load P (6) at joint b, returns the displacement of b (global).
Eigen::Matrix<double, 6, 1> cantilever_tip(const BeamSection& s, const Vector3& a, const Vector3& b,
                                           const Eigen::Matrix<double, 6, 1>& P) {
  const BeamMatrix K = global_beam_stiffness(s, a, b);
  const Matrix6 Kbb = K.block<6, 6>(6, 6);
  return Kbb.ldlt().solve(P);
}

class Cantilever : public ::testing::TestWithParam<Vector3> {};

TEST_P(Cantilever, MatchesClosedForms) {
  const BeamSection s = test_section();
  const Vector3 a(0.1, -0.2, 0.3);
  const Vector3 b = a + GetParam();
  const double L = GetParam().norm();
  const Matrix3 R = member_axes(a, b);
  const Vector3 x = R.row(0).transpose(), y = R.row(1).transpose(), z = R.row(2).transpose();
  const double E = s.youngs_modulus_pa;
  const double F = 7.0;
  using V6 = Eigen::Matrix<double, 6, 1>;
  auto load = [](const Vector3& f, const Vector3& m) { V6 P; P << f, m; return P; };
  // Axial: δ = FL/EA.
  V6 u = cantilever_tip(s, a, b, load(F * x, Vector3::Zero()));
  EXPECT_NEAR(u.head<3>().dot(x), F * L / (E * s.area_m2), kExact * F * L / (E * s.area_m2));
  EXPECT_NEAR((u.head<3>() - u.head<3>().dot(x) * x).norm(), 0.0, kExact * F * L / (E * s.area_m2));
  // Bending in the x–y plane (I_z): δ = FL³/3EI_z, θ_z = FL²/2EI_z.
  u = cantilever_tip(s, a, b, load(F * y, Vector3::Zero()));
  const double dz = F * L * L * L / (3 * E * s.moment_z_m4);
  EXPECT_NEAR(u.head<3>().dot(y), dz, kExact * dz);
  EXPECT_NEAR(u.tail<3>().dot(z), F * L * L / (2 * E * s.moment_z_m4), kExact * dz / L);
  // Bending in the x–z plane (I_y): δ = FL³/3EI_y, θ_y = −FL²/2EI_y.
  u = cantilever_tip(s, a, b, load(F * z, Vector3::Zero()));
  const double dy = F * L * L * L / (3 * E * s.moment_y_m4);
  EXPECT_NEAR(u.head<3>().dot(z), dy, kExact * dy);
  EXPECT_NEAR(u.tail<3>().dot(y), -F * L * L / (2 * E * s.moment_y_m4), kExact * dy / L);
  // Torsion: φ = TL/GJ.
  u = cantilever_tip(s, a, b, load(Vector3::Zero(), F * x));
  const double phi = F * L / (s.shear_modulus_pa * s.torsion_m4);
  EXPECT_NEAR(u.tail<3>().dot(x), phi, kExact * phi);
  EXPECT_NEAR(u.head<3>().norm(), 0.0, kExact * phi * L);
  // End moment about z: θ = ML/EI_z, δ = ML²/2EI_z.
  u = cantilever_tip(s, a, b, load(Vector3::Zero(), F * z));
  EXPECT_NEAR(u.tail<3>().dot(z), F * L / (E * s.moment_z_m4), kExact * F * L / (E * s.moment_z_m4));
  EXPECT_NEAR(u.head<3>().dot(y), F * L * L / (2 * E * s.moment_z_m4), kExact * F * L * L / (E * s.moment_z_m4));
}

INSTANTIATE_TEST_SUITE_P(Directions, Cantilever,
                         ::testing::Values(Vector3(0.17, 0.0, 0.0), Vector3(0.0, 0.0, 0.2),  // vertical: other reference
                                           Vector3(0.0, 0.0, -0.2), Vector3(0.05, -0.11, 0.13),
                                           Vector3(-0.3, 0.2, 0.001)));

TEST(BeamElement, SymmetricPsdWithSixRigidModes) {
  const BeamSection s = test_section();
  const BeamMatrix K = global_beam_stiffness(s, Vector3(0, 0, 0), Vector3(0.1, 0.05, -0.12));
  EXPECT_LE((K - K.transpose()).norm(), 1e-14 * K.norm());
  Eigen::SelfAdjointEigenSolver<BeamMatrix> es(K);
  const double lmax = es.eigenvalues().maxCoeff();
  int zero = 0;
  for (int i = 0; i < 12; ++i) {
    EXPECT_GT(es.eigenvalues()(i), -1e-12 * lmax);
    if (es.eigenvalues()(i) < 1e-12 * lmax) ++zero;
  }
  EXPECT_EQ(zero, 6);
}

TEST(BeamElement, LoadMatrixRowZeroIsAxialForce) {
  const BeamSection s = test_section();
  const Vector3 a(0.0, 0.1, 0.0), b(0.2, 0.1, 0.1);
  const MemberLoadMatrix Kl = member_load_matrix(s, a, b);
  const Vector3 x = (b - a).normalized();
  Eigen::Matrix<double, 12, 1> u = Eigen::Matrix<double, 12, 1>::Zero();
  u.segment<3>(6) = 1e-4 * x;  // elongation 1e-4 m
  EXPECT_NEAR((Kl * u)(0), s.youngs_modulus_pa * s.area_m2 * 1e-4 / (b - a).norm(), 1e-6);
  // A rigid rotation of the member produces no load.
  const Vector3 w(0.3, -0.2, 0.5);
  u.segment<3>(0) = w.cross(a);
  u.segment<3>(3) = w;
  u.segment<3>(6) = w.cross(b);
  u.segment<3>(9) = w;
  EXPECT_LE((Kl * u).norm(), 1e-9 * Kl.norm() * u.norm());
}

TEST(BeamElement, ConsistentMassHasMemberMassAndRotaryInertia) {
  const BeamSection s = test_section();
  const Vector3 a(0, 0, 0), b(0.1, 0.2, -0.1);
  const double L = (b - a).norm();
  const BeamMatrix M = global_beam_mass(s, a, b);
  Eigen::Matrix<double, 12, 1> u = Eigen::Matrix<double, 12, 1>::Zero();
  u(1) = u(7) = 1.0;  // rigid translation along y
  EXPECT_NEAR(u.dot(M * u), s.density_kg_m3 * s.area_m2 * L, 1e-12);
  Eigen::SelfAdjointEigenSolver<BeamMatrix> es(M);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

TEST(TubeSection, ClosedForms) {
  TubeParams t;  // docs/module_model.md: 10 mm OD, 1 mm wall
  const BeamSection s = tube_section(t);
  constexpr double pi = std::numbers::pi;
  EXPECT_NEAR(s.area_m2, pi / 4 * (1e-4 - 0.64e-4), 1e-15);
  EXPECT_NEAR(s.moment_y_m4, pi / 64 * (1e-8 - 0.4096e-8), 1e-20);
  EXPECT_DOUBLE_EQ(s.torsion_m4, 2 * s.moment_z_m4);
  EXPECT_EQ(s.validate(), "");
}

TEST(TubeSection, DegenerateSectionsNameTheField) {
  TubeParams t;
  t.wall_m = 0.006;
  try {
    (void)tube_section(t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "module.tube.wall_m: must be at most half the outer diameter (0.005000 m), got 0.006");
  }
  t = TubeParams{};
  t.shear_modulus_pa = 0.0;
  try {
    (void)tube_section(t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "module.tube.shear_modulus_pa: must be finite and > 0, got 0");
  }
  BeamSection s = test_section();
  s.area_m2 = -1.0;
  EXPECT_EQ(s.validate(), "section.area_m2: must be finite and > 0, got -1");
}

TEST(MemberAxes, CoincidentEndsAreRejected) {
  try {
    (void)member_axes(Vector3(1, 2, 3), Vector3(1, 2, 3));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "member: end joints must be distinct finite points, got |b - a| = 0");
  }
}

/// A small hand-made space frame: a triangular prism (6 joints, 9 members) in metres.
Frame prism_frame() {
  Frame f;
  f.joints = {{0, 0, 0}, {0.2, 0, 0}, {0.1, 0.17, 0}, {0, 0, 0.15}, {0.2, 0, 0.15}, {0.1, 0.17, 0.15}};
  f.members = {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {0, 3}, {1, 4}, {2, 5}};
  f.member_module.assign(9, -1);
  return f;
}

TEST(Assembly, StiffnessIsSymmetricPsdWithExactlySixRigidModes) {
  const Frame f = prism_frame();
  const SparseMatrix K = assemble_stiffness(f, test_section());
  const MatrixX Kd = MatrixX(K);
  EXPECT_LE((Kd - Kd.transpose()).norm(), 1e-13 * Kd.norm());
  Eigen::SelfAdjointEigenSolver<MatrixX> es(Kd);
  const double lmax = es.eigenvalues().maxCoeff();
  int zero = 0;
  for (int i = 0; i < es.eigenvalues().size(); ++i) {
    EXPECT_GT(es.eigenvalues()(i), -1e-12 * lmax);
    if (es.eigenvalues()(i) < 1e-12 * lmax) ++zero;
  }
  EXPECT_EQ(zero, 6);  // rank 6 n_jt − 6
  const MatrixX B = rigid_body_modes(f);
  EXPECT_LE((Kd * B).norm(), 1e-12 * lmax);
  EXPECT_LE((B.transpose() * B - Matrix6::Identity()).norm(), 1e-12);
}

TEST(Assembly, MemberStiffnessAxialRowsMatchFullMatrix) {
  const Frame f = prism_frame();
  const SparseMatrix Kmb = assemble_member_stiffness(f, test_section());
  const SparseMatrix A = assemble_axial_rows(f, test_section());
  ASSERT_EQ(Kmb.rows(), 6 * 9);
  ASSERT_EQ(A.rows(), 9);
  const MatrixX Kd = MatrixX(Kmb);
  const MatrixX Ad = MatrixX(A);
  for (int i = 0; i < 9; ++i) EXPECT_LE((Kd.row(6 * i) - Ad.row(i)).norm(), 1e-9 * Ad.row(i).norm());
  EXPECT_EQ(A.nonZeros(), 9 * 6);
  // F = K^mb v vanishes on rigid motions (eq. 25).
  EXPECT_LE((Kd * rigid_body_modes(f)).norm(), 1e-9 * Kd.norm());
}

TEST(Assembly, MassMatrixTotalMass) {
  const Frame f = prism_frame();
  const BeamSection s = test_section();
  VectorX point = VectorX::Constant(6, 0.25);
  const MatrixX M = MatrixX(assemble_mass(f, s, point));
  VectorX ux = VectorX::Zero(36);
  for (int j = 0; j < 6; ++j) ux(6 * j) = 1.0;
  double total = 6 * 0.25;
  for (int i = 0; i < f.num_members(); ++i) total += s.density_kg_m3 * s.area_m2 * f.member_length(i);
  EXPECT_NEAR(ux.dot(M * ux), total, 1e-12);
}

}  // namespace
}  // namespace dodeca::structure
