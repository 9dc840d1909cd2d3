// Real-time allocators: exactness inside the reachable set, box feasibility, KKT optimality of the
// active-set WLS solution, and no heap allocation per call.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <limits>
#include <random>

#include "dodeca/allocation/programs.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/allocation/realtime.hpp"
#include "test_helpers.hpp"
#include "wls_reference.hpp"

// Global allocation counter for the no-allocation test (replaces operator new in this binary).
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace dodeca::allocation {
namespace {

constexpr double kBoxTol = 1e-12;

TEST(MatrixAllocator, ExactInsideScaledOutside) {
  const PreparedProblem p = prepare(testing::synthetic_problem(10, 2));
  const ProgramResult sph = largest_sphere(p);
  MatrixAllocator a(sph.C, p.u_h, p.t_h, p.u_min, p.u_max);
  VectorX u(p.n());
  std::mt19937 gen(3);
  std::normal_distribution<double> nd(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    Wrench dir;
    for (int k = 0; k < 6; ++k) dir(k) = nd(gen);
    dir.normalize();
    // Inside the sphere of Program III.2: exact.
    const Wrench t_in = p.t_h + 0.99 * sph.radius * dir;
    EXPECT_DOUBLE_EQ(a.allocate(t_in, u), 1.0);
    EXPECT_LT((p.M_tt * u - t_in).norm(), 1e-9 * t_in.norm());
    // Far outside: scaled back along the same direction, inside the box, one bound active.
    const Wrench t_out = p.t_h + 20.0 * sph.radius * dir;
    const double lam = a.allocate(t_out, u);
    EXPECT_LT(lam, 1.0);
    EXPECT_GE(u.minCoeff(), p.u_min - kBoxTol);
    EXPECT_LE(u.maxCoeff(), p.u_max + kBoxTol);
    EXPECT_LT((p.M_tt * u - (p.t_h + lam * (t_out - p.t_h))).norm(), 1e-9 * t_out.norm());
  }
}

TEST(SequentialAllocator, HigherPriorityGroupsSurviveSaturation) {
  const PreparedProblem p = prepare(testing::synthetic_problem(10, 2));
  const AllocationMatrix C = dynamics::pseudo_inverse(p.M_tt);
  SequentialAllocator a(C, p.u_h, p.t_h, p.u_min, p.u_max);
  VectorX u(p.n());
  Wrench t = p.t_h;
  t(kTx) += 0.2;     // small roll torque: feasible on its own
  t(kFx) += 1000.0;  // absurd lateral force: must be cut
  a.allocate(t, u);
  EXPECT_DOUBLE_EQ(a.scales()[0], 1.0);
  EXPECT_LT(a.scales()[3], 1.0);
  EXPECT_GE(u.minCoeff(), p.u_min - kBoxTol);
  EXPECT_LE(u.maxCoeff(), p.u_max + kBoxTol);
  const Wrench got = p.M_tt * u;
  EXPECT_NEAR(got(kTx), t(kTx), 1e-9);
}

TEST(WlsAllocator, ExactWhenAttainableAndKktOtherwise) {
  const PreparedProblem p = prepare(testing::synthetic_problem(12, 8));
  WlsOptions o;
  WlsAllocator a(p.M_tt, p.u_h, p.u_min, p.u_max, o);
  VectorX u(p.n());
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  const double sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(p.M_tt).singularValues()(0);
  for (int trial = 0; trial < 40; ++trial) {
    VectorX u_true(p.n());
    for (int i = 0; i < p.n(); ++i) u_true(i) = ud(gen);
    const Wrench t = p.M_tt * u_true;  // attainable in the box
    a.allocate(t, u);
    EXPECT_GE(u.minCoeff(), p.u_min - kBoxTol);
    EXPECT_LE(u.maxCoeff(), p.u_max + kBoxTol);
    // Error O(‖u − u^h‖ / γ) in scaled units.
    EXPECT_LT((p.M_tt * u - t).norm() / sigma, 10.0 / o.gamma * std::sqrt(p.n()));
  }
  // Unattainable command: check the KKT conditions of the box QP independently.
  Wrench t = p.t_h;
  t(kTz) += 1e3;
  t(kFz) += 1e3;
  a.allocate(t, u);
  const Eigen::MatrixXd Ms = p.M_tt / sigma;
  const Eigen::VectorXd g = o.gamma * Ms.transpose() * (Ms * u - t / sigma) + (u - p.u_h);
  for (int i = 0; i < p.n(); ++i) {
    if (u(i) <= p.u_min + kBoxTol) EXPECT_GE(g(i), -1e-6) << i;
    else if (u(i) >= p.u_max - kBoxTol) EXPECT_LE(g(i), 1e-6) << i;
    else EXPECT_NEAR(g(i), 0.0, 1e-6 * (1 + o.gamma * 1e-6)) << i;
  }
}

/// Largest violation of the KKT conditions of the box QP ½(γ‖A u − t̃‖² + ‖u − u^h‖²), computed
/// from scratch (not from the allocator's internal z): stationarity on free inputs, multiplier
/// signs on bounded ones, each relative to the magnitude of the terms that form that gradient
/// entry (γ|a_i|(‖A u‖ + ‖t̃‖), |u_i − u^h_i|): with γ = 1e6 the residual A u − t̃ carries round-off
/// of order ε‖t̃‖, which γ amplifies, so an absolute test would measure the arithmetic, not the solver.
double kkt_violation(const WlsAllocator& a, const PreparedProblem& p, const Wrench& t, const VectorX& u, double gamma) {
  const auto& A = a.scaled_matrix();
  const Eigen::VectorXd r = A * u - a.scaled_command(t);
  const Eigen::VectorXd ga = gamma * A.transpose() * r;
  const Eigen::VectorXd g = ga + (u - p.u_h);
  double worst = 0.0;
  for (int i = 0; i < p.n(); ++i) {
    const double scale =
        1.0 + gamma * A.col(i).norm() * ((A * u).norm() + a.scaled_command(t).norm()) + std::abs(u(i) - p.u_h(i));
    double v = 0.0;
    if (u(i) <= p.u_min + kBoxTol) v = std::max(0.0, -g(i));       // at u_min: g ≥ 0
    else if (u(i) >= p.u_max - kBoxTol) v = std::max(0.0, g(i));   // at u_max: g ≤ 0
    else v = std::abs(g(i));
    worst = std::max(worst, v / scale);
  }
  return worst;
}

TEST(WlsAllocator, MatchesDenseActiveSetAndSatisfiesKkt) {
  // Random commands from inside T to far outside (heavy saturation), in a random order so that the
  // warm start meets both small and large changes of the working set.
  for (int n : {6, 12, 24, 48}) {
    const PreparedProblem p = prepare(testing::synthetic_problem(n, 11u + static_cast<unsigned>(n)));
    WlsOptions o;
    WlsAllocator a(p.M_tt, p.u_h, p.u_min, p.u_max, o);
    testing::DenseWlsReference ref(p.M_tt, p.u_h, p.u_min, p.u_max, o);
    VectorX u(p.n()), v(p.n());
    std::mt19937 gen(7u + static_cast<unsigned>(n));
    std::normal_distribution<double> nd(0, 1);
    std::uniform_real_distribution<double> scale(0.0, 3.0);
    const double arm = p.t_h(kFz);
    int compared = 0;
    for (int trial = 0; trial < 200; ++trial) {
      Wrench dt;
      for (int k = 0; k < 6; ++k) dt(k) = nd(gen);
      const Wrench t = p.t_h + scale(gen) * arm * dt.normalized();
      const int it = a.allocate(t, u);
      ASSERT_LT(it, o.max_iterations) << "n " << n << " trial " << trial;
      const int it_ref = ref.allocate(t, v);
      EXPECT_GE(u.minCoeff(), p.u_min - kBoxTol);
      EXPECT_LE(u.maxCoeff(), p.u_max + kBoxTol);
      // The QP is strictly convex: one minimiser. Both solvers stop on round-off criteria, so the
      // two answers agree to round-off amplified by the conditioning (γ = 1e6). The dense route's
      // absolute stopping tests can make it cycle until its iteration limit (its answer then fails
      // the KKT test): it is an oracle only where it terminated.
      if (it_ref < o.max_iterations) {
        EXPECT_LT((u - v).cwiseAbs().maxCoeff(), 1e-7) << "n " << n << " trial " << trial;
        ++compared;
      }
      EXPECT_LT(kkt_violation(a, p, t, u, o.gamma), 1e-9) << "n " << n << " trial " << trial;
    }
    EXPECT_GE(compared, 150) << "n " << n;  // the oracle terminated on most commands
  }
}

TEST(WlsAllocator, WarmStartDoesNotChangeTheAnswer) {
  // The same command after different histories gives the same u (unique minimiser).
  const PreparedProblem p = prepare(testing::synthetic_problem(16, 21));
  WlsAllocator cold(p.M_tt, p.u_h, p.u_min, p.u_max), warm(p.M_tt, p.u_h, p.u_min, p.u_max);
  VectorX u(p.n()), w(p.n());
  Wrench t = p.t_h * 1.7;
  t(kTx) += 40.0;
  Wrench other = p.t_h * 0.2;
  other(kTz) -= 30.0;
  warm.allocate(other, w);
  warm.allocate(t, w);
  cold.allocate(t, u);
  EXPECT_LT((u - w).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(WlsAllocator, NonFiniteCommandGivesHover) {
  const PreparedProblem p = prepare(testing::synthetic_problem(8, 3));
  WlsAllocator a(p.M_tt, p.u_h, p.u_min, p.u_max);
  VectorX u(p.n());
  Wrench t = p.t_h;
  t(kTx) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(a.allocate(t, u), 0);
  EXPECT_EQ(u, p.u_h);
}

TEST(RealtimeAllocators, NoHeapAllocationPerCall) {
  const PreparedProblem p = prepare(testing::synthetic_problem(16, 4));
  const AllocationMatrix C = dynamics::pseudo_inverse(p.M_tt);
  MatrixAllocator m(C, p.u_h, p.t_h, p.u_min, p.u_max);
  SequentialAllocator s(C, p.u_h, p.t_h, p.u_min, p.u_max);
  WlsAllocator w(p.M_tt, p.u_h, p.u_min, p.u_max);
  VectorX u(p.n());
  Wrench t = p.t_h;
  t(kTx) += 50.0;
  t(kFz) += 300.0;
  const long before = g_allocations.load();
  for (int k = 0; k < 10; ++k) {
    (void)m.allocate(t, u);
    (void)s.allocate(t, u);
    (void)w.allocate(t, u);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace dodeca::allocation
