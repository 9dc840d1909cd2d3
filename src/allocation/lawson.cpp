// Certified Lawson iteration for Programs III.2/III.3 (lawson.hpp has the method).
#include "dodeca/allocation/lawson.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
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

/// r × r (r ≤ 6: the wrench dimension) without heap allocation; r × n with r ≤ 6.
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using Wide = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, Eigen::Dynamic>;

/// Dᵀ = (P V^{-1/2})⁺ᵀ V^{-1/2}... written into X (r × n) by the QR of P̃ᵀ = (P diag(√w))ᵀ:
/// P̃⁺ = Q R⁻ᵀ, D = diag(√w) P̃⁺, so Dᵀ = R⁻¹ Qᵀ diag(√w).
void weighted_solution_qr(const Wide& P, const VectorX& w, Wide& X) {
  const Eigen::Index n = P.cols(), r = P.rows();
  const VectorX sq = w.cwiseSqrt();
  const MatrixX Pt = (P * sq.asDiagonal()).transpose();  // n × r
  const Eigen::HouseholderQR<MatrixX> qr(Pt);
  const MatrixX Qthin = qr.householderQ() * MatrixX::Identity(n, r);
  const MatrixX Rr = qr.matrixQR().topRows(r).triangularView<Eigen::Upper>();
  X = Rr.triangularView<Eigen::Upper>().solve(Qthin.transpose()) * sq.asDiagonal();
}

}  // namespace

std::string LawsonOptions::validate() const {
  std::ostringstream m;
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) m << "lawson tolerance: must be finite and > 0, got " << tolerance;
  else if (max_iterations < 1) m << "lawson max_iterations: must be >= 1, got " << max_iterations;
  return m.str();
}

MinimaxResult minimax_ellipse(const PreparedProblem& p, const Matrix6& Q, const LawsonOptions& options,
                              const LawsonHint* hint) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError(why);
  // Program III.3 in the reduced form of programs.hpp: C = D Kᵀ, P D = I_r, cone j:
  // √(d_j W d_jᵀ) ≤ margin_j s. Lawson weights v_j; e_j = √(d_j W d_jᵀ) / margin_j. The
  // iteration works on X = Dᵀ (r × n), so that d_j is the contiguous column j of X.
  const Matrix6 Qp = psd_pseudo_inverse(Q, "Q");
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
  const Wide PPt_inv_P = PPt.ldlt().solve(P);
  // cond(P)² = cond(P Pᵀ), for the choice of solver of each iteration.
  const auto ev = Eigen::SelfAdjointEigenSolver<Small>(PPt, Eigen::EigenvaluesOnly).eigenvalues();
  const double cond_P2 = ev(0) > 0.0 ? ev(r - 1) / ev(0) : std::numeric_limits<double>::infinity();
  const VectorX margin2 = p.margin.cwiseAbs2();
  VectorX w(n), e(n);
  Wide X(r, n), Pw(r, n), WX(r, n);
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
      best.C = X.transpose() * p.K.transpose();
    }
    if (lower_s > 0.0) best.upper = 1.0 / lower_s;
    if (emax == 0.0) {  // W = 0 on range: unbounded ellipse
      best.radius = std::numeric_limits<double>::infinity();
      best.C = X.transpose() * p.K.transpose();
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
  return best;
}

}  // namespace dodeca::allocation
