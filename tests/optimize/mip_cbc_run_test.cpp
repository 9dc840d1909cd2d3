// The status of a mixed-integer result from what the Cbc run established (classify), and the
// final incumbent's adoption.

#include <gtest/gtest.h>

#include "optimize/mip/cbc_run.hpp"
#include "mip_parts.hpp"

namespace dodeca::optimize {
namespace {

MipResult found(double value, double model_value) {
  MipResult r;
  r.found = true;
  r.score.value = value;
  r.model_value = model_value;
  return r;
}

TEST(MipCbcRun, ProvenAndAgreeingIsOptimal) {
  mip::CbcOutcome run;
  run.ran = run.proven = true;
  run.best_x = {0.0};
  run.has_bound = true;
  run.bound = 2.0;
  MipResult r = found(2.0, 2.0);
  mip::classify(run, "", 1e-10, r);
  EXPECT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_TRUE(r.has_bound);
  EXPECT_DOUBLE_EQ(r.bound, 2.0);
  EXPECT_DOUBLE_EQ(r.gap, 0.0);
  // The exact value below the model's: finished but not optimal, with the gap.
  MipResult low = found(1.5, 2.0);
  mip::classify(run, "", 1e-10, low);
  EXPECT_EQ(low.status, SolveStatus::kFeasible);
  EXPECT_NEAR(low.gap, (2.0 - 1.5) / 1.5, 1e-15);
  // A failed structural re-check keeps it from optimal and is appended to the message.
  MipResult bent = found(2.0, 2.0);
  mip::classify(run, "; the note", 1e-10, bent);
  EXPECT_EQ(bent.status, SolveStatus::kFeasible);
  EXPECT_EQ(bent.message, "Cbc finished; the exact value of its incumbent is below the model bound by the gap; the note");
}

TEST(MipCbcRun, InfeasibleAndLimits) {
  mip::CbcOutcome run;
  run.ran = run.infeasible = true;
  MipResult r;
  mip::classify(run, "", 1e-10, r);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_EQ(r.message, "the model is infeasible: no configuration satisfies the constraints");
  // With the model's site count known, the message says the proof is for those sites.
  MipResult on_sites;
  on_sites.sites = 13;
  mip::classify(run, "", 1e-10, on_sites);
  EXPECT_EQ(on_sites.message,
            "the model is infeasible: no configuration on its 13 sites satisfies the constraints (a proof for these "
            "sites only: more sites may admit one)");
  // Proven but without an incumbent: infeasible too.
  mip::CbcOutcome empty;
  empty.ran = empty.proven = true;
  MipResult e;
  mip::classify(empty, "", 1e-10, e);
  EXPECT_EQ(e.status, SolveStatus::kInfeasible);
  // Time ran out: with nothing found the root bound is still reported; with an incumbent, the
  // bound is never below its exact value.
  mip::CbcOutcome limit;
  limit.has_bound = true;
  limit.bound = 3.0;
  MipResult none;
  mip::classify(limit, "", 1e-10, none);
  EXPECT_EQ(none.status, SolveStatus::kLimit);
  EXPECT_EQ(none.message, "time limit reached before any configuration was found");
  EXPECT_DOUBLE_EQ(none.bound, 3.0);
  MipResult some = found(3.5, 3.5);
  mip::classify(limit, "", 1e-10, some);
  EXPECT_EQ(some.status, SolveStatus::kLimit);
  EXPECT_DOUBLE_EQ(some.bound, 3.5);
  EXPECT_DOUBLE_EQ(some.gap, 0.0);
  // Stopped at the node limit: the message says which limit.
  limit.node_limited = true;
  MipResult at_nodes = found(3.5, 3.5);
  mip::classify(limit, "", 1e-10, at_nodes);
  EXPECT_EQ(at_nodes.status, SolveStatus::kLimit);
  EXPECT_EQ(at_nodes.message, "node limit reached: best configuration found, gap to the bound reported");
  MipResult none_at_nodes;
  mip::classify(limit, "", 1e-10, none_at_nodes);
  EXPECT_EQ(none_at_nodes.message, "node limit reached before any configuration was found");
}

TEST(MipCbcRun, FinalIncumbentIsDecodedAndRescored) {
  // The quadrotor's point in the rhombus model is adopted with its exact score and model value.
  MipOptions o = mip_test::four_dof(mip_test::rhombus(), 4);
  o.fixed_positions = true;
  const mip::Model m = mip_test::model_of(o);
  const auto quad = mip_test::quadrotor_modules();
  std::vector<double> x = mip_test::placement_point(m, quad);
  x[static_cast<std::size_t>(m.L.r)] = 0.75;
  MipResult r;
  mip::adopt_final_incumbent(m, x, o, ModuleParams{}, r);
  ASSERT_TRUE(r.found);
  EXPECT_DOUBLE_EQ(r.model_value, 0.75);
  EXPECT_EQ(r.best.size(), quad.size());
  const Score s = score(quad, ModuleParams{}, Objective::kTorque, o.constraints);
  EXPECT_NEAR(r.score.value, s.value, 1e-12 * s.value);
  for (const auto& b : r.best)
    EXPECT_NE(std::find_if(quad.begin(), quad.end(), [&](const ModuleSpec& q) {
                return q.lattice == b.lattice && q.rotor == b.rotor && q.spin == b.spin;
              }), quad.end());
}

}  // namespace
}  // namespace dodeca::optimize
