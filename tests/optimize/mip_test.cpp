// The mixed-integer model (Sections V.A-V.E, Program V.1) against exhaustive enumeration on
// restricted small cases: the same optimum value, and the MIP's configuration re-checked.

#include <gtest/gtest.h>

#include "dodeca/config/builtins.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/enumerate.hpp"
#include "dodeca/optimize/mip.hpp"

namespace dodeca::optimize {
namespace {

// The MIP's incumbent is re-scored exactly outside the model with the same Lawson bracket as
// the enumeration, so equal optima agree to its tolerance.
constexpr double kSameOptimum = 1e-8;

void expect_same_optimum(const EnumerationOptions& e, const MipOptions& m, bool must_find) {
  const EnumerationResult en = enumerate(e);
  ASSERT_TRUE(en.found);
  const MipResult mr = solve_mip(m, ModuleParams{}, [](const Progress& p) {
    std::printf("  mip %.1f s incumbent %g bound %g nodes %lld\n", p.seconds, p.incumbent, p.bound, p.nodes);
  });
  std::printf("enumeration %g (%lld feasible)  mip %s %g bound %g nodes %lld cuts %d\n", en.score.value, en.feasible,
              to_string(mr.status), mr.score.value, mr.bound, mr.nodes, mr.cuts_added);
  std::printf("cone violation %g model %g rejected %d msg %s\n", mr.cone_violation, mr.model_value, mr.rejected, mr.message.c_str());
  ASSERT_TRUE(mr.found) << mr.message;
  // The incumbent, re-scored exactly, never beats the enumerated optimum; where the model's
  // branch and bound completes it finds it.
  EXPECT_LE(mr.score.value, en.score.value * (1.0 + kSameOptimum));
  if (must_find) {
    EXPECT_NEAR(mr.score.value, en.score.value, kSameOptimum * en.score.value);
  }
  // The bound is a valid upper bound on the enumerated optimum.
  EXPECT_GE(mr.bound, en.score.value * (1.0 - kSameOptimum));
  const Verification v = verify(mr.best, ModuleParams{}, Objective::kTorque, m.constraints);
  EXPECT_TRUE(v.valid);
  EXPECT_EQ(v.dof, m.constraints.dof);
  EXPECT_NEAR(v.value, mr.score.value, 1e-6 * mr.score.value);
}

TEST(Mip, QuadrotorPositionsSpinsOnly4Dof) {
  // 4DOF fixes H = diag(0,0,1,1,1,1), which forces vertical rotors; positions fixed to the
  // rhombus, so the model chooses spins (uniform hover needs balanced yaw).
  const Configuration quad = builtin("quadrotor");
  std::vector<LatticePoint> pos;
  for (const auto& m : quad.modules()) pos.push_back(m.lattice);
  EnumerationOptions e;
  e.modules = 4;
  e.positions = pos;
  e.constraints.dof = 4;
  e.constraints.hover = HoverMode::kUniform;
  e.constraints.allowed_rotors = {geometry::up_direction()};
  MipOptions m;
  m.modules = 4;
  m.sites = pos;
  m.fixed_positions = true;
  m.constraints = e.constraints;
  m.time_limit = 20;
  expect_same_optimum(e, m, true);
}

TEST(Mip, RingOfSixTiltedRotors6Dof) {
  // Restricted n = 6: the hexarotor ring, rotors among the three 41.8° directions, no wake.
  const std::vector<LatticePoint> ring{{0, 0, 0}, {1, -1, 0}, {2, -1, -1}, {2, 0, -2}, {1, 1, -2}, {0, 1, -1}};
  std::vector<int> tilted;
  for (const auto& d : geometry::rotor_directions())
    if (d.tilt_group == 1) tilted.push_back(d.index);
  EnumerationOptions e;
  e.modules = 6;
  e.positions = ring;
  e.constraints.dof = 6;
  e.constraints.wake = false;
  e.constraints.hover = HoverMode::kUniform;
  e.constraints.allowed_rotors = tilted;
  MipOptions m;
  m.modules = 6;
  m.sites = ring;
  m.fixed_positions = true;
  m.constraints = e.constraints;
  m.time_limit = 8;
  // Cbc does not close the big-M relaxation of this case within the limit: the test checks
  // incumbent <= enumerated optimum <= bound and the outside re-check.
  expect_same_optimum(e, m, false);
}

TEST(Mip, InfeasibleAndBadOptions) {
  MipOptions m;
  m.modules = 3;
  m.constraints.dof = 6;
  const MipResult r = solve_mip(m);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_EQ(r.message, "6DOF needs at least 6 modules (rank M_tt <= n), got 3");
  m.objective = Objective::kSigma1;
  try {
    (void)solve_mip(m);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--method mip: objective 'sigma1' is not in the mixed-integer model (only torque, Program V.1); use --method search");
  }
}

}  // namespace
}  // namespace dodeca::optimize
