// The warm start of the mixed-integer model: placing a configuration in the sites (a module at
// the root, rotated for the symmetry rows) and cutting its LP point into the cones.

#include <gtest/gtest.h>

#include "optimize/mip/cone_cuts.hpp"
#include "optimize/mip/rows.hpp"
#include "optimize/mip/warm_start.hpp"
#include "mip_parts.hpp"

namespace dodeca::optimize {
namespace {

using mip_test::four_dof;
using mip_test::model_of;
using mip_test::rhombus;

TEST(MipWarmStart, PlacesATranslatedStartWithAModuleAtTheRoot) {
  const mip::Model m = model_of(four_dof(rhombus(), 4));
  auto quad = mip_test::quadrotor_modules();
  const LatticePoint shift{3, -2, -1};
  auto moved = quad;
  for (auto& x : moved) x.lattice = geometry::operator+(x.lattice, shift);
  mip::StartPlacement p;
  ASSERT_EQ(mip::place_start(moved, m.d.sites, m.d.opts, false, p), "");
  EXPECT_EQ(p.rotation, 0);
  // The root module is the one at the origin before the shift; each site gets its module's option.
  EXPECT_EQ(quad[static_cast<std::size_t>(p.root_module)].lattice, (LatticePoint{0, 0, 0}));
  for (const auto& x : quad) {
    const int s = mip_test::site_index(m.d, x.lattice);
    ASSERT_GE(s, 0);
    EXPECT_EQ(p.option[static_cast<std::size_t>(s)], mip_test::option_index(m.d, x.rotor, x.spin));
  }
  // A rotor outside the options, and a start too large for the sites.
  auto tilted = quad;
  tilted[1].rotor = upward_rotors().back();
  ASSERT_NE(tilted[1].rotor, geometry::up_direction());
  EXPECT_EQ(mip::place_start(tilted, m.d.sites, m.d.opts, false, p),
            "start: rotor " + std::to_string(tilted[1].rotor) + " is not among the model's rotor options");
  auto five = quad;
  five.push_back({{5, 0, -5}, geometry::up_direction(), Spin::kCW});
  EXPECT_EQ(mip::place_start(five, m.d.sites, m.d.opts, false, p),
            "start: no module can be the root with all modules inside the 4 sites");
}

TEST(MipWarmStart, RotatesTheStartIntoTheSymmetryRows) {
  // G_1, two modules {0, y} for every neighbour offset y: the placement found satisfies the
  // symmetry-breaking rows. Where (y_i − y_j) and (y_i − y_k) differ in sign neither module can
  // be the root without a rotation, so some starts are rotated.
  MipOptions o;
  o.modules = 2;
  o.graph_radius = 1;
  const mip::Model m = model_of(o);
  ASSERT_TRUE(m.symmetry_rows);
  mip::LinearModel rows = mip_test::bare_columns(m);
  ASSERT_TRUE(mip::add_symmetry_rows(m.L, m.d, rows));
  const int r = geometry::up_direction();
  int rotated = 0;
  for (const LatticePoint& y : geometry::neighbour_offsets()) {
    const std::vector<ModuleSpec> start{{{0, 0, 0}, r, Spin::kCW}, {y, r, Spin::kCCW}};
    mip::StartPlacement p;
    ASSERT_EQ(mip::place_start(start, m.d.sites, m.d.opts, true, p), "");
    rotated += p.rotation > 0;
    std::vector<double> x(static_cast<std::size_t>(rows.num_columns()), 0.0);
    for (int s = 0; s < m.L.N; ++s) x[static_cast<std::size_t>(m.L.chi(s))] = p.option[static_cast<std::size_t>(s)] >= 0;
    EXPECT_EQ(rows.max_violation(x), 0.0);
  }
  EXPECT_GT(rotated, 0);
}

TEST(MipWarmStart, StartLpReachesTheExactValueOrSaysWhy) {
  MipOptions o = four_dof(rhombus(), 4);
  o.fixed_positions = true;
  const ModuleParams params;
  const mip::Model m = model_of(o, params);
  OsiClpSolverInterface solver;
  mip::load_model(m, solver);
  const auto quad = mip_test::quadrotor_modules();
  const mip::WarmStart ws = mip::warm_start(m, solver, quad, o, params, 30.0, "note; ");
  ASSERT_TRUE(ws.used) << ws.message;
  const Score exact = score(quad, params, Objective::kTorque, o.constraints);
  EXPECT_NEAR(ws.x[static_cast<std::size_t>(m.L.r)], exact.value, 1e-6 * exact.value);
  EXPECT_LE(mip::cone_violation(m.L, ws.x.data(), params.u_min, params.u_max), o.cone_violation);
  EXPECT_LE(m.lp.max_violation(ws.x), 1e-7);  // a point of the model's rows
  EXPECT_TRUE(ws.basis);
  EXPECT_EQ(ws.message.rfind("note; start placed with module ", 0), 0u) << ws.message;
  // Equal spins: no uniform hover, so no model point has these binaries.
  auto same = quad;
  for (auto& x : same) x.spin = Spin::kCW;
  const mip::WarmStart bad = mip::warm_start(m, solver, same, o, params, 30.0, "note; ");
  EXPECT_FALSE(bad.used);
  EXPECT_EQ(bad.message,
            "start: the model has no point with the start's binaries (infeasible; e.g. a wake row, or "
            "force-allocation entries beyond force_big_m)");
}

}  // namespace
}  // namespace dodeca::optimize
