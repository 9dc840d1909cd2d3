// The row groups of the mixed-integer model (eqs. 32-38, hover, Fact V.2, the cones' initial
// outer approximation, symmetry breaking): row counts against their formulas, and known
// placements that satisfy or violate them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "optimize/mip/rows.hpp"
#include "mip_parts.hpp"

namespace dodeca::optimize {
namespace {

using mip_test::bare_columns;
using mip_test::feasible_with;
using mip_test::four_dof;
using mip_test::hexagon;
using mip_test::model_of;
using mip_test::placement_point;
using mip_test::rhombus;
using mip_test::vertical;

/// Rows added by `add` to a model without rows.
template <class F>
int rows_of(const mip::Model& m, F add) {
  mip::LinearModel lp = bare_columns(m);
  add(lp);
  return lp.num_rows();
}

TEST(MipRows, PlacementRowsAcceptOneOptionPerPlacedSite) {
  const mip::Model m = model_of(four_dof(hexagon(), 4));
  mip::LinearModel lp = bare_columns(m);
  mip::add_placement_rows(m.L, lp);
  EXPECT_EQ(lp.num_rows(), m.L.N + 1);
  const auto h = hexagon();
  const auto quad = vertical({h[0], h[1], h[2], h[3]}, {Spin::kCW, Spin::kCCW, Spin::kCW, Spin::kCCW});
  std::vector<double> x = placement_point(m, quad);
  EXPECT_EQ(lp.max_violation(x), 0.0);
  // Two options at one site (χ = 1), or a fifth module: violated by one unit.
  std::vector<double> two = x;
  two[static_cast<std::size_t>(m.L.b(m.d.root, 1 - mip_test::option_index(m.d, quad[0].rotor, quad[0].spin)))] = 1.0;
  EXPECT_DOUBLE_EQ(lp.max_violation(two), 1.0);
  std::vector<double> five = placement_point(m, vertical({h[0], h[1], h[2], h[3], h[4]}, std::vector<Spin>(5, Spin::kCW)));
  EXPECT_DOUBLE_EQ(lp.max_violation(five), 1.0);
}

TEST(MipRows, FlowRowsAdmitExactlyTheConnectedPlacements) {
  // The root's layer of G_2, 3 modules: {0, d, 2d} is connected; {0, e, 2d} with e another
  // neighbour of the root is not (d is the only site next to both 0 and 2d), and the flow rows of
  // eqs. (35)-(37) then have no solution (empty sites can neither forward nor absorb flow).
  std::vector<LatticePoint> layer;
  for (const auto& p : graph_sites(2))
    if (geometry::layer_of(p) == 0) layer.push_back(p);
  MipOptions o = four_dof(layer, 3);
  o.constraints.wake = false;
  const mip::Model m = model_of(o);
  mip::LinearModel lp = bare_columns(m);
  mip::add_flow_rows(m.L, m.d.root, lp);
  EXPECT_EQ(lp.num_rows(), 2 * m.L.N);
  for (const auto& [a, b] : m.L.arcs)  // arcs: both directions of each edge
    EXPECT_NE(std::find(m.L.arcs.begin(), m.L.arcs.end(), std::array<int, 2>{b, a}), m.L.arcs.end());
  const auto ring = hexagon();
  const LatticePoint d = ring[1], e = ring[2], dd{2 * d[0], 2 * d[1], 2 * d[2]};
  ASSERT_TRUE(std::find(layer.begin(), layer.end(), dd) != layer.end());
  const std::vector<Spin> spins(3, Spin::kCW);
  EXPECT_TRUE(feasible_with(m, lp, vertical({{0, 0, 0}, d, dd}, spins)));
  EXPECT_FALSE(feasible_with(m, lp, vertical({{0, 0, 0}, e, dd}, spins)));
  EXPECT_TRUE(feasible_with(m, lp, vertical({{0, 0, 0}, d, e}, spins)));
}

TEST(MipRows, WakeRowsMatchThePairsInEachOthersWake) {
  // G_1 with the upward rotors: one row per ordered pair (x, y) with x in the wake of some
  // option of y (counted independently with in_wake), and a placement of such a pair violates it.
  MipOptions o;
  o.modules = 2;
  o.graph_radius = 1;
  const mip::Model m = model_of(o);
  int pairs = 0;
  std::pair<int, int> example{-1, -1};
  int example_rotor = -1;
  for (int x = 0; x < m.L.N; ++x)
    for (int y = 0; y < m.L.N; ++y) {
      if (x == y) continue;
      bool any = false;
      for (int r : m.d.rotors)
        if (in_wake(m.d.x_m[static_cast<std::size_t>(x)], m.d.x_m[static_cast<std::size_t>(y)],
                    geometry::rotor_directions()[static_cast<std::size_t>(r)].eta, o.constraints.wake_disc_radius_m)) {
          any = true;
          example = {x, y};
          example_rotor = r;
        }
      pairs += any;
    }
  ASSERT_GT(pairs, 0);
  mip::LinearModel lp = bare_columns(m);
  mip::add_wake_rows(m.L, m.d, o.constraints.wake_disc_radius_m, lp);
  EXPECT_EQ(lp.num_rows(), pairs);
  const auto [x, y] = example;
  const std::vector<ModuleSpec> bad{{m.d.sites[static_cast<std::size_t>(x)], m.d.rotors[0], Spin::kCW},
                                    {m.d.sites[static_cast<std::size_t>(y)], example_rotor, Spin::kCW}};
  EXPECT_DOUBLE_EQ(lp.max_violation(placement_point(m, bad)), 1.0);
}

TEST(MipRows, LayerRowsCountTheLayersUsed) {
  // G_1 has three layers (−1, 0, 1); with max_layers = 2 a placement in layers 0 and 1 passes,
  // one in −1, 0 and 1 does not.
  MipOptions o;
  o.modules = 3;
  o.graph_radius = 1;
  o.constraints.wake = false;
  const mip::Model m = model_of(o);
  mip::LinearModel lp = bare_columns(m);
  const auto cols = mip::add_layer_rows(m.L, m.d, 2, lp);
  ASSERT_EQ(cols.size(), 3u);
  EXPECT_EQ(lp.num_columns(), m.L.total + 3);
  EXPECT_EQ(lp.num_rows(), m.L.N + 1);
  LatticePoint up{}, down{};
  for (const auto& p : m.d.sites) {
    if (geometry::layer_of(p) == 1) up = p;
    if (geometry::layer_of(p) == -1) down = p;
  }
  const int r = geometry::up_direction();
  auto with_layers = [&](const std::vector<ModuleSpec>& mods) { return mip_test::feasible_with(m, lp, mods); };
  EXPECT_TRUE(with_layers({{{0, 0, 0}, r, Spin::kCW}, {up, r, Spin::kCW}}));
  EXPECT_FALSE(with_layers({{{0, 0, 0}, r, Spin::kCW}, {up, r, Spin::kCW}, {down, r, Spin::kCW}}));
}

TEST(MipRows, HoverRowsNeedBalancedSpinsAndGiveTheUniformInput) {
  // The rhombus with vertical rotors: alternating spins hover with ū = n m g / (n k_th) (every
  // rotor carries its weight), equal spins leave a yaw torque (no uniform hover).
  const ModuleParams params;
  MipOptions o = four_dof(rhombus(), 4);
  o.fixed_positions = true;
  const mip::Model m = model_of(o, params);
  mip::LinearModel lp = bare_columns(m);
  mip::add_hover_rows(m.L, m.d, lp);
  EXPECT_EQ(lp.num_rows(), 4 * m.L.N + m.L.N * m.L.K + 6);
  const auto quad = mip_test::quadrotor_modules();
  for (const auto& q : quad) ASSERT_EQ(q.rotor, geometry::up_direction());
  std::vector<double> x;
  ASSERT_TRUE(feasible_with(m, lp, quad, &x));
  EXPECT_NEAR(x[static_cast<std::size_t>(m.L.ubar)], params.mass_kg * kGravity / params.thrust_coefficient_n, 1e-9);
  std::vector<ModuleSpec> same = quad;
  for (auto& s : same) s.spin = Spin::kCW;
  EXPECT_FALSE(feasible_with(m, lp, same));
}

TEST(MipRows, AllocationRowCountsFollowTheirFormulas) {
  // Torque columns: 3N(2K + 1) big-M/aggregation rows and 3 × (rows of H); force columns:
  // fcols × (2NK + rows of H). 4DOF: 4 rows of H, one force column; 6DOF: 6 and 3.
  for (int dof : {4, 6}) {
    MipOptions o = dof == 4 ? four_dof(hexagon(), 4) : MipOptions{};
    if (dof == 6) {
      o.modules = 6;
      o.sites = hexagon();
      o.constraints.dof = 6;
    }
    const mip::Model m = model_of(o);
    const int N = m.L.N, K = m.L.K, rows_h = dof;
    EXPECT_EQ(rows_of(m, [&](mip::LinearModel& lp) { mip::add_torque_allocation_rows(m.L, m.d, lp); }),
              3 * N * (2 * K + 1) + 3 * rows_h)
        << dof;
    EXPECT_EQ(rows_of(m, [&](mip::LinearModel& lp) { mip::add_force_allocation_rows(m.L, m.d, lp); }),
              m.L.fcols * (2 * N * K + rows_h))
        << dof;
    EXPECT_EQ(m.L.fcols, dof == 6 ? 3 : 1);
  }
}

TEST(MipRows, FactV2RowsBoundTheExactValueAtAFixedConfiguration) {
  // The rhombus with the quadrotor's spins, its binaries fixed: the LP of the placement, hover,
  // allocation and initial cone rows is a relaxation of Program V.1 at that configuration, so its
  // r is at least the exact Program III.3 value (score); the full model is the same relaxation.
  MipOptions o = four_dof(rhombus(), 4);
  o.fixed_positions = true;
  const mip::Model m = model_of(o);
  const auto quad = mip_test::quadrotor_modules();
  Constraints k = o.constraints;
  const Score exact = score(quad, ModuleParams{}, Objective::kTorque, k);
  ASSERT_TRUE(exact.feasible) << exact.reason;
  mip::LinearModel lp = bare_columns(m);
  lp.set_cost(m.L.r, -1.0);
  mip::add_placement_rows(m.L, lp);
  mip::add_hover_rows(m.L, m.d, lp);
  mip::add_torque_allocation_rows(m.L, m.d, lp);
  mip::add_force_allocation_rows(m.L, m.d, lp);
  mip::add_initial_cone_rows(m.L, m.d, o.initial_cone_directions, o.initial_option_directions, lp);
  std::vector<double> x, full;
  ASSERT_TRUE(feasible_with(m, lp, quad, &x));
  ASSERT_TRUE(feasible_with(m, m.lp, quad, &full));
  const double r = x[static_cast<std::size_t>(m.L.r)];
  EXPECT_GE(r, exact.value * (1.0 - 1e-9));
  EXPECT_NEAR(full[static_cast<std::size_t>(m.L.r)], r, 1e-9 * r);
  // The relaxation is within the outer approximation's slack: the 6 option directions bound ‖q‖
  // by √3 times the margin, so r ≤ √3 × exact.
  EXPECT_LE(r, std::sqrt(3.0) * exact.value * (1.0 + 1e-9));
}

TEST(MipRows, InitialDirectionsAreAxesThenDiagonals) {
  const auto six = mip::initial_directions(6);
  ASSERT_EQ(six.size(), 6u);
  for (const auto& g : six) EXPECT_NEAR(g.cwiseAbs().maxCoeff(), 1.0, 1e-15);  // the axes
  const auto all = mip::initial_directions(40);
  ASSERT_EQ(all.size(), 26u);
  std::set<std::array<long, 3>> distinct;
  for (const auto& g : all) {
    EXPECT_NEAR(g.norm(), 1.0, 1e-15);
    distinct.insert({std::lround(g.x() * 1e6), std::lround(g.y() * 1e6), std::lround(g.z() * 1e6)});
  }
  EXPECT_EQ(distinct.size(), 26u);
  EXPECT_NEAR(all.back().cwiseAbs().minCoeff(), 1.0 / std::sqrt(3.0), 1e-15);  // a corner last
}

TEST(MipRows, InitialConeRowCounts) {
  // Perspective: per site and option one w ≥ u_min b row and 2 per direction; otherwise 2 per
  // site and direction.
  MipOptions o = four_dof(hexagon(), 4);
  const mip::Model m = model_of(o);
  const int N = m.L.N, K = m.L.K;
  EXPECT_EQ(rows_of(m, [&](mip::LinearModel& lp) { mip::add_initial_cone_rows(m.L, m.d, 26, 6, lp); }),
            N * K * (1 + 2 * 6));
  mip::Layout big_m = m.L;
  big_m.perspective = false;
  EXPECT_EQ(rows_of(m, [&](mip::LinearModel& lp) { mip::add_initial_cone_rows(big_m, m.d, 26, 6, lp); }), N * 2 * 26);
}

TEST(MipRows, SymmetryRowsOnlyForRotationInvariantModels) {
  // G_1 with the upward rotors is invariant under the 120° rotation about z; the rhombus is not.
  EXPECT_TRUE(mip::rotation_invariant(graph_sites(1), upward_rotors()));
  EXPECT_FALSE(mip::rotation_invariant(rhombus(), upward_rotors()));
  MipOptions o;
  o.modules = 2;
  o.graph_radius = 1;
  const mip::Model m = model_of(o);
  EXPECT_TRUE(m.symmetry_rows);
  mip::LinearModel lp = bare_columns(m);
  ASSERT_TRUE(mip::add_symmetry_rows(m.L, m.d, lp));
  EXPECT_EQ(lp.num_rows(), 2);
  // Of a pair {0, y} and its rotations {0, R y}, {0, R² y}, at least one satisfies both rows
  // (the rows pick a representative) and not every one does.
  const int r = geometry::up_direction();
  const LatticePoint y = geometry::neighbour_offsets()[0];
  int satisfied = 0;
  LatticePoint p = y;
  for (int t = 0; t < 3; ++t, p = geometry::rotate_120_about_z(p))
    satisfied += lp.max_violation(placement_point(m, {{{0, 0, 0}, r, Spin::kCW}, {p, r, Spin::kCW}})) == 0.0;
  EXPECT_GE(satisfied, 1);
  EXPECT_LT(satisfied, 3);
  const mip::Model q = model_of(four_dof(rhombus(), 4));
  mip::LinearModel none = bare_columns(q);
  EXPECT_FALSE(mip::add_symmetry_rows(q.L, q.d, none));
  EXPECT_EQ(none.num_rows(), 0);
}

}  // namespace
}  // namespace dodeca::optimize
