// Real-time allocators: exactness inside the reachable set, box feasibility, KKT optimality of the
// active-set WLS solution, and no heap allocation per call.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "dodeca/allocation/programs.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/allocation/realtime.hpp"
#include "test_helpers.hpp"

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
  const AllocationMatrix C = pseudo_inverse(p.M_tt);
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

TEST(RealtimeAllocators, NoHeapAllocationPerCall) {
  const PreparedProblem p = prepare(testing::synthetic_problem(16, 4));
  const AllocationMatrix C = pseudo_inverse(p.M_tt);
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
