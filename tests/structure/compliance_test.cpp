// K⁺P by the pinned sparse factorisation against the dense Moore–Penrose pseudo-inverse.
#include <gtest/gtest.h>

#include <random>

#include "dodeca/config/builtins.hpp"
#include "dodeca/structure/dense_reference.hpp"
#include "dodeca/structure/indicators.hpp"

namespace dodeca::structure {
namespace {

// Dense eigendecomposition vs sparse Cholesky: both backward stable; K's condition number for
// these frames is ~1e8 (bending vs axial stiffness), so relative agreement ~1e-8 is expected.
constexpr double kSparseVsDense = 1e-7;

BeamSection tube() { return tube_section(TubeParams{}); }

Frame prism_frame() {
  Frame f;
  f.joints = {{0, 0, 0}, {0.2, 0, 0}, {0.1, 0.17, 0}, {0, 0, 0.15}, {0.2, 0, 0.15}, {0.1, 0.17, 0.15}};
  f.members = {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {0, 3}, {1, 4}, {2, 5}};
  f.member_module.assign(9, -1);
  return f;
}

class SparseVsDense : public ::testing::TestWithParam<std::tuple<std::string, SparseBackend>> {};

TEST_P(SparseVsDense, PseudoInverseProductsAgree) {
  const auto& [name, backend] = GetParam();
  ComplianceOptions co;
  co.backend = backend;
  std::unique_ptr<FrameAnalysis> fa;
  if (name == "prism") {
    fa = std::make_unique<FrameAnalysis>(prism_frame(), tube(), co);
  } else {
    StructureOptions so;
    so.compliance = co;
    fa = make_frame_analysis(builtin(name), so);
  }
  ASSERT_TRUE(fa->ok()) << fa->message();
  int rank = 0;
  const MatrixX Kp = dense_pseudo_inverse(MatrixX(fa->stiffness()), &rank);
  EXPECT_EQ(rank, 6 * fa->num_joints() - 6);
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  MatrixX P(6 * fa->num_joints(), 3);
  for (Eigen::Index i = 0; i < P.size(); ++i) P.data()[i] = g(rng);  // unbalanced loads
  const MatrixX Pbal = fa->solver().project(P);                       // balanced (eq. 22)
  for (const MatrixX* L : std::initializer_list<const MatrixX*>{&P, &Pbal}) {
    const MatrixX vs = fa->displacements(*L);
    const MatrixX vd = Kp * *L;
    EXPECT_LE((vs - vd).norm(), kSparseVsDense * vd.norm());
  }
  // Balanced loads: K v = P exactly, and v satisfies eq. (21) (no rigid motion).
  const MatrixX v = fa->displacements(Pbal);
  EXPECT_LE((fa->stiffness() * v - Pbal).norm(), kSparseVsDense * Pbal.norm());
  EXPECT_LE((fa->rigid_modes().transpose() * v).norm(), 1e-12 * v.norm());
}

INSTANTIATE_TEST_SUITE_P(Frames, SparseVsDense,
                         ::testing::Combine(::testing::Values("prism", "quadrotor", "tetra-quad"),
                                            ::testing::Values(SparseBackend::kCholmod, SparseBackend::kEigenLdlt)));

TEST(Compliance, PinnedJointDoesNotMatter) {
  const Frame f = prism_frame();
  ComplianceOptions a, b;
  a.pin_joint = 0;
  b.pin_joint = 5;
  FrameAnalysis fa(f, tube(), a), fb(f, tube(), b);
  MatrixX P = MatrixX::Zero(36, 1);
  P(6 * 1 + 2) = 3.0;   // +z at joint 1
  P(6 * 4 + 0) = -1.0;  // unbalanced on purpose
  const MatrixX va = fa.displacements(P), vb = fb.displacements(P);
  EXPECT_LE((va - vb).norm(), kSparseVsDense * va.norm());
  EXPECT_EQ(fa.solver().pinned_joint(), 0);
  EXPECT_EQ(fb.solver().pinned_joint(), 5);
}

TEST(Compliance, MechanismIsReportedWithStatus) {
  // A straight chain: the middle joint's spin about the chain axis is held only by torsion; with
  // a vanishing G it is a mechanism (numerically: reciprocal condition ~1e-25).
  Frame f;
  f.joints = {{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}};
  f.members = {{0, 1}, {1, 2}};
  BeamSection s = tube();
  s.shear_modulus_pa = 1e-15;
  for (auto backend : {SparseBackend::kCholmod, SparseBackend::kEigenLdlt}) {
    ComplianceOptions co;
    co.backend = backend;
    co.pin_joint = 0;
    FrameAnalysis fa(f, s, co);
    EXPECT_FALSE(fa.ok());
    EXPECT_EQ(fa.solver().status(), SolveStatus::kInfeasible);
    EXPECT_NE(fa.message().find("structure: the frame is a mechanism: the stiffness matrix with the 6 rigid-body "
                                "DOFs of joint 0 pinned is not positive definite"),
              std::string::npos)
        << fa.message();
    const StructureResult r = analyze(fa);
    EXPECT_EQ(r.status, SolveStatus::kInfeasible);
    EXPECT_EQ(r.message, fa.message());
  }
}

TEST(Compliance, BadSizesAreRejected) {
  const Frame f = prism_frame();
  FrameAnalysis fa(f, tube());
  try {
    (void)fa.displacements(MatrixX::Zero(35, 1));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "load: expected 36 rows, got 35");
  }
  ComplianceOptions co;
  co.pin_joint = 6;
  try {
    FrameAnalysis bad(f, tube(), co);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "compliance.pin_joint: 6 out of range [0, 5]");
  }
}

}  // namespace
}  // namespace dodeca::structure
