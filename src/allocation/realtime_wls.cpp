// WlsAllocator: primal active-set box-constrained WLS with a 6 × 6 Woodbury subproblem
// (realtime.hpp has the derivation).
#include <Eigen/SVD>

#include "dodeca/allocation/realtime.hpp"

namespace dodeca::allocation {

WlsAllocator::WlsAllocator(const ActuationMatrix& M_tt, const VectorX& u_h, double u_min, double u_max,
                           const WlsOptions& o)
    : n_(static_cast<int>(M_tt.cols())), u_h_(u_h), u_min_(u_min), u_max_(u_max), opt_(o) {
  if (u_h.size() != n_) throw InputError("WlsAllocator: hover_input size must equal the number of modules");
  if (!(o.gamma > 0.0)) throw InputError("WlsAllocator: gamma must be > 0");
  if (o.max_iterations < 1) throw InputError("WlsAllocator: max_iterations must be >= 1");
  if (!(o.dual_tolerance >= 0.0)) throw InputError("WlsAllocator: dual_tolerance must be >= 0");
  if (!(u_max > u_min)) throw InputError("WlsAllocator: u_max must exceed u_min");
  const double sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(M_tt).singularValues()(0);
  A_ = o.axis_weights.asDiagonal() * (M_tt / sigma);
  Af_ = A_;
  wv_ = o.axis_weights / sigma;
  Ah_.noalias() = A_ * u_h_;
  u_prev_ = u_h_;
  ubar_ = u_h_;
  state_.assign(static_cast<std::size_t>(n_), 0);
  rebuild();
}

void WlsAllocator::rebuild() {
  d_.setZero();
  for (int i = 0; i < n_; ++i) {
    const int s = state_[static_cast<std::size_t>(i)];
    if (s == 0) {
      Af_.col(i) = A_.col(i);
    } else {
      Af_.col(i).setZero();
      d_.noalias() += A_.col(i) * (bound(s) - u_h_(i));
    }
  }
  N_.noalias() = Af_ * Af_.transpose();
  N_.diagonal().array() += 1.0 / opt_.gamma;
}

void WlsAllocator::set_state(int i, int s) {
  const int old = state_[static_cast<std::size_t>(i)];
  if (old == s) return;
  const auto a = A_.col(i);
  if (old == 0) {
    N_.noalias() -= a * a.transpose();
  } else {
    d_.noalias() -= a * (bound(old) - u_h_(i));
  }
  if (s == 0) {
    N_.noalias() += a * a.transpose();
  } else {
    d_.noalias() += a * (bound(s) - u_h_(i));
  }
  state_[static_cast<std::size_t>(i)] = s;
}

int WlsAllocator::allocate(const Wrench& t, VectorX& u) {
  if (!t.allFinite()) {
    u = u_h_;
    return 0;
  }
  const Wrench tv = wv_.cwiseProduct(t);
  rebuild();
  u = u_prev_;  // feasible and consistent with the working set (u^h before the first call)
  int it = 0;
  for (; it < opt_.max_iterations; ++it) {
    llt_.compute(N_);
    const Wrench z = llt_.solve(tv - Ah_ - d_);
    // Subproblem minimiser on the free inputs and the largest step towards it inside the box.
    double alpha = 1.0;
    int block = -1;
    for (int i = 0; i < n_; ++i) {
      if (state_[static_cast<std::size_t>(i)] != 0) continue;
      const double target = u_h_(i) + A_.col(i).dot(z);
      ubar_(i) = target;
      const double p = target - u(i);
      if (p > 0.0 && target > u_max_) {
        const double a = (u_max_ - u(i)) / p;
        if (a < alpha) { alpha = a; block = i; }
      } else if (p < 0.0 && target < u_min_) {
        const double a = (u_min_ - u(i)) / p;
        if (a < alpha) { alpha = a; block = i; }
      }
    }
    if (block >= 0) {
      for (int i = 0; i < n_; ++i)
        if (state_[static_cast<std::size_t>(i)] == 0) u(i) += alpha * (ubar_(i) - u(i));
      const int s = ubar_(block) > u_max_ ? 1 : -1;
      u(block) = bound(s);
      set_state(block, s);
      continue;
    }
    // Stationary on the working set: the most negative bound multiplier leaves it.
    int worst = -1;
    double worst_val = 0.0;
    for (int i = 0; i < n_; ++i) {
      const int s = state_[static_cast<std::size_t>(i)];
      if (s == 0) {
        u(i) = ubar_(i);
        continue;
      }
      const double az = A_.col(i).dot(z);
      const double g = -az + u(i) - u_h_(i);        // gradient of ½(γ‖A u − t̃‖² + ‖u − u^h‖²)
      const double lambda = s < 0 ? g : -g;          // ≥ 0 at a KKT point
      const double tol = opt_.dual_tolerance * (1.0 + std::abs(az) + std::abs(u(i) - u_h_(i)));
      if (lambda < -tol && lambda < worst_val) {
        worst_val = lambda;
        worst = i;
      }
    }
    if (worst < 0) {
      ++it;
      break;
    }
    set_state(worst, 0);
  }
  u_prev_ = u;
  return it;
}

}  // namespace dodeca::allocation
