#pragma once
/// @file Real-time allocators for a command t (Section III.D and beyond): for a 1 kHz loop.
///
/// All three are constructed once (they copy the data and size every workspace), then
/// `allocate(t, u)` performs no heap allocation. Conventions as in problem.hpp:
/// the hover point (t^h, u^h) is exact and u stays in [u_min, u_max].
///   - MatrixAllocator: u = u^h + λ C (t − t^h) with the largest λ ∈ [0, 1] that keeps u in the box
///     (the matrix method with a-posteriori scaling, Section III.A).
///   - SequentialAllocator: the command deviation is split into prioritised axis groups (default
///     {τx, τy}, {f_z}, {τz}, {f_x, f_y}); each group is added with its own largest feasible scale.
///   - WlsAllocator: box-constrained weighted least squares
///       minimise ‖W_v (M_tt u − t)‖² + γ⁻¹ ‖u − u^h‖²   s.t. u_min ≤ u ≤ u_max
///     solved exactly (finite termination) by a primal active-set method (Härkegård 2002).
/// None of them throws from allocate(); constructors throw InputError for wrong sizes.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "dodeca/allocation/problem.hpp"
#include "dodeca/status.hpp"

namespace dodeca::allocation {

namespace detail {
/// Largest λ ∈ [0, 1] with lo ≤ u + λ d ≤ hi, given lo ≤ u ≤ hi.
inline double max_feasible_step(const VectorX& u, const VectorX& d, double lo, double hi) {
  double lam = 1.0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    if (d(i) > 0.0) lam = std::min(lam, (hi - u(i)) / d(i));
    else if (d(i) < 0.0) lam = std::min(lam, (lo - u(i)) / d(i));
  }
  return std::max(0.0, lam);
}
}  // namespace detail

/// The matrix method with a-posteriori scaling.
class MatrixAllocator {
 public:
  /// @throws InputError if C is not n × 6 with n = u_h.size().
  MatrixAllocator(const AllocationMatrix& C, const VectorX& u_h, const Wrench& t_h, double u_min, double u_max)
      : C_(C), u_h_(u_h), t_h_(t_h), u_min_(u_min), u_max_(u_max), d_(u_h.size()) {
    if (C.rows() != u_h.size()) throw InputError("MatrixAllocator: C rows must equal hover_input size");
  }
  /// Writes u (size n, preallocated by the caller) and returns the scale λ applied (1 = exact).
  double allocate(const Wrench& t, VectorX& u) {
    d_.noalias() = C_ * (t - t_h_);
    const double lam = detail::max_feasible_step(u_h_, d_, u_min_, u_max_);
    u = u_h_ + lam * d_;
    return lam;
  }
  [[nodiscard]] int size() const noexcept { return static_cast<int>(u_h_.size()); }

 private:
  AllocationMatrix C_;
  VectorX u_h_;
  Wrench t_h_;
  double u_min_, u_max_;
  VectorX d_;
};

/// Sequential desaturation over prioritised axis groups.
class SequentialAllocator {
 public:
  /// A group of actuation axes (kFx … kTz) allocated together.
  using Group = std::vector<int>;
  /// Default priorities: roll/pitch torques, collective thrust, yaw torque, lateral forces.
  static std::vector<Group> default_groups() { return {{kTx, kTy}, {kFz}, {kTz}, {kFx, kFy}}; }

  /// @throws InputError for wrong sizes or a group axis outside 0…5.
  SequentialAllocator(const AllocationMatrix& C, const VectorX& u_h, const Wrench& t_h, double u_min, double u_max,
                      std::vector<Group> groups = default_groups())
      : C_(C), u_h_(u_h), t_h_(t_h), u_min_(u_min), u_max_(u_max), groups_(std::move(groups)), d_(u_h.size()) {
    if (C.rows() != u_h.size()) throw InputError("SequentialAllocator: C rows must equal hover_input size");
    for (const auto& g : groups_)
      for (int a : g)
        if (a < 0 || a > 5) throw InputError("SequentialAllocator: group axis must be in 0..5, got " + std::to_string(a));
    scales_.assign(groups_.size(), 0.0);
  }
  /// Writes u; returns the scale of the last group (scales() has all of them).
  double allocate(const Wrench& t, VectorX& u) {
    u = u_h_;
    const Wrench dt = t - t_h_;
    double lam = 1.0;
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      d_.setZero();
      for (int a : groups_[g]) d_.noalias() += C_.col(a) * dt(a);
      lam = detail::max_feasible_step(u, d_, u_min_, u_max_);
      u.noalias() += lam * d_;
      scales_[g] = lam;
    }
    return lam;
  }
  [[nodiscard]] const std::vector<double>& scales() const noexcept { return scales_; }

 private:
  AllocationMatrix C_;
  VectorX u_h_;
  Wrench t_h_;
  double u_min_, u_max_;
  std::vector<Group> groups_;
  VectorX d_;
  std::vector<double> scales_;
};

/// Options of WlsAllocator.
struct WlsOptions {
  Wrench axis_weights = Wrench::Ones();  ///< W_v diagonal (applied after scaling t by 1/σ_max(M_tt))
  /// γ: weight of the command error relative to ‖u − u^h‖² (both dimensionless after scaling).
  /// Large γ makes the solution exact whenever t is attainable in the box, to O(1/γ).
  double gamma = 1e6;
  int max_iterations = 100;  ///< active-set iterations (≥ n + 1 suffices in practice)
};

/// Box-constrained weighted least squares by a primal active-set method.
class WlsAllocator {
 public:
  /// @throws InputError for wrong sizes or non-positive gamma.
  WlsAllocator(const ActuationMatrix& M_tt, const VectorX& u_h, double u_min, double u_max, const WlsOptions& o = {})
      : n_(static_cast<int>(M_tt.cols())), u_h_(u_h), u_min_(u_min), u_max_(u_max), opt_(o) {
    if (u_h.size() != n_) throw InputError("WlsAllocator: hover_input size must equal the number of modules");
    if (!(o.gamma > 0.0)) throw InputError("WlsAllocator: gamma must be > 0");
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

}  // namespace dodeca::allocation
