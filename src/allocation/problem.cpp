#include "dodeca/allocation/problem.hpp"

#include <cmath>
#include <sstream>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::allocation {

std::optional<PrepareError> try_prepare(const AllocationProblem& in, PreparedProblem& p, RangeBasis basis) {
  auto input_error = [](std::string m) { return PrepareError{false, std::move(m)}; };
  const auto n = in.M_tt.cols();
  if (n == 0) return input_error("actuation matrix: has no columns (no modules)");
  if (!in.M_tt.allFinite()) return input_error("actuation matrix: contains a non-finite entry");
  if (!in.t_h.allFinite()) return input_error("hover wrench: contains a non-finite entry");
  if (!std::isfinite(in.u_min) || !std::isfinite(in.u_max) || !(in.u_min < in.u_max)) {
    std::ostringstream m;
    m << "module.u_min/u_max: need finite u_min < u_max, got u_min = " << in.u_min << ", u_max = " << in.u_max;
    return input_error(m.str());
  }
  p.M_tt = in.M_tt;
  p.t_h = in.t_h;
  p.u_min = in.u_min;
  p.u_max = in.u_max;
  // One decomposition for K, σ_max and M_tt⁺.
  AllocationMatrix pinv;  // M_tt⁺ of the SVD route (the Cholesky route applies it without forming it)
  std::optional<dynamics::FullRankGram> gram;
  if (basis == RangeBasis::kAnyWhenFullRank) gram = dynamics::full_rank_gram(in.M_tt);
  if (gram) {
    p.K = Matrix6::Identity();
    p.rank = 6;
    p.H = Matrix6::Identity();
    p.sigma_max = std::sqrt(gram->trace);
    p.range_gram_inverse = gram->inverse;
  } else {
    dynamics::RangeDecomposition svd = dynamics::range_decomposition(in.M_tt);
    p.K = std::move(svd.K);
    p.rank = svd.rank;
    p.H = p.K.lazyProduct(p.K.transpose());
    p.sigma_max = svd.singular_values(0);
    pinv = std::move(svd.pinv);
  }
  const double scale = std::max(in.t_h.norm(), p.sigma_max * std::max(std::abs(in.u_min), std::abs(in.u_max)));
  const double tol_abs = tol::kLpFeasibility * std::max(scale, 1.0);
  if ((in.t_h - p.H * in.t_h).norm() > tol_abs) {
    return PrepareError{true, "hover wrench t^h is not in range(M_tt): the configuration cannot hover (DOF " +
                                  std::to_string(p.rank) + ")"};
  }
  const bool given = in.u_h.has_value();
  if (given) {
    if (in.u_h->size() != n) {
      return input_error("hover_input: expected " + std::to_string(n) + " entries (one per module), got " +
                         std::to_string(in.u_h->size()));
    }
    if (!in.u_h->allFinite()) return input_error("hover_input: contains a non-finite entry");
    const double res = (in.M_tt * *in.u_h - in.t_h).norm();
    if (res > tol_abs) {
      std::ostringstream m;
      m << "hover_input: M_tt u^h must equal t^h, residual ‖M_tt u^h − t^h‖ = " << res << " > " << tol_abs;
      return input_error(m.str());
    }
    p.u_h = *in.u_h;
  } else {
    p.u_h = gram ? dynamics::min_norm_solution(in.M_tt, *gram, in.t_h) : VectorX(pinv * in.t_h);
  }
  p.margin.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    p.margin(j) = std::min(in.u_max - p.u_h(j), p.u_h(j) - in.u_min);
    if (!(p.margin(j) > min_hover_margin(in.u_min, in.u_max))) {
      std::ostringstream m;
      m << "hover_input[" << j << "] = " << p.u_h(j) << " is on or outside the input box [" << in.u_min << ", "
        << in.u_max << "]: Programs III.2-III.4 need u^h strictly inside";
      if (given) return input_error(m.str());
      m << " (u^h = M_tt+ t^h by default; the vehicle cannot hover with it — try --hover-input)";
      return PrepareError{true, m.str()};
    }
  }
  return std::nullopt;
}

PreparedProblem prepare(const AllocationProblem& in, RangeBasis basis) {
  PreparedProblem p;
  if (const std::optional<PrepareError> e = try_prepare(in, p, basis)) {
    if (e->infeasible) throw InfeasibleError(e->message);
    throw InputError(e->message);
  }
  return p;
}

}  // namespace dodeca::allocation
