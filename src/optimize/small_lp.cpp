#include "small_lp.hpp"

#include <algorithm>
#include <cmath>

namespace dodeca::optimize::detail {

namespace {

/// Entries below this (relative to the largest of A and b) are zero for pivoting and pricing.
constexpr double kRelativeZero = 1e-10;

/// The tableau [B⁻¹A | B⁻¹ (artificials) | B⁻¹b] of the row-signed system, its reduced costs and basis.
struct Tableau {
  // m × (N + m + 1), row-major: a pivot is a sequence of row operations.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> t;
  Eigen::VectorXd d;      // N + m + 1: reduced costs, last entry −(objective)
  std::vector<int> basis;
  int m = 0, N = 0;
  double zero = 0.0;      // absolute pivot / pricing tolerance

  [[nodiscard]] int rhs() const { return N + m; }

  void pivot(int r, int j) {
    t.row(r) /= t(r, j);
    for (int i = 0; i < m; ++i)
      if (i != r && t(i, j) != 0.0) t.row(i) -= t(i, j) * t.row(r);
    if (d(j) != 0.0) d -= d(j) * t.row(r).transpose();
    t(r, j) = 1.0;
    basis[static_cast<std::size_t>(r)] = j;
  }

  /// Reduced costs of `cost` (length N + m) for the current basis.
  void price(const Eigen::VectorXd& cost) {
    d.head(N + m) = cost;
    d(rhs()) = 0.0;
    for (int i = 0; i < m; ++i) {
      const double cb = cost(basis[static_cast<std::size_t>(i)]);
      if (cb != 0.0) d -= cb * t.row(i).transpose();
    }
  }

  /// Pivots until no column among the first `cols` has a negative reduced cost. Returns false on
  /// an unbounded column (`unbounded` set) or when `budget` runs out.
  bool optimise(int cols, int& budget, bool& unbounded) {
    while (true) {
      int j = -1;
      double best = -zero;
      for (int k = 0; k < cols; ++k)
        if (d(k) < best) {
          best = d(k);
          j = k;
        }
      if (j < 0) return true;
      if (budget-- <= 0) return false;
      int r = -1;
      double ratio = 0.0;
      for (int i = 0; i < m; ++i) {
        if (t(i, j) <= zero) continue;
        const double q = t(i, rhs()) / t(i, j);
        if (r < 0 || q < ratio - zero || (q <= ratio + zero && basis[static_cast<std::size_t>(i)] < basis[static_cast<std::size_t>(r)])) {
          r = i;
          ratio = q;
        }
      }
      if (r < 0) {
        unbounded = true;
        return false;
      }
      pivot(r, j);
    }
  }
};

}  // namespace

SmallLpResult solve_small_lp(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c,
                             int max_iterations) {
  SmallLpResult res;
  Tableau tb;
  tb.m = static_cast<int>(A.rows());
  tb.N = static_cast<int>(A.cols());
  const int m = tb.m, N = tb.N;
  const double scale = std::max({A.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff(), 1.0});
  tb.zero = kRelativeZero * scale;
  Eigen::VectorXd sign = Eigen::VectorXd::Ones(m);
  tb.t.setZero(m, N + m + 1);
  for (int i = 0; i < m; ++i) {
    if (b(i) < 0.0) sign(i) = -1.0;
    tb.t.row(i).head(N) = sign(i) * A.row(i);
    tb.t(i, N + i) = 1.0;
    tb.t(i, N + m) = sign(i) * b(i);
    tb.basis.push_back(N + i);
  }
  // Phase 1: min Σ artificials.
  Eigen::VectorXd cost1 = Eigen::VectorXd::Zero(N + m);
  cost1.tail(m).setOnes();
  tb.d.resize(N + m + 1);
  tb.price(cost1);
  int budget = max_iterations;
  bool unbounded = false;
  if (!tb.optimise(N, budget, unbounded)) return res;  // phase 1 is bounded: only the budget ends it here
  res.iterations = max_iterations - budget;
  const double infeasibility = -tb.d(tb.rhs());
  if (infeasibility > tb.zero * static_cast<double>(m)) {
    // y₁ = c_Bᵀ B⁻¹ = 1 − (reduced costs of the artificials), in the original row signs.
    res.y = (Eigen::VectorXd::Ones(m) - tb.d.segment(N, m)).cwiseProduct(sign);
    res.status = SmallLpResult::Status::kInfeasible;
    return res;
  }
  // Artificials left in the basis at zero leave it for any structural column with a pivot.
  for (int i = 0; i < m; ++i) {
    if (tb.basis[static_cast<std::size_t>(i)] < N) continue;
    for (int j = 0; j < N; ++j)
      if (std::abs(tb.t(i, j)) > tb.zero) {
        tb.pivot(i, j);
        break;
      }
  }
  // Phase 2: the artificials never enter again.
  Eigen::VectorXd cost2 = Eigen::VectorXd::Zero(N + m);
  cost2.head(N) = c;
  tb.price(cost2);
  if (!tb.optimise(N, budget, unbounded)) {
    if (unbounded) res.status = SmallLpResult::Status::kUnbounded;
    return res;
  }
  res.iterations = max_iterations - budget;
  res.x = Eigen::VectorXd::Zero(N);
  for (int i = 0; i < m; ++i)
    if (tb.basis[static_cast<std::size_t>(i)] < N) res.x(tb.basis[static_cast<std::size_t>(i)]) = tb.t(i, tb.rhs());
  // y = c_Bᵀ B⁻¹ = −(reduced costs of the artificials, whose cost is 0), in the original row signs.
  res.y = (-tb.d.segment(N, m)).cwiseProduct(sign);
  res.status = SmallLpResult::Status::kOptimal;
  return res;
}

}  // namespace dodeca::optimize::detail
