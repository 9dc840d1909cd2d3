// Rotor failures: the known loss of the PNPNPN hexarotor, invariance under the 120° rotation.
#include <gtest/gtest.h>

#include <algorithm>

#include "dodeca/allocation/failures.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"

namespace dodeca::allocation {
namespace {

std::vector<double> sorted_radii(const std::vector<FailureCase>& cs, bool global) {
  std::vector<double> r;
  for (const auto& c : cs) r.push_back(global ? c.global_sphere_radius : c.sphere_radius);
  std::sort(r.begin(), r.end());
  return r;
}

// Du, Quan & Cai (2015): a hexarotor with alternating spins (PNPNPN) keeps rank 4 after one rotor
// failure but its available control authority is 0 — t^h lies on the boundary of the reachable set.
TEST(RotorFailures, AlternatingHexarotorLosesAllAuthority) {
  const Configuration c = builtin("hexarotor");
  bool alternating = true;
  // Alternation is along the ring; the built-in lists the ring in order (checked by azimuth).
  std::vector<std::pair<double, double>> az;
  for (int i = 0; i < c.size(); ++i) az.push_back({std::atan2(c.position(i).y(), c.position(i).x()), c.spin(i)});
  std::sort(az.begin(), az.end());
  for (std::size_t i = 0; i < az.size(); ++i) alternating &= az[i].second != az[(i + 1) % az.size()].second;
  // The paper's case is the alternating hexarotor: the built-in must be one.
  ASSERT_TRUE(alternating) << "built-in hexarotor is not PNPNPN around its ring";
  const PreparedProblem p = prepare(make_problem(c));
  const auto cases = rotor_failures(p);
  ASSERT_EQ(cases.size(), 6u);  // n < 8: singles only
  for (const auto& f : cases) {
    EXPECT_EQ(f.dof, 4);
    EXPECT_TRUE(f.hover_feasible);
    EXPECT_NEAR(f.global_sphere_radius, 0.0, 1e-9 * p.t_h.norm());
  }
}

TEST(RotorFailures, InvariantUnderThe120DegreeRotation) {
  const Configuration c = builtin("omni-12");
  const PreparedProblem p = prepare(make_problem(c));
  const PreparedProblem q = prepare(make_problem(c.rotated_120()));
  FailureOptions o;
  o.pairs = false;
  const auto a = rotor_failures(p, o);
  const auto b = rotor_failures(q, o);
  ASSERT_EQ(a.size(), 12u);
  const auto ra = sorted_radii(a, false), rb = sorted_radii(b, false);
  const auto ga = sorted_radii(a, true), gb = sorted_radii(b, true);
  for (std::size_t i = 0; i < ra.size(); ++i) {
    EXPECT_NEAR(ra[i], rb[i], 1e-6 * (1 + ra[i]));
    EXPECT_NEAR(ga[i], gb[i], 1e-9 * (1 + ga[i]));
    // Re-optimised fixed-matrix ball never exceeds the ideal (global) one.
    EXPECT_LE(a[i].sphere_radius, a[i].global_sphere_radius * (1 + 1e-9));
  }
}

// Wherever t^h is strictly inside T' a strictly interior hover input exists, so the re-optimisation
// must run (the centred-hover LP finds it even when M'⁺ t^h leaves the box).
TEST(RotorFailures, EveryStrictlyHoverableCaseIsReoptimised) {
  const PreparedProblem p = prepare(make_problem(builtin("omni-12")));
  FailureOptions o;
  o.pairs = false;
  for (const auto& f : rotor_failures(p, o)) {
    if (f.global_sphere_radius > 1e-6 * p.t_h.norm()) {
      EXPECT_TRUE(f.reoptimised) << f.failed[0] << ": " << f.message;
      EXPECT_GT(f.sphere_radius, 0.0);
    }
  }
}

TEST(CentredHoverInput, IsAHoverInputAtLeastAsCentredAsPinv) {
  const PreparedProblem p = prepare(make_problem(builtin("tetra-deca")));
  const CentredHover ch = centred_hover_input(p.M_tt, p.t_h, p.u_min, p.u_max);
  ASSERT_EQ(ch.status, SolveStatus::kOptimal);
  EXPECT_LT((p.M_tt * ch.u - p.t_h).norm(), 1e-9 * p.t_h.norm());
  EXPECT_GE(ch.margin, p.margin.minCoeff() * (1 - 1e-9));
}

}  // namespace
}  // namespace dodeca::allocation
