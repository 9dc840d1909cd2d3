#include "dodeca/sim/allocation_bridge.hpp"

#include "dodeca/allocation/problem.hpp"
#include "dodeca/allocation/realtime.hpp"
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
                      r.solver_status,
                      r.status, r.solver_status);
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

namespace {

/// Relative command error above which a WLS solution counts as saturated (the solver's own
/// γ = 1e6 leaves O(1e-6) relative error on attainable commands).
constexpr double kWlsSaturation = 1e-4;

/// Adapts allocation::SequentialAllocator / WlsAllocator to the simulator's interface; C and u^h
/// of the wrapped allocator stay available for the authority computation of the tuning.
class LibraryAllocator final : public Allocator {
 public:
  LibraryAllocator(RealtimeAllocator kind, std::unique_ptr<Allocator> base, const ActuationMatrix& M, const Wrench& t_h,
                   double u_min, double u_max)
      : kind_(kind), base_(std::move(base)), M_(M) {
    if (kind_ == RealtimeAllocator::kSequential)
      seq_ = std::make_unique<allocation::SequentialAllocator>(base_->matrix(), base_->hover_input(), t_h, u_min, u_max);
    else
      wls_ = std::make_unique<allocation::WlsAllocator>(M, base_->hover_input(), u_min, u_max);
  }
  AllocationFlags allocate(const Wrench& t, VectorX& u) override {
    AllocationFlags f;
    if (seq_) {
      seq_->allocate(t, u);
      double lam = 1.0;
      for (double s : seq_->scales()) lam = std::min(lam, s);
      f.torque_scale = lam;
      f.saturated = lam < 1.0;
    } else {
      wls_->allocate(t, u);
      got_.noalias() = M_ * u;
      const double err = (got_ - t).norm() / std::max(t.norm(), 1.0);
      f.saturated = err > kWlsSaturation;
    }
    return f;
  }
  [[nodiscard]] const AllocationMatrix& matrix() const override { return base_->matrix(); }
  [[nodiscard]] const VectorX& hover_input() const override { return base_->hover_input(); }
  [[nodiscard]] std::string name() const override { return std::string(to_string(kind_)) + "(" + base_->name() + ")"; }

 private:
  RealtimeAllocator kind_;
  std::unique_ptr<Allocator> base_;
  ActuationMatrix M_;
  std::unique_ptr<allocation::SequentialAllocator> seq_;
  std::unique_ptr<allocation::WlsAllocator> wls_;
  Wrench got_;
};

}  // namespace

const char* to_string(RealtimeAllocator k) noexcept {
  switch (k) {
    case RealtimeAllocator::kMatrix: return "matrix";
    case RealtimeAllocator::kSequential: return "sequential";
    case RealtimeAllocator::kWls: return "wls";
  }
  return "matrix";
}

RealtimeAllocator realtime_allocator_from_string(const std::string& s) {
  for (RealtimeAllocator k : {RealtimeAllocator::kMatrix, RealtimeAllocator::kSequential, RealtimeAllocator::kWls})
    if (s == to_string(k)) return k;
  throw InputError("--allocator: unknown allocator '" + s + "' (expected matrix, sequential or wls)");
}

AllocatorFactory realtime_allocator_factory(RealtimeAllocator kind, AllocatorFactory base) {
  if (!base)
    base = [](const ActuationMatrix& M, const Wrench& t_h, double lo, double hi, const VectorX& u_h) {
      return make_pinv_allocator(M, t_h, lo, hi, u_h);
    };
  if (kind == RealtimeAllocator::kMatrix) return base;
  return [kind, base](const ActuationMatrix& M, const Wrench& t_h, double lo, double hi,
                      const VectorX& u_h) -> std::unique_ptr<Allocator> {
    return std::make_unique<LibraryAllocator>(kind, base(M, t_h, lo, hi, u_h), M, t_h, lo, hi);
  };
}

}  // namespace dodeca::sim
