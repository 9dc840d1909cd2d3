// The structural rows of eqs. (40)-(44): at a fixed placement the LP's displacement ŵ is the
// exact min-norm K⁺c/λ (the rows pin it to range(K)), with either linearisation of the products
// χ_x k_x w, and its norm is the structure library's hover deflection.

#include <gtest/gtest.h>

#include "optimize/mip/structural.hpp"
#include "mip_parts.hpp"

namespace dodeca::optimize {
namespace {

using mip_test::feasible_with;
using mip_test::four_dof;
using mip_test::model_of;
using mip_test::rhombus;

/// λ far above any deflection of these cases (the cone ‖ŵ‖ ≤ 1 is then slack).
constexpr double kSlackLambda = 1.0;
// Sparse Cholesky solves of the same frame (J_V against the library's frame): agreement ~1e-12.
constexpr double kSameSolve = 1e-8;

/// The LP's ŵ (scaled by λ: metres) with the binaries of `modules` fixed, and K⁺c of exact_w.
void expect_exact_displacement(const MipOptions& o, const std::vector<ModuleSpec>& modules) {
  const mip::Model m = model_of(o);
  ASSERT_TRUE(m.L.st);
  const mip::Structural& st = *m.L.st;
  std::vector<double> x;
  ASSERT_TRUE(feasible_with(m, m.lp, modules, &x));
  const VectorX w = Eigen::Map<const VectorX>(x.data() + st.wv0, mip::kJointDofs * st.nj) * st.lambda;
  const VectorX exact = mip::exact_w(m.L, x.data()) * st.lambda;
  ASSERT_EQ(exact.size(), w.size());
  const double lib = uniform_hover_deflection(modules, ModuleParams{});
  std::printf("LP |w| %.9e m, exact %.9e m, library %.9e m\n", w.norm(), exact.norm(), lib);
  EXPECT_GT(lib, 0.0);
  EXPECT_LE((w - exact).norm(), kSameSolve * lib);
  EXPECT_NEAR(exact.norm(), lib, kSameSolve * lib);
  EXPECT_NEAR(mip::structural_violation(m.L, x.data()), lib / st.lambda - 1.0, kSameSolve);
}

TEST(MipStructural, FixedPlacementLpDisplacementIsKPlusC) {
  // Every site occupied: K is constant, no per-site columns.
  MipOptions o = four_dof(rhombus(), 4);
  o.fixed_positions = true;
  o.max_hover_deflection = kSlackLambda;
  const mip::Model m = model_of(o);
  ASSERT_TRUE(m.L.st);
  EXPECT_TRUE(m.L.st->fixed_placement);
  EXPECT_EQ(m.lp.num_columns(), m.integer_end + mip::kJointDofs * m.L.st->nj);
  expect_exact_displacement(o, mip_test::quadrotor_modules());
}

TEST(MipStructural, FreeSitesBothLinearisationsGiveKPlusC) {
  // The rhombus plus an empty in-layer site: the extra site's joints carry ŵ = 0 and the
  // products χ_x (k_x ŵ) are linearised by copies (default) or by big-M products.
  std::vector<LatticePoint> sites = rhombus();
  sites.push_back({-1, 1, 0});
  for (bool copies : {true, false}) {
    MipOptions o = four_dof(sites, 4);
    o.max_hover_deflection = kSlackLambda;
    o.deflection_copies = copies;
    const mip::Model m = model_of(o);
    ASSERT_TRUE(m.L.st);
    EXPECT_FALSE(m.L.st->fixed_placement);
    // Per-site columns: 120 for each site that may be empty (all but the root).
    EXPECT_EQ(m.lp.num_columns(), m.integer_end + mip::kJointDofs * m.L.st->nj + (m.L.N - 1) * mip::kModuleDofs) << copies;
    expect_exact_displacement(o, mip_test::quadrotor_modules());
  }
}

TEST(MipStructural, PlacementDeflectionMatchesTheLibrary) {
  // placement_deflection (the model's J_V and k_D) against uniform_hover_deflection (the
  // structure library's own frame), as norms.
  std::vector<LatticePoint> sites = rhombus();
  sites.push_back({-1, 1, 0});
  const ModuleParams params;
  const ExtendedJointList ext = extended_joint_list(sites, params);
  const auto quad = mip_test::quadrotor_modules();
  std::vector<std::optional<ModuleSpec>> placement(sites.size());
  for (const auto& q : quad)
    placement[static_cast<std::size_t>(std::find(sites.begin(), sites.end(), q.lattice) - sites.begin())] = q;
  const double lib = uniform_hover_deflection(quad, params);
  EXPECT_NEAR(mip::placement_deflection(ext, placement, params), lib, kSameSolve * lib);
  // A single module is a rigid body: a load in equilibrium deflects it, but two modules that
  // share no joint form a mechanism (NaN).
  std::vector<std::optional<ModuleSpec>> apart(sites.size());
  apart[0] = ModuleSpec{sites[0], geometry::up_direction(), Spin::kCW};
  for (std::size_t s = 1; s < sites.size(); ++s)
    if (!geometry::are_neighbours(sites[0], sites[s])) {
      apart[s] = ModuleSpec{sites[s], geometry::up_direction(), Spin::kCCW};
      break;
    }
  int placed = 0;
  for (const auto& a : apart) placed += a.has_value();
  ASSERT_EQ(placed, 2);
  EXPECT_TRUE(std::isnan(mip::placement_deflection(ext, apart, params)));
}

}  // namespace
}  // namespace dodeca::optimize
