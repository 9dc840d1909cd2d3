// The root cut loop (Section V.F's outer approximation, refined before the branch and bound).
#include "root_cuts.hpp"

#include <CoinTime.hpp>

#include <algorithm>
#include <chrono>
#include <memory>

namespace dodeca::optimize::mip {

namespace {
/// Clp's primal simplex with a values pass (ClpSimplex::primal(1)): the re-solve after a cut pass.
/// Measured on the 12-module, 37-site model (20 341 rows): after the first 82 cuts the values
/// pass is optimal in 2.4 s (5 224 iterations); the dual simplex (Osi's resolve with the dual
/// hint, or ClpSimplex::dual) was not optimal after 60 s and ~100 000 iterations. Cbc's own root
/// cut loop re-solves that way and did not finish one pass in 600 s.
constexpr int kValuesPass = 1;
}  // namespace

RootCutLoop refine_root(OsiClpSolverInterface& solver, ConeCuts& cuts, int max_passes, Clock::time_point deadline,
                        const std::function<bool()>& stop, const std::function<void(double)>& report) {
  RootCutLoop r;
  if (!solver.isProvenOptimal()) return r;
  r.bound = -solver.getObjValue();  // the model minimises −r
  ClpSimplex* clp = solver.getModelPtr();
  clp->setLogLevel(0);  // ClpSimplex::primal prints to stdout otherwise (the --json stream)
  for (int pass = 0; pass < max_passes; ++pass) {
    if (Clock::now() >= deadline || (stop && stop())) break;
    OsiCuts cs;
    cuts.cuts_at(solver.getColSolution(), cs);
    if (cs.sizeRowCuts() == 0) {
      r.converged = true;
      break;
    }
    solver.applyCuts(cs);
    r.cuts += cs.sizeRowCuts();
    const double seconds_left = std::chrono::duration<double>(deadline - Clock::now()).count();
    clp->setMaximumWallSeconds(CoinWallclockTime() + std::max(0.0, seconds_left));
    const auto started = Clock::now();
    clp->primal(kValuesPass);
    r.longest_pass_seconds =
        std::max(r.longest_pass_seconds, std::chrono::duration<double>(Clock::now() - started).count());
    if (!solver.isProvenOptimal()) {
      r.lp_failed = true;
      break;
    }
    ++r.passes;
    r.bound = std::min(r.bound, -solver.getObjValue());
    if (report) report(r.bound);
  }
  // The passes ran Clp directly, past OsiClp's own copy of the basis: make that copy the refined
  // LP's, so that Cbc (which copies the solver) starts from the same state as Clp.
  std::unique_ptr<CoinWarmStart> basis(solver.getWarmStart());
  solver.setWarmStart(basis.get());
  return r;
}

}  // namespace dodeca::optimize::mip
