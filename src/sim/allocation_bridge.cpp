#include "dodeca/sim/allocation_bridge.hpp"

#include "dodeca/allocation/problem.hpp"
#include "dodeca/status.hpp"

namespace dodeca::sim {

AllocatorFactory method_allocator_factory(const Configuration& c, allocation::Method method,
                                          const allocation::AllocateOptions& options) {
  if (method == allocation::Method::kPinv) return {};
  allocation::AllocateOptions ao = options;
  ao.method = method;
  const allocation::PreparedProblem p = allocation::prepare(allocation::make_problem(c));
  const allocation::AllocationSummary s = allocation::allocate(p, ao);
  const auto& r = s.result;
  if (r.status == SolveStatus::kInfeasible)
    throw InfeasibleError(std::string("allocation ") + allocation::to_string(method) + ": infeasible (" +
                          r.solver_status + ")");
  if (r.status == SolveStatus::kLimit || r.status == SolveStatus::kFailure)
    throw SolverError(std::string("allocation ") + allocation::to_string(method) + ": " + r.solver + " status " +
                      r.solver_status);
  const ActuationMatrix M0 = p.M_tt;
  const AllocationMatrix C = r.C;
  const VectorX u_h = p.u_h;
  const std::string name = std::string(allocation::to_string(method)) + "+scaling";
  return [M0, C, u_h, name](const ActuationMatrix& M, const Wrench& t_h, double u_min, double u_max,
                            const VectorX& uh_new) -> std::unique_ptr<Allocator> {
    if (M.cols() == M0.cols() && M == M0)
      return std::make_unique<MatrixAllocator>(C, u_h, t_h, u_min, u_max, name);
    return make_pinv_allocator(M, t_h, u_min, u_max, uh_new);
  };
}

}  // namespace dodeca::sim
