#include "dodeca/sim/allocator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::sim {

MatrixAllocator::MatrixAllocator(AllocationMatrix C, VectorX u_h, Wrench t_h, double u_min, double u_max,
                                 std::string name)
    : C_(std::move(C)), u_h_(std::move(u_h)), t_h_(t_h), u_min_(u_min), u_max_(u_max), name_(std::move(name)) {
  if (C_.rows() == 0) throw InputError("allocator.C: has no rows (no rotors)");
  if (!C_.allFinite()) throw InputError("allocator.C: contains a non-finite entry");
  if (u_h_.size() != C_.rows())
    throw InputError("allocator.u_h: expected " + std::to_string(C_.rows()) + " entries, got " +
                     std::to_string(u_h_.size()));
  if (!(u_max_ > u_min_)) throw InputError("allocator.u_max: must exceed u_min");
  // Rows of rotors the allocation does not use (zero columns of M_tt, e.g. failed rotors) come
  // out of the SVD at round-off level; make them exact zeros so they never limit the scaling.
  const double row_max = C_.rowwise().norm().maxCoeff();
  for (Eigen::Index i = 0; i < C_.rows(); ++i)
    if (C_.row(i).norm() <= tol::kRankRelative * row_max) C_.row(i).setZero();
  base_.resize(C_.rows());
  delta_.resize(C_.rows());
}

AllocationFlags MatrixAllocator::allocate(const Wrench& t, VectorX& u) {
  AllocationFlags flags;
  // Thrust part: the vertical force only (the hover direction); the rest (torques and, for
  // 6DOF vehicles, lateral forces) is the part that gets scaled back (a-posteriori scaling).
  Wrench t_base = t_h_;
  t_base(kFz) = t(kFz);
  base_.noalias() = C_ * (t_base - t_h_);
  base_ += u_h_;
  delta_.noalias() = C_ * (t - t_base);
  double lambda = 1.0;
  const auto n = base_.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double b = std::clamp(base_(i), u_min_, u_max_);
    const double d = delta_(i);
    if (d > 0.0 && b + d > u_max_) lambda = std::min(lambda, (u_max_ - b) / d);
    if (d < 0.0 && b + d < u_min_) lambda = std::min(lambda, (u_min_ - b) / d);
  }
  lambda = std::max(lambda, 0.0);
  u = base_ + lambda * delta_;
  bool clipped = false;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (u(i) > u_max_) { u(i) = u_max_; clipped = true; }
    if (u(i) < u_min_) { u(i) = u_min_; clipped = true; }
  }
  flags.torque_scale = lambda;
  flags.saturated = clipped || lambda < 1.0;
  return flags;
}

std::unique_ptr<Allocator> make_pinv_allocator(const ActuationMatrix& M_tt, const Wrench& t_h, double u_min,
                                               double u_max, VectorX u_h) {
  AllocationMatrix C = dynamics::pseudo_inverse(M_tt);
  if (u_h.size() == 0) u_h = C * t_h;
  return std::make_unique<MatrixAllocator>(std::move(C), std::move(u_h), t_h, u_min, u_max);
}

namespace {

/// Dykstra's alternating projections between {u | M u = t^h} and the box [lo, hi]ⁿ, started at
/// `u`. Returns true when the affine residual falls below the tolerance.
bool dykstra(const ActuationMatrix& M, const AllocationMatrix& P, const Wrench& t_h, double lo, double hi,
             VectorX& u, const HoverSearchOptions& opt) {
  const double scale = std::max(t_h.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  const Eigen::Index n = u.size();
  VectorX p = VectorX::Zero(n), q = VectorX::Zero(n), y(n), x = u;
  for (int it = 0; it < opt.max_iterations; ++it) {
    const VectorX z = x + p;
    y = z - P * (M * z - t_h);
    p = z - y;
    const VectorX xb = (y + q).cwiseMax(lo).cwiseMin(hi);
    q = y + q - xb;
    x = xb;
    if ((M * x - t_h).cwiseAbs().maxCoeff() / scale < opt.tolerance) {
      u = x;
      return true;
    }
  }
  u = x;
  return false;
}

}  // namespace

bool find_feasible_hover(const ActuationMatrix& M, const Wrench& t_h, double u_min, double u_max, VectorX& u,
                         const HoverSearchOptions& opt) {
  const AllocationMatrix P = dynamics::pseudo_inverse(M);
  const double range = u_max - u_min;
  const VectorX u0 = P * t_h;
  // Largest common margin (Chebyshev-like centre of the hover set), by bisection over the
  // margin between margin_fraction and half the range.
  double lo = opt.margin_fraction, hi = 0.5;
  VectorX best = u0;
  if (!dykstra(M, P, t_h, u_min + lo * range, u_max - lo * range, best, opt)) {
    u = best;
    return false;
  }
  for (int k = 0; k < opt.margin_bisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    VectorX trial = u0;
    if (dykstra(M, P, t_h, u_min + mid * range, u_max - mid * range, trial, opt)) {
      lo = mid;
      best = trial;
    } else {
      hi = mid;
    }
  }
  u = best;
  return true;
}

}  // namespace dodeca::sim
