#pragma once
// Test oracle: the dense primal active-set WLS that WlsAllocator replaced (same objective, same
// working-set rules, an n × n Cholesky factorisation per iteration).
#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <vector>

#include "dodeca/allocation/realtime.hpp"

namespace dodeca::allocation::testing {

/// The dense active-set WLS (an n × n Cholesky per iteration, cold start at u^h with the
/// previous working set): the oracle the incremental WlsAllocator is compared with.
class DenseWlsReference {
 public:
  /// @throws InputError for wrong sizes or non-positive gamma.
  DenseWlsReference(const ActuationMatrix& M_tt, const VectorX& u_h, double u_min, double u_max, const WlsOptions& o = {})
      : n_(static_cast<int>(M_tt.cols())), u_h_(u_h), u_min_(u_min), u_max_(u_max), opt_(o) {
    if (u_h.size() != n_) throw InputError("DenseWlsReference: hover_input size must equal the number of modules");
    if (!(o.gamma > 0.0)) throw InputError("DenseWlsReference: gamma must be > 0");
    const double sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(M_tt).singularValues()(0);
    WvM_ = o.axis_weights.asDiagonal() * (M_tt / sigma);
    wv_ = o.axis_weights / sigma;
    Hfull_ = o.gamma * WvM_.transpose() * WvM_ + Eigen::MatrixXd::Identity(n_, n_);
    Hred_.resize(n_, n_);
    llt_ = Eigen::LLT<Eigen::MatrixXd>(n_);
    g_.resize(n_);
    f_.resize(n_);
    p_.resize(n_);
    rhs_.resize(n_);
    state_.assign(static_cast<std::size_t>(n_), 0);
  }

  /// Writes u (size n) for command t; returns the number of active-set iterations. Starts from
  /// the previous solution's active set (warm start), which is what a control loop wants.
  int allocate(const Wrench& t, VectorX& u) {
    // q(u) = ½ uᵀ H u − fᵀ u with H = γ (W_v M)ᵀ(W_v M) + I, f = γ (W_v M)ᵀ W_v t + u^h.
    tv_ = wv_.cwiseProduct(t);
    f_.noalias() = opt_.gamma * WvM_.transpose() * tv_;
    f_ += u_h_;
    // Feasible start: u^h with the warm-start active set applied.
    u = u_h_;
    for (int i = 0; i < n_; ++i) {
      if (state_[static_cast<std::size_t>(i)] < 0) u(i) = u_min_;
      if (state_[static_cast<std::size_t>(i)] > 0) u(i) = u_max_;
    }
    int it = 0;
    for (; it < opt_.max_iterations; ++it) {
      g_.noalias() = Hfull_ * u;
      g_ -= f_;  // gradient
      // Newton step on the free variables: H_FF p_F = −g_F, p_W = 0 (embedded in n × n).
      Hred_ = Hfull_;
      for (int i = 0; i < n_; ++i) {
        if (state_[static_cast<std::size_t>(i)] != 0) {
          Hred_.row(i).setZero();
          Hred_.col(i).setZero();
          Hred_(i, i) = 1.0;
          rhs_(i) = 0.0;
        } else {
          rhs_(i) = -g_(i);
        }
      }
      llt_.compute(Hred_);
      p_ = llt_.solve(rhs_);
      if (p_.cwiseAbs().maxCoeff() <= kStepTol * (1.0 + u.cwiseAbs().maxCoeff())) {
        // Stationary on the working set: check multipliers of the active bounds.
        int worst = -1;
        double worst_val = 0.0;
        for (int i = 0; i < n_; ++i) {
          const int s = state_[static_cast<std::size_t>(i)];
          if (s == 0) continue;
          const double lambda = (s < 0) ? g_(i) : -g_(i);  // ≥ 0 at a KKT point
          if (lambda < worst_val) {
            worst_val = lambda;
            worst = i;
          }
        }
        if (worst < 0) return it + 1;
        state_[static_cast<std::size_t>(worst)] = 0;
        continue;
      }
      // Largest step ≤ 1 inside the box; add the blocking bound to the working set.
      double alpha = 1.0;
      int block = -1;
      for (int i = 0; i < n_; ++i) {
        if (state_[static_cast<std::size_t>(i)] != 0) continue;
        if (p_(i) > 0.0 && u(i) + p_(i) > u_max_) {
          const double a = (u_max_ - u(i)) / p_(i);
          if (a < alpha) { alpha = a; block = i; }
        } else if (p_(i) < 0.0 && u(i) + p_(i) < u_min_) {
          const double a = (u_min_ - u(i)) / p_(i);
          if (a < alpha) { alpha = a; block = i; }
        }
      }
      u.noalias() += alpha * p_;
      if (block >= 0) {
        u(block) = p_(block) > 0.0 ? u_max_ : u_min_;
        state_[static_cast<std::size_t>(block)] = p_(block) > 0.0 ? 1 : -1;
      }
    }
    return it;
  }
  [[nodiscard]] int size() const noexcept { return n_; }

 private:
  static constexpr double kStepTol = 1e-12;  ///< relative step length at which the working set is stationary
  int n_;
  VectorX u_h_;
  double u_min_, u_max_;
  WlsOptions opt_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> WvM_;
  Wrench wv_, tv_;
  Eigen::MatrixXd Hfull_, Hred_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  VectorX g_, f_, p_, rhs_;
  std::vector<int> state_;  ///< −1 at u_min, +1 at u_max, 0 free
};

}  // namespace dodeca::allocation::testing
