// Certified Lawson iteration for Programs III.2/III.3 (lawson.hpp has the method).
#include "dodeca/allocation/lawson.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/status.hpp"

namespace dodeca::allocation {

namespace {
/// Floor of the Lawson weights relative to the largest (keeps V⁻¹ finite).
constexpr double kWeightFloor = 1e-14;
/// Floor of warm-start weights relative to the largest: a module inactive in the neighbour may
/// be active here, and Lawson's multiplicative update can only grow a weight it has not zeroed.
constexpr double kWarmStartFloor = 1e-3;
/// Largest bound on the condition number of G = P V⁻¹ Pᵀ at which an iteration solves its
/// weighted least squares by the Cholesky factor of G (r × r) instead of the QR of (P V^{-1/2})ᵀ
/// (n × r). The bound cond(P)² · max_j w_j / min_j w_j (w_j = margin_j² / v_j) is rigorous; at
/// 1e8 the relative error of D is about 1e-8 before the correction onto P D = I_r, and since D
/// minimises a quadratic on that affine set the lower bound √(Σ v_j e_j²) moves by its square
/// (1e-16). Late iterations of a tight solve (weights spread towards kWeightFloor) take the QR.
constexpr double kNormalEquationsMaxCondition = 1e8;

/// r × r (r ≤ 6: the wrench dimension) without heap allocation, and r × n; R = r at compile time
/// for the 6-DOF vehicles (most of what the search scores), else Eigen::Dynamic.
template <int R>
using Small = Eigen::Matrix<double, R, R, 0, 6, 6>;
template <int R>
using Wide = Eigen::Matrix<double, R, Eigen::Dynamic, 0, 6, Eigen::Dynamic>;

/// The weighted least-squares solution Dᵀ (r × n) into X by the QR of P̃ᵀ = (P diag(√w))ᵀ = Q R:
/// P̃⁺ = Q R⁻ᵀ and D = diag(√w) P̃⁺, so Dᵀ = R⁻¹ Qᵀ diag(√w).
template <class WideMatrix>
void weighted_solution_qr(const WideMatrix& P, const VectorX& w, WideMatrix& X) {
  const Eigen::Index n = P.cols(), r = P.rows();
  const VectorX sq = w.cwiseSqrt();
  const MatrixX Pt = (P * sq.asDiagonal()).transpose();  // n × r
  const Eigen::HouseholderQR<MatrixX> qr(Pt);
  const MatrixX Qthin = qr.householderQ() * MatrixX::Identity(n, r);
  const MatrixX Rr = qr.matrixQR().topRows(r).triangularView<Eigen::Upper>();
  X = Rr.triangularView<Eigen::Upper>().solve(Qthin.transpose()) * sq.asDiagonal();
}

/// psd_pseudo_inverse(Q), kept for the last Q this thread asked for: the search scores every
/// candidate with the same Q, and its eigen solve costs as much as a Cholesky iteration.
const Matrix6& cached_psd_pseudo_inverse(const Matrix6& Q) {
  thread_local Matrix6 last_Q = Matrix6::Constant(std::numeric_limits<double>::quiet_NaN());
  thread_local Matrix6 last_Qp = Matrix6::Zero();
  if (!(Q.array() == last_Q.array()).all()) {
    last_Qp = psd_pseudo_inverse(Q, "Q");  // throws for an invalid Q, leaving the cache as it was
    last_Q = Q;
  }
  return last_Qp;
}

}  // namespace

std::string LawsonOptions::validate() const {
  // The stream only on failure: the search validates the options of every candidate it scores.
  if ((tolerance > 0.0 && std::isfinite(tolerance)) && max_iterations >= 1) return {};
  std::ostringstream m;
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) m << "lawson tolerance: must be finite and > 0, got " << tolerance;
  else m << "lawson max_iterations: must be >= 1, got " << max_iterations;
  return m.str();
}

namespace {

template <int R>
MinimaxResult lawson_iteration(const PreparedProblem& p, const Matrix6& Qp, const LawsonOptions& options,
                               const LawsonHint* hint) {
  using Small = allocation::Small<R>;
  using Wide = allocation::Wide<R>;
  // Program III.3 in the reduced form of programs.hpp: C = D Kᵀ, P D = I_r, cone j:
  // √(d_j W d_jᵀ) ≤ margin_j s. Lawson weights v_j; e_j = √(d_j W d_jᵀ) / margin_j. The
  // iteration works on X = Dᵀ (r × n), so that d_j is the contiguous column j of X.
  const int n = p.n(), r = p.rank;
  // Products of these small matrices are coefficient-based (lazyProduct): Eigen's blocked GEMM,
  // which it picks for dynamic sizes, costs more than the arithmetic at r ≤ 6.
  const Wide P = p.K.transpose().lazyProduct(p.M_tt);  // r × n, full row rank
  const Small W = p.K.transpose() * Qp * p.K;            // r × r PSD
  VectorX v = VectorX::Constant(n, 1.0 / n);
  if (hint && hint->weights.size() == n && hint->weights.allFinite() && hint->weights.minCoeff() >= 0.0 &&
      hint->weights.sum() > 0.0) {
    // Warm start, floored like the Lawson update so that every module keeps a positive weight.
    v = hint->weights / hint->weights.sum();
    const double vmax = v.maxCoeff();
    for (int j = 0; j < n; ++j) v(j) = std::max(v(j), kWarmStartFloor * vmax);
    v /= v.sum();
  }
  MinimaxResult best;
  best.radius = 0.0;
  best.upper = std::numeric_limits<double>::infinity();
  double lower_s = 0.0;
  // Minimum-norm correction onto P D = I_r: Dᵀ += (I − P D)ᵀ (P Pᵀ)⁻¹ P.
  const Small PPt = P.lazyProduct(P.transpose());
  const Small PPt_inv = p.range_gram_inverse.rows() == r && p.range_gram_inverse.cols() == r
                            ? Small(p.range_gram_inverse)
                            : Small(PPt.ldlt().solve(Small::Identity(r, r)));
  const Wide PPt_inv_P = PPt_inv.lazyProduct(P);
  // A bound on cond(P)² = cond(P Pᵀ) for the choice of solver of each iteration: λ_max ≤ trace and
  // 1/λ_min ≤ ‖(P Pᵀ)⁻¹‖_F, at most r^{3/2} times the true value and cheaper than its eigenvalues
  // (NaN for a singular P Pᵀ, which then takes the QR route).
  const double cond_P2 = PPt.trace() * PPt_inv.norm();
  const VectorX margin2 = p.margin.cwiseAbs2();
  VectorX w(n), e(n);
  Wide X(r, n), Pw(r, n), WX(r, n), best_X(r, n);
  Small G(r, r), E(r, r);
  for (int it = 0; it < options.max_iterations; ++it) {
    // D = V⁻¹ Pᵀ (P V⁻¹ Pᵀ)⁻¹ with V⁻¹ = diag(w), w_j = margin_j² / v_j: by the Cholesky factor of
    // G = P V⁻¹ Pᵀ while G is well conditioned, else stably by the QR of (P V^{-1/2})ᵀ; then
    // corrected onto P D = I_r.
    w = margin2.cwiseQuotient(v);
    bool solved = false;
    if (cond_P2 * (w.maxCoeff() / w.minCoeff()) <= kNormalEquationsMaxCondition) {
      Pw.noalias() = P * w.asDiagonal();
      G.noalias() = Pw.lazyProduct(P.transpose());
      const Eigen::LLT<Small> llt(G);
      if (llt.info() == Eigen::Success) {
        // Dᵀ = G⁻¹ P V⁻¹, through the r × r inverse (within the conditioning bound above its error
        // is that of the triangular solves).
        const Small Ginv = llt.solve(Small::Identity(r, r));
        X.noalias() = Ginv.lazyProduct(Pw);
        solved = true;
      }
    }
    if (!solved) {
      weighted_solution_qr(P, w, X);
      ++best.qr_iterations;
    }
    E.noalias() = -P.lazyProduct(X.transpose());
    E.diagonal().array() += 1.0;
    X.noalias() += E.transpose().lazyProduct(PPt_inv_P);
    WX.noalias() = W.lazyProduct(X);
    double sum = 0.0, emax = 0.0;
    for (int j = 0; j < n; ++j) {
      const double q = X.col(j).dot(WX.col(j));
      e(j) = std::sqrt(std::max(q, 0.0)) / p.margin(j);
      sum += v(j) * e(j) * e(j);
      emax = std::max(emax, e(j));
    }
    lower_s = std::max(lower_s, std::sqrt(sum));  // lower bound on s* (any weights)
    ++best.iterations;
    if (emax > 0.0 && 1.0 / emax > best.radius) {
      best.radius = 1.0 / emax;
      best_X = X;  // C = Dᵀ Kᵀ is formed once, at the end
    }
    if (lower_s > 0.0) best.upper = 1.0 / lower_s;
    if (emax == 0.0) {  // W = 0 on range: unbounded ellipse
      best.radius = std::numeric_limits<double>::infinity();
      best_X = X;
      best.converged = true;
      break;
    }
    if (n == r || best.upper - best.radius <= options.tolerance * best.upper) {
      best.converged = true;
      if (n == r) best.upper = best.radius;
      break;
    }
    if (hint && hint->stop_below > 0.0 && best.upper < hint->stop_below) {
      best.cut_off = true;
      break;
    }
    // Lawson update v_j ← v_j e_j / Σ v_k e_k, floored.
    double tot = 0.0;
    for (int j = 0; j < n; ++j) {
      v(j) *= e(j);
      tot += v(j);
    }
    const double vmax = v.maxCoeff() / tot;
    for (int j = 0; j < n; ++j) v(j) = std::max(v(j) / tot, kWeightFloor * vmax);
  }
  best.weights = v;
  if (best.radius > 0.0) best.C = best_X.transpose().lazyProduct(p.K.transpose());
  return best;
}

}  // namespace

MinimaxResult minimax_ellipse(const PreparedProblem& p, const Matrix6& Q, const LawsonOptions& options,
                              const LawsonHint* hint) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError(why);
  const Matrix6& Qp = cached_psd_pseudo_inverse(Q);
  return p.rank == 6 ? lawson_iteration<6>(p, Qp, options, hint) : lawson_iteration<Eigen::Dynamic>(p, Qp, options, hint);
}

}  // namespace dodeca::allocation
