// σ1 (eq. 28), σ2 (eq. 31), companions: Table I, dense route, invariances, worst loads.
#include <gtest/gtest.h>

#include <map>

#include "dodeca/config/builtins.hpp"
#include "dodeca/structure/dense_reference.hpp"
#include "dodeca/structure/indicators.hpp"
#include "../support/synthetic_vehicles.hpp"

namespace dodeca::structure {
namespace {

// Lanczos is converged to 1e-11 relative; the factorisation is accurate to ~1e-8 (cond(K) ~ 1e8).
constexpr double kSparseVsDense = 1e-7;

Configuration custom_config(const std::string& name, std::vector<LatticePoint> pts) {
  std::vector<ModuleSpec> m;
  for (std::size_t i = 0; i < pts.size(); ++i) m.push_back({pts[i], 0, i % 2 == 0 ? Spin::kCW : Spin::kCCW});
  return Configuration::create(name, m, ModuleParams{});
}

/// Configurations not in the built-in library: an L-shape over two layers, a vertical tower
/// and a 5-module zig-zag.
std::vector<Configuration> unseen_configs() {
  return {custom_config("L-two-layers", {{0, 0, 0}, {1, -1, 0}, {2, -2, 0}, {1, 0, 1}, {2, -1, 1}}),
          custom_config("tower", {{0, 0, 0}, {1, 1, 0}, {2, 1, 1}, {2, 2, 2}}),
          custom_config("zigzag", {{0, 0, 0}, {1, 0, -1}, {2, -1, -1}, {3, -1, -2}, {4, -2, -2}})};
}

TEST(TableI, RatiosToTheQuadrotorMatchThePaper) {
  // Table I of the paper (σ1, σ2 relative to the quadrotor). The paper prints 3 decimals and gives
  // no section data; with docs/module_model.md's tube (10 mm × 1 mm, E = 70 GPa, G = 13.5 GPa, J = 2I, metres)
  // the ratios agree to ≤ 0.003 (hexarotor σ1), so ±0.01 (the tolerance the docs promise) has margin.
  constexpr double kTableTolerance = 0.01;
  const std::map<std::string, std::pair<double, double>> paper{{"tetra-quad", {0.265, 0.764}},
                                                               {"array-4x4", {8.741, 1.361}},
                                                               {"tetra-hexadeca", {1.391, 1.071}},
                                                               {"hexarotor", {1.825, 1.097}},
                                                               {"tetra-deca", {0.544, 0.831}}};
  const StructureResult q = analyze_structure(builtin("quadrotor"));
  ASSERT_EQ(q.status, SolveStatus::kOptimal) << q.message;
  for (const auto& [name, ref] : paper) {
    const StructureResult r = analyze_structure(builtin(name));
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
    EXPECT_NEAR(r.sigma1 / q.sigma1, ref.first, kTableTolerance) << name;
    EXPECT_NEAR(r.sigma2 / q.sigma2, ref.second, kTableTolerance) << name;
  }
}

TEST(TableI, PaperClaimMoreLayersIsStiffer) {
  // Section IV.C: for an equal number of modules, more layers give lower indicators.
  const auto s = [](const char* n) { return analyze_structure(builtin(n)); };
  const auto quad = s("quadrotor"), tq = s("tetra-quad"), arr = s("array-4x4"), th = s("tetra-hexadeca");
  EXPECT_LT(tq.sigma1, quad.sigma1);
  EXPECT_LT(tq.sigma2, quad.sigma2);
  EXPECT_LT(th.sigma1, arr.sigma1);
  EXPECT_LT(th.sigma2, arr.sigma2);
}

class DenseRoute : public ::testing::TestWithParam<int> {};

TEST_P(DenseRoute, SparseIndicatorsAgreeWithDensePseudoInverse) {
  const auto configs = unseen_configs();
  const Configuration& c = configs[static_cast<std::size_t>(GetParam())];
  for (bool balanced : {false, true}) {
    StructureOptions o;
    o.balanced_forces_only = balanced;
    auto fa = make_frame_analysis(c, o);
    const StructureResult r = analyze(*fa, o);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
    const DenseIndicators d = dense_indicators(*fa, balanced);
    EXPECT_EQ(d.rank, 6 * r.joints - 6);
    EXPECT_NEAR(r.sigma1, d.sigma1, kSparseVsDense * d.sigma1) << c.name();
    EXPECT_NEAR(r.sigma2, d.sigma2, kSparseVsDense * d.sigma2) << c.name();
    EXPECT_NEAR(r.forces_to_rotations, d.forces_to_rotations, kSparseVsDense * d.forces_to_rotations);
    EXPECT_NEAR(r.moments_to_translations, d.moments_to_translations, kSparseVsDense * d.moments_to_translations);
    EXPECT_NEAR(r.moments_to_rotations, d.moments_to_rotations, kSparseVsDense * d.moments_to_rotations);
    // The worst member is the dense one, or ties with it.
    EXPECT_NEAR(d.axial_map.row(r.worst_member).norm(), d.sigma2, kSparseVsDense * d.sigma2);
  }
}

INSTANTIATE_TEST_SUITE_P(Unseen, DenseRoute, ::testing::Values(0, 1, 2));

TEST(Indicators, WorstLoadsAttainTheIndicators) {
  auto fa = make_frame_analysis(builtin("tetra-quad"));
  const StructureResult r = analyze(*fa);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.sigma1_forces.norm(), 1.0, 1e-12);
  EXPECT_NEAR(r.sigma2_forces.norm(), 1.0, 1e-12);
  // σ1 is attained: fᵀ M^tr K⁺ M^trᵀ f = σ1 for the eigenvector (Rayleigh quotient).
  const MatrixX v1 = fa->displacements(fa->forces_to_load(r.sigma1_forces));
  EXPECT_NEAR(r.sigma1_forces.dot(fa->translations(v1).col(0)), r.sigma1, 1e-9 * r.sigma1);
  EXPECT_NEAR(fa->translations(v1).norm(), r.sigma1, 1e-7 * r.sigma1);
  // σ2 is attained, in compression, by the worst member.
  const MatrixX ax = fa->axial_loads(fa->displacements(fa->forces_to_load(r.sigma2_forces)));
  EXPECT_NEAR(ax(r.worst_member, 0), -r.sigma2, 1e-9 * r.sigma2);
  EXPECT_LE(ax.cwiseAbs().maxCoeff(), r.sigma2 * (1 + 1e-9));
}

TEST(Indicators, InvariantUnderLatticeTranslationAndRotation) {
  for (const char* name : {"tetra-quad", "hexarotor"}) {
    const Configuration c = builtin(name);
    const StructureResult r0 = analyze_structure(c);
    const StructureResult rt = analyze_structure(c.translated({3, -1, 2}));
    const StructureResult rr = analyze_structure(c.rotated_120());
    for (const auto* r : {&rt, &rr}) {
      EXPECT_NEAR(r->sigma1, r0.sigma1, 1e-8 * r0.sigma1) << name;
      EXPECT_NEAR(r->sigma2, r0.sigma2, 1e-8 * r0.sigma2) << name;
      EXPECT_NEAR(r->moments_to_rotations, r0.moments_to_rotations, 1e-8 * r0.moments_to_rotations) << name;
    }
  }
}

TEST(Indicators, ScreenedSigma2EqualsExact) {
  const Configuration c = builtin("tetra-deca");
  StructureOptions exact, screened;
  screened.sigma2_exact_limit = 0;  // force the randomised screening route
  screened.sigma2_probes = 256;
  const StructureResult a = analyze_structure(c, exact), b = analyze_structure(c, screened);
  EXPECT_EQ(a.sigma2_method, "exact-all-members");
  EXPECT_EQ(b.sigma2_method, "screened-exact");
  EXPECT_TRUE(a.sigma2_certified);
  EXPECT_TRUE(b.sigma2_certified);
  EXPECT_NEAR(b.sigma2_upper_bound, b.sigma2, 1e-12 * b.sigma2);
  EXPECT_LT(b.sigma2_members_solved, a.sigma2_members_solved);
  EXPECT_NEAR(a.sigma2, b.sigma2, 1e-12 * a.sigma2);
}

/// Checks translation_norms2's values `norms` for members `ids` against K⁺ applied to each member's
/// axial load alone (FrameAnalysis::displacements, both projections, cholmod_solve) to 1e-9
/// relative; returns the largest reference value, the scale of round-off comparisons.
double expect_each_member_equals_one_by_one(const FrameAnalysis& fa, const SparseMatrix& At,
                                            const std::vector<int>& ids, const VectorX& norms) {
  double scale = 0.0;
  for (std::size_t q = 0; q < ids.size(); ++q) {
    const MatrixX v = fa.displacements(MatrixX(At.col(ids[q])));
    const double ref = fa.translations(v).squaredNorm();
    scale = std::max(scale, ref);
    EXPECT_NEAR(norms(static_cast<Eigen::Index>(q)), ref, 1e-9 * ref) << ids[q];
  }
  return scale;
}

TEST(Indicators, BlockedThreadedMemberSolvesMatchOneByOne) {
  // The σ2 route (translation_norms2: multi-RHS blocks, several threads, step 1 skipped because
  // member loads are balanced) on a simplicial factor against K⁺ applied one member at a time.
  auto fa = make_frame_analysis(builtin("tetra-hexadeca"));
  ASSERT_FALSE(fa->solver().supernodal());  // this frame exercises the cholmod_solve2 route
  const SparseMatrix At = fa->axial_rows().transpose();
  std::vector<int> ids;
  for (int i = 0; i < fa->num_members(); i += 7) ids.push_back(i);
  const VectorX one = fa->solver().translation_norms2(At, ids, 1, 1);
  const VectorX many = fa->solver().translation_norms2(At, ids, 5, 2);
  const double scale = expect_each_member_equals_one_by_one(*fa, At, ids, one);
  // Blocking and threads change the order of round-off only.
  EXPECT_LT((one - many).cwiseAbs().maxCoeff(), 1e-12 * scale);
  StructureOptions t1, t2;
  t1.threads = 1;
  t2.threads = 2;
  t2.solve_block = 7;
  const StructureResult a = analyze(*fa, t1), b = analyze(*fa, t2);
  EXPECT_NEAR(a.sigma2, b.sigma2, 1e-12 * a.sigma2);
  EXPECT_EQ(a.worst_member, b.worst_member);
}

TEST(Indicators, SupernodalMemberSolvesMatchCholmodSolve) {
  // A frame large enough for a supernodal factor: the sparse-right-hand-side solver of
  // translation_norms2 (forward solve over the reached supernodes only, row-major panels) against
  // K⁺ by cholmod_solve one member at a time, and across block sizes and threads.
  auto fa = make_frame_analysis(dodeca::testing::lattice_block(4, 4, 3));
  ASSERT_TRUE(fa->solver().supernodal());
  const SparseMatrix At = fa->axial_rows().transpose();
  std::vector<int> ids;
  for (int i = fa->num_members() - 1; i >= 0; i -= 5) ids.push_back(i);  // not in member order
  const VectorX one = fa->solver().translation_norms2(At, ids, 1, 1);
  const VectorX many = fa->solver().translation_norms2(At, ids, 64, 2);
  const double scale = expect_each_member_equals_one_by_one(*fa, At, ids, one);
  EXPECT_LT((one - many).cwiseAbs().maxCoeff(), 1e-10 * scale);
}

TEST(Indicators, BackendsAgree) {
  StructureOptions a, b;
  b.compliance.backend = SparseBackend::kEigenLdlt;
  const Configuration c = builtin("array-4x4");
  const StructureResult ra = analyze_structure(c, a), rb = analyze_structure(c, b);
  EXPECT_NEAR(ra.sigma1, rb.sigma1, kSparseVsDense * ra.sigma1);
  EXPECT_NEAR(ra.sigma2, rb.sigma2, kSparseVsDense * ra.sigma2);
}

TEST(Indicators, UnitDependenceIsReal) {
  // K⁺ mixes metres and radians: the same frame in inradius units gives other ratios (docs).
  StructureOptions inradius;
  inradius.frame.length_unit_m = 1.0;
  const double q_si = analyze_structure(builtin("quadrotor")).sigma1;
  const double t_si = analyze_structure(builtin("tetra-hexadeca")).sigma1;
  const double q_in = analyze_structure(builtin("quadrotor"), inradius).sigma1;
  const double t_in = analyze_structure(builtin("tetra-hexadeca"), inradius).sigma1;
  EXPECT_GT(std::abs(t_si / q_si - t_in / q_in), 0.05);
}

TEST(Indicators, InvalidOptionsNameTheField) {
  StructureOptions o;
  o.lanczos_ncv = 1;
  EXPECT_EQ(o.validate(), "structure.lanczos_ncv: must be >= 3, got 1");
  try {
    (void)analyze_structure(builtin("quadrotor"), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "structure.lanczos_ncv: must be >= 3, got 1");
  }
}

}  // namespace
}  // namespace dodeca::structure
