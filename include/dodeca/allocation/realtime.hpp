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
  /// A bound leaves the working set when its multiplier is below −dual_tolerance · (1 + |gradient
  /// terms|) (relative, so that round-off cannot make the method cycle).
  double dual_tolerance = 1e-10;
};

/// Box-constrained weighted least squares by a primal active-set method (Härkegård 2002) whose
/// subproblems cost O(6 n), not O(n³).
///
/// Method. With A = W_v M_tt / σ (6 × n), t̃ = W_v t / σ and the working set W of inputs held at a
/// bound (the others free, F), the subproblem minimiser is (Woodbury identity)
///   u_F = u^h_F + A_Fᵀ z,   N z = t̃ − A ũ,   N = A_F A_Fᵀ + γ⁻¹ I₆,
/// with ũ = u^h on F and the bound values on W. N is a 6 × 6 Gram matrix: a change of the working
/// set is a rank-one update ± a_i a_iᵀ, after which N is refactorised (6 × 6 Cholesky). The
/// residual is A u − t̃ = −z/γ, so the gradient γ Aᵀ(A u − t̃) + u − u^h = −Aᵀ z + u − u^h gives
/// the bound multipliers without the cancellation of the large-γ terms. N is rebuilt from scratch
/// at every call (round-off of the updates never accumulates across calls), and each call starts
/// from the previous solution and working set (warm start), which is what a control loop wants.
class WlsAllocator {
 public:
  /// @throws InputError for wrong sizes, non-positive gamma or max_iterations.
  WlsAllocator(const ActuationMatrix& M_tt, const VectorX& u_h, double u_min, double u_max, const WlsOptions& o = {});

  /// Writes u (size n) for command t; returns the number of active-set iterations (max_iterations
  /// when it stopped there; 0 for a non-finite t, for which u = u^h). No heap allocation.
  int allocate(const Wrench& t, VectorX& u);
  [[nodiscard]] int size() const noexcept { return n_; }
  /// Working set of the last solution: −1 at u_min, +1 at u_max, 0 free.
  [[nodiscard]] const std::vector<int>& working_set() const noexcept { return state_; }
  /// Scaled matrix A = W_v M_tt / σ and scaled command t̃ = W_v t / σ of the objective (for checks).
  [[nodiscard]] const Eigen::Matrix<double, 6, Eigen::Dynamic>& scaled_matrix() const noexcept { return A_; }
  [[nodiscard]] Wrench scaled_command(const Wrench& t) const { return wv_.cwiseProduct(t); }

 private:
  /// N and d = Σ_W a_i (bound_i − u^h_i) from the working set.
  void rebuild();
  /// Moves input i to (s = ±1) or from (s = 0) a bound, updating N and d.
  void set_state(int i, int s);
  [[nodiscard]] double bound(int s) const noexcept { return s < 0 ? u_min_ : u_max_; }

  int n_;
  VectorX u_h_;
  double u_min_, u_max_;
  WlsOptions opt_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> A_, Af_;
  Wrench wv_ = Wrench::Zero(), Ah_ = Wrench::Zero(), d_ = Wrench::Zero();
  Matrix6 N_ = Matrix6::Zero();
  /// Factorised at construction: Eigen's default LLT leaves its ComputationInfo uninitialised, and
  /// copying or moving the allocator would read it (undefined behaviour, caught by UBSan).
  Eigen::LLT<Matrix6> llt_{Matrix6::Identity()};
  VectorX u_prev_, ubar_;
  std::vector<int> state_;  ///< −1 at u_min, +1 at u_max, 0 free
};

}  // namespace dodeca::allocation
