// Certified Lawson iteration for Programs III.2/III.3 (lawson.hpp has the method).
#include "dodeca/allocation/lawson.hpp"

#include <Eigen/QR>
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
  // √(d_j W d_jᵀ) ≤ margin_j s. Lawson weights v_j; e_j = √(d_j W d_jᵀ) / margin_j.
  const Matrix6 Qp = psd_pseudo_inverse(Q, "Q");
  const int n = p.n(), r = p.rank;
  const MatrixX P = p.K.transpose() * p.M_tt;  // r × n, full row rank
  const MatrixX W = p.K.transpose() * Qp * p.K;  // r × r PSD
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
  MatrixX D(n, r);
  VectorX e(n);
  // Minimum-norm correction onto P D = I_r: D += Pᵀ (P Pᵀ)⁻¹ (I − P D).
  const MatrixX PPt_inv_P = (P * P.transpose()).ldlt().solve(P);
  for (int it = 0; it < options.max_iterations; ++it) {
    // D = V⁻¹ Pᵀ (P V⁻¹ Pᵀ)⁻¹ with V = diag(v_j / margin_j²), computed stably as
    // D = V^{-1/2} P̃⁺ with P̃ = P V^{-1/2} (QR of P̃ᵀ), then corrected onto P D = I_r.
    VectorX sq(n);
    for (int j = 0; j < n; ++j) sq(j) = p.margin(j) / std::sqrt(v(j));
    const MatrixX Pt = (P * sq.asDiagonal()).transpose();  // n × r
    const Eigen::HouseholderQR<MatrixX> qr(Pt);
    const MatrixX Qthin = qr.householderQ() * MatrixX::Identity(n, r);
    const MatrixX Rr = qr.matrixQR().topRows(r).triangularView<Eigen::Upper>();
    // P̃⁺ = Q R⁻ᵀ
    const MatrixX Dt = Rr.triangularView<Eigen::Upper>().solve(Qthin.transpose()).transpose();
    D = sq.asDiagonal() * Dt;
    D += PPt_inv_P.transpose() * (MatrixX::Identity(r, r) - P * D);
    double sum = 0.0, emax = 0.0;
    for (int j = 0; j < n; ++j) {
      const double q = D.row(j) * W * D.row(j).transpose();
      e(j) = std::sqrt(std::max(q, 0.0)) / p.margin(j);
      sum += v(j) * e(j) * e(j);
      emax = std::max(emax, e(j));
    }
    lower_s = std::max(lower_s, std::sqrt(sum));  // lower bound on s* (any weights)
    ++best.iterations;
    if (emax > 0.0 && 1.0 / emax > best.radius) {
      best.radius = 1.0 / emax;
      best.C = D * p.K.transpose();
    }
    if (lower_s > 0.0) best.upper = 1.0 / lower_s;
    if (emax == 0.0) {  // W = 0 on range: unbounded ellipse
      best.radius = std::numeric_limits<double>::infinity();
      best.C = D * p.K.transpose();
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
