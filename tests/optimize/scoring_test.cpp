// Candidate scoring (Section V objectives) against independent routes: the vehicle model, the
// allocation library's Program III.3 (Ipopt), closed forms, and invariances.

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "dodeca/allocation/programs.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/scoring.hpp"

namespace dodeca::optimize {
namespace {

// Agreement of two solvers of Program III.3 (Ipopt at tol 1e-10 on the scaled NLP; Lawson
// bracket at 1e-10): relative 1e-6 leaves room for Ipopt's final correction step.
constexpr double kProgramAgreement = 1e-6;

Constraints any_constraints(int dof) {
  Constraints c;
  c.dof = dof;
  c.wake = false;
  std::vector<int> all;
  for (int i = 0; i < geometry::kNumDirections; ++i) all.push_back(i);
  c.allowed_rotors = all;
  return c;
}

TEST(Scoring, CandidateActuationEqualsVehicleModel) {
  for (const char* name : {"omni-12", "tetra-quad", "hexarotor-6dof", "tetra-deca"}) {
    const Configuration c = builtin(name);
    const ActuationMatrix M = candidate_actuation(c.modules(), c.params());
    EXPECT_LT((M - actuation_matrix(c)).cwiseAbs().maxCoeff(), 1e-12) << name;
  }
}

TEST(Scoring, LawsonMatchesIpoptProgramIII3) {
  for (const char* name : {"omni-12", "tetra-deca", "hexarotor-6dof", "array-4x4"}) {
    const Configuration c = builtin(name);
    const auto p = allocation::prepare(allocation::make_problem(c));
    for (Objective o : {Objective::kTorque, Objective::kEllipse}) {
      const Matrix6 Q = objective_Q(o, {});
      const MinimaxResult m = minimax_ellipse(p, Q);
      const allocation::ProgramResult ip = allocation::largest_ellipse(p, Q);
      ASSERT_EQ(ip.status, SolveStatus::kOptimal) << name;
      EXPECT_TRUE(m.converged) << name;
      EXPECT_NEAR(m.radius, ip.radius, kProgramAgreement * ip.radius) << name << " " << to_string(o);
      // The bracket is certified: Ipopt's feasible C cannot beat the upper bound.
      EXPECT_LE(ip.radius, m.upper * (1.0 + kProgramAgreement)) << name;
      // The returned C is proper (Fact III.1) and achieves the radius.
      EXPECT_TRUE(dynamics::check_proper(p.M_tt, m.C).ok(1e-9)) << name;
      EXPECT_NEAR(allocation::ellipse_radius(p, m.C, Q), m.radius, 1e-12 * m.radius) << name;
    }
  }
}

TEST(Scoring, UniqueAllocationIsClosedForm) {
  // n = DOF: C = M_tt⁺ is the only proper allocation (Section III.B), so Program III.3's value is
  // the closed-form ball radius of the pseudo-inverse.
  const Configuration c = builtin("hexarotor-6dof");
  const auto p = allocation::prepare(allocation::make_problem(c));
  ASSERT_EQ(p.rank, c.size());
  const Matrix6 S = objective_Q(Objective::kTorque, {});
  const MinimaxResult m = minimax_ellipse(p, S);
  EXPECT_EQ(m.iterations, 1);
  EXPECT_NEAR(m.radius, allocation::ball_radius(p, dynamics::pseudo_inverse(p.M_tt), S), 1e-12 * m.radius);
}

TEST(Scoring, ScoreIsInvariantUnderTranslationAndRotation) {
  const Configuration c = builtin("omni-12");
  const Constraints k = any_constraints(6);
  const Score s0 = score(c.modules(), c.params(), Objective::kTorque, k);
  ASSERT_TRUE(s0.feasible) << s0.reason;
  const Configuration t = c.translated({3, -1, 2});
  const Configuration r = c.rotated_120();
  for (const Configuration* x : {&t, &r}) {
    const Score s = score(x->modules(), x->params(), Objective::kTorque, k);
    ASSERT_TRUE(s.feasible);
    EXPECT_NEAR(s.value, s0.value, 1e-8 * s0.value);
  }
}

TEST(Scoring, SurrogateIsALowerBound) {
  for (const char* name : {"omni-12", "tetra-deca"}) {
    const Configuration c = builtin(name);
    const Constraints k = any_constraints(c.name() == "omni-12" ? 6 : 6);
    const Score e = score(c.modules(), c.params(), Objective::kTorque, k);
    const Score g = surrogate_score(c.modules(), c.params(), Objective::kTorque, k);
    if (!e.feasible) continue;
    EXPECT_LE(g.value, e.value * (1.0 + 1e-9)) << name;
  }
}

TEST(Scoring, WakeModel) {
  const double R = kWakeDiscRadius, a = 0.193;
  const Vector3 up = Vector3::UnitZ();
  // Directly below, one layer down (offset 1.678 inradius): in the wake of an upward rotor.
  EXPECT_TRUE(in_wake(Vector3(0, 0, -1.678 * a), Vector3::Zero(), up, R));
  // Directly above (upstream): not in the wake.
  EXPECT_FALSE(in_wake(Vector3(0, 0, 1.678 * a), Vector3::Zero(), up, R));
  // Same-layer lattice neighbour (2.055 inradius = 0.397 m apart): clear of the swept disc.
  EXPECT_FALSE(in_wake(Vector3(2.055 * a, 0, 0), Vector3::Zero(), up, R));
  // A lattice down-neighbour is laterally 1.186 inradius = 0.229 m < 2R from the axis: in the wake.
  EXPECT_TRUE(in_wake(Vector3(1.186 * a, 0, -1.678 * a), Vector3::Zero(), up, R));
  // The tetrahedron quadrotor's top module blows on the three bottom ones.
  const Configuration tq = builtin("tetra-quad");
  EXPECT_EQ(wake_violations(tq.modules(), tq.params(), R).size(), 3u);
  // A flat vertical quadrotor has none.
  const Configuration q = builtin("quadrotor");
  EXPECT_TRUE(wake_violations(q.modules(), q.params(), R).empty());
}

TEST(Scoring, InfeasibleReasons) {
  const Configuration q = builtin("quadrotor");
  Constraints k = any_constraints(6);
  Score s = score(q.modules(), q.params(), Objective::kTorque, k);
  EXPECT_FALSE(s.feasible);
  EXPECT_EQ(s.reason, "DOF 4 != 6");
  k.dof = 4;
  s = score(q.modules(), q.params(), Objective::kThrust, k);
  EXPECT_FALSE(s.feasible);
  EXPECT_EQ(s.reason, "thrust subspace not in range(M_tt)");
  std::vector<ModuleSpec> apart = {{{0, 0, 0}, 0, Spin::kCW}, {{2, 2, 0}, 0, Spin::kCCW}};
  s = score(apart, q.params(), Objective::kTorque, k);
  EXPECT_EQ(s.reason, "disconnected");
  k.min_authority.push_back({allocation::Subspace::kTz, 1e6});
  s = score(q.modules(), q.params(), Objective::kTorque, k);
  EXPECT_FALSE(s.feasible);
  EXPECT_EQ(s.reason.rfind("authority tz = ", 0), 0u) << s.reason;
  EXPECT_THROW((void)objective_from_string("yaw"), InputError);
  try {
    (void)objective_from_string("yaw");
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--objective: unknown objective 'yaw' (expected torque, thrust, ellipse, sigma1, sigma2 or power)");
  }
}

TEST(Scoring, PowerIsHoverPowerOfPseudoInverse) {
  const Configuration c = builtin("quadrotor");
  Constraints k = any_constraints(4);
  const Score s = score(c.modules(), c.params(), Objective::kPower, k);
  ASSERT_TRUE(s.feasible);
  // Quadrotor: u^h = m g / k_th per module (all vertical), P = 4 (u^h)^{3/2}.
  const double uh = c.params().mass_kg * 4 * kGravity / (4 * c.params().thrust_coefficient_n);
  EXPECT_NEAR(s.value, 4 * std::pow(uh, 1.5), 1e-12);
  EXPECT_LT(s.merit, 0.0);
}

}  // namespace
}  // namespace dodeca::optimize

namespace dodeca::optimize {
namespace {

// The distance definition of the wake model written out directly (point-to-cylinder distance
// with hypot), against the squared-distance implementation the search calls.
bool in_wake_reference(const Vector3& px, const Vector3& py, const Vector3& eta, double R) {
  const Vector3 d = px - py;
  const double a = -d.dot(eta);
  const double rho = (d + a * eta).norm();
  const double lateral = std::max(0.0, rho - R);
  const double dist = a >= 0.0 ? lateral : std::hypot(a, lateral);
  return dist < R;
}

TEST(Scoring, WakeTestEqualsPointToCylinderDistance) {
  const auto& H = geometry::rotor_directions();
  const double a = 0.193;
  int in = 0, total = 0;
  // Every lattice offset within 3 hops and every direction of H: both definitions agree.
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k) {
        const LatticePoint q{i, j, k};
        if (!geometry::is_lattice_point(q) || (i == 0 && j == 0 && k == 0)) continue;
        const Vector3 px = geometry::lattice_to_body(q) * a;
        for (const auto& d : H) {
          const bool fast = in_wake(px, Vector3::Zero(), d.eta, kWakeDiscRadius);
          EXPECT_EQ(fast, in_wake_reference(px, Vector3::Zero(), d.eta, kWakeDiscRadius)) << i << j << k << d.index;
          in += fast;
          ++total;
        }
      }
  EXPECT_GT(in, 0);
  EXPECT_LT(in, total);
}

TEST(Scoring, IsConnectedMatchesConnectedComponents) {
  // Random point sets near the origin (connected or not), with and without a skipped point.
  std::mt19937_64 g(5);
  int connected = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + static_cast<int>(g() % 9);
    std::set<LatticePoint> s;
    while (static_cast<int>(s.size()) < n) {
      LatticePoint q{static_cast<int>(g() % 5) - 2, static_cast<int>(g() % 5) - 2, 0};
      q[2] = static_cast<int>(g() % 3) - 1;
      if (geometry::is_lattice_point(q)) s.insert(q);
    }
    const std::vector<LatticePoint> pts(s.begin(), s.end());
    const bool ref = connected_components(pts).size() == 1;
    EXPECT_EQ(is_connected(pts), ref);
    connected += ref;
    const int skip = static_cast<int>(g() % static_cast<unsigned>(n));
    std::vector<LatticePoint> rest;
    for (int i = 0; i < n; ++i)
      if (i != skip) rest.push_back(pts[static_cast<std::size_t>(i)]);
    EXPECT_EQ(is_connected(pts, skip), rest.empty() || connected_components(rest).size() == 1);
  }
  EXPECT_GT(connected, 20);
  EXPECT_LT(connected, 380);
}

TEST(Scoring, LawsonWarmStartAndCutOffKeepTheCertifiedValue) {
  // 12 modules > rank 6: the allocation is not unique, Lawson iterates.
  const Configuration c = builtin("omni-12");
  Constraints k;
  k.wake = false;
  const Score cold = score(c.modules(), c.params(), Objective::kTorque, k);
  ASSERT_TRUE(cold.feasible);
  // A neighbour (one rotor changed) scored cold, then warm-started from the first one's weights.
  LawsonHint h;
  const Score first = score(c.modules(), c.params(), Objective::kTorque, k, ScoreOptions{}, &h);
  EXPECT_NEAR(first.value, cold.value, 1e-9 * cold.value);
  ASSERT_EQ(h.weights.size(), c.size());
  std::vector<ModuleSpec> nb = c.modules();
  nb[2].spin = nb[2].spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
  const Score nb_cold = score(nb, c.params(), Objective::kTorque, k);
  LawsonHint warm{h.weights, 0.0};
  const Score nb_warm = score(nb, c.params(), Objective::kTorque, k, ScoreOptions{}, &warm);
  ASSERT_TRUE(nb_cold.feasible && nb_warm.feasible);
  EXPECT_NEAR(nb_warm.value, nb_cold.value, 1e-9 * nb_cold.value);
  EXPECT_FALSE(nb_warm.cut_off);
  // A threshold above the optimum cuts the iteration off with a certified bound below it; one
  // below the optimum never does.
  LawsonHint above{h.weights, 1.01 * nb_cold.value};
  const Score cut = score(nb, c.params(), Objective::kTorque, k, ScoreOptions{}, &above);
  EXPECT_TRUE(cut.cut_off);
  EXPECT_LT(cut.upper, 1.01 * nb_cold.value);
  EXPECT_GE(cut.upper, nb_cold.value * (1.0 - 1e-9));
  EXPECT_LE(cut.value, nb_cold.value * (1.0 + 1e-9));
  LawsonHint below{h.weights, 0.99 * nb_cold.value};
  const Score kept = score(nb, c.params(), Objective::kTorque, k, ScoreOptions{}, &below);
  EXPECT_FALSE(kept.cut_off);
  EXPECT_NEAR(kept.value, nb_cold.value, 1e-9 * nb_cold.value);
}

}  // namespace
}  // namespace dodeca::optimize

namespace dodeca::optimize {
namespace {

TEST(Scoring, ViolationMeasuresTheUniformHoverResidual) {
  // The hexarotor (vertical rotors, alternating spins) hovers at u^h = ū 1: no violation. With
  // one spin flipped the yaw drag no longer cancels: the residual 2 k_to ū of the weight counts.
  Constraints k;
  k.dof = 4;
  k.hover = HoverMode::kUniform;
  const Configuration h = builtin("hexarotor");
  EXPECT_EQ(violation_measure(h.modules(), h.params(), k), 0.0);
  auto m = h.modules();
  m[0].spin = m[0].spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
  const double weight = 6 * h.params().mass_kg * kGravity;
  const double ubar = weight / (6 * h.params().thrust_coefficient_n);
  const double expected = 10.0 * 2.0 * h.params().torque_coefficient_nm * ubar / weight;
  EXPECT_NEAR(violation_measure(m, h.params(), k), expected, 1e-9 * expected);
  const Score s = score(m, h.params(), Objective::kTorque, k);
  EXPECT_FALSE(s.feasible);
  EXPECT_EQ(s.reason.rfind("no uniform hover input", 0), 0u);
}

}  // namespace
}  // namespace dodeca::optimize

#include "dodeca/structure/dense_reference.hpp"
#include "dodeca/structure/frame.hpp"
#include "dodeca/structure/indicators.hpp"

namespace dodeca::optimize {
namespace {

/// ‖K⁺c‖ by a second route: K assembled by the FrameAnalysis but inverted densely
/// (eigendecomposition), and the hover load c written out here from its definition (thrust, rotor
/// drag and weight of each module in 20 equal shares at its vertex joints).
double dense_hover_deflection(const Configuration& c, const VectorX& u) {
  const auto fa = structure::make_frame_analysis(c);
  const structure::Frame& f = fa->frame();
  VectorX P = VectorX::Zero(6 * f.num_joints());
  const ModuleParams& m = c.params();
  for (int i = 0; i < c.size(); ++i) {
    const Vector3 force = m.thrust_coefficient_n * u(i) * c.rotor(i) - m.mass_kg * kGravity * Vector3::UnitZ();
    const Vector3 moment = m.torque_coefficient_nm * c.spin(i) * u(i) * c.rotor(i);
    for (int j : f.module_joints[static_cast<std::size_t>(i)]) {
      P.segment<3>(6 * j) += force / 20.0;
      P.segment<3>(6 * j + 3) += moment / 20.0;
    }
  }
  const MatrixX Kp = structure::dense_pseudo_inverse(MatrixX(fa->stiffness()));
  return (Kp * P).norm();
}

TEST(Scoring, HoverDeflectionMatchesADensePseudoInverse) {
  for (const char* name : {"quadrotor", "tetra-quad", "hexarotor-6dof"}) {
    const Configuration c = builtin(name);
    const VectorX u = summarize(c).hover_input_pinv;
    const double d = hover_deflection(c, u);
    ASSERT_TRUE(std::isfinite(d)) << name;
    EXPECT_GT(d, 0.0) << name;
    EXPECT_NEAR(d, dense_hover_deflection(c, u), 1e-8 * d) << name;
    // Lattice translation and the 120° rotation about z move the frame rigidly: same deflection.
    EXPECT_NEAR(hover_deflection(c.translated({2, -1, 3}), u), d, 1e-9 * d) << name;
    EXPECT_NEAR(hover_deflection(c.rotated_120(), u), d, 1e-9 * d) << name;
  }
  EXPECT_TRUE(std::isnan(hover_deflection(builtin("quadrotor"), VectorX::Zero(3))));
}

TEST(Scoring, MaxHoverDeflectionIsAConstraint) {
  // Under its hover load the hexarotor ring deflects more than the 4x4 array (0.87 against
  // 0.56 mm): with a bound between the two the ring is infeasible, and the reason and the
  // violation measure name the deflection.
  const Configuration ring = builtin("hexarotor"), array = builtin("array-4x4");
  const double d_ring = hover_deflection(ring, summarize(ring).hover_input_pinv);
  const double d_array = hover_deflection(array, summarize(array).hover_input_pinv);
  ASSERT_LT(d_array, d_ring);
  Constraints k = any_constraints(4);
  k.max_hover_deflection_m = std::sqrt(d_ring * d_array);
  const Score a = score(array.modules(), array.params(), Objective::kTorque, k);
  EXPECT_TRUE(a.feasible) << a.reason;
  EXPECT_EQ(violation_measure(array.modules(), array.params(), k), 0.0);
  const Score b = score(ring.modules(), ring.params(), Objective::kTorque, k);
  EXPECT_FALSE(b.feasible);
  EXPECT_EQ(b.reason.rfind("hover deflection ", 0), 0u) << b.reason;
  EXPECT_NEAR(violation_measure(ring.modules(), ring.params(), k), 1.0 - k.max_hover_deflection_m / d_ring, 1e-9);
  k.max_hover_deflection_m = -1.0;
  EXPECT_EQ(k.validate(), "--max-hover-deflection: must be finite and >= 0 (metres, 0 = off), got -1");
}

}  // namespace
}  // namespace dodeca::optimize
