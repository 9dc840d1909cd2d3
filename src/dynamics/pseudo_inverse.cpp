#include "dodeca/dynamics/pseudo_inverse.hpp"

#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <string>

namespace dodeca::dynamics {
namespace {

/// M_tt = U diag(s) Vᵀ: U 6 × 6, s descending (min(6, n) values), V n × min(6, n).
struct RangeSvd {
  Matrix6 U;
  VectorX s;
  MatrixX V;
  int rank = 0;
  bool from_gram = false;  ///< taken from the eigen decomposition of M_tt M_ttᵀ (decompose_well_conditioned)
};

/// Columns of M_tt from which the SVD goes through the QR of M_ttᵀ (below it, Eigen's own route).
constexpr Eigen::Index kQrFirstColumns = 6;

/// From the Gram matrix G = M_tt M_ttᵀ when it is well conditioned (tol::kGramFullRankRatio): the
/// rank is 6 as the SVD would decide, U and Σ² are the eigenvectors and eigenvalues of G, V = M_ttᵀ U
/// Σ⁻¹, and M_tt⁺ = M_ttᵀ G⁻¹ has a relative error of about cond(G) ε ≤ 1e-10, which one refinement
/// step (range_decomposition) squares, leaving the SVD's cond(M_tt) ε. Rank-deficient and
/// ill-conditioned matrices (the 4- and 5-DOF vehicles, a candidate near a singular placement) go
/// through the SVD (returns false). The search scores every candidate through this: one 6 × 6
/// symmetric eigen solve costs less than a QR of M_ttᵀ and a Jacobi SVD.
bool decompose_well_conditioned(const ActuationMatrix& M_tt, RangeSvd& r) {
  const Matrix6 G = M_tt.lazyProduct(M_tt.transpose());  // coefficient-based: no blocked GEMM for 6 × n
  const Eigen::SelfAdjointEigenSolver<Matrix6> es(G);
  if (es.info() != Eigen::Success) return false;
  const auto& lambda = es.eigenvalues();  // ascending
  if (!gram_proves_full_rank(lambda)) return false;
  r.U = es.eigenvectors().rowwise().reverse();  // descending σ, as the SVD orders them
  r.s = lambda.reverse().cwiseSqrt();
  r.V = M_tt.transpose().lazyProduct(r.U * r.s.cwiseInverse().asDiagonal());
  r.rank = 6;
  r.from_gram = true;
  return true;
}

void check_actuation(const ActuationMatrix& M_tt) {
  if (M_tt.cols() == 0) throw InputError("actuation matrix: has no columns (no modules)");
  if (!M_tt.allFinite()) throw InputError("actuation matrix: contains a non-finite entry");
}

RangeSvd decompose(const ActuationMatrix& M_tt) {
  check_actuation(M_tt);
  const Eigen::Index n = M_tt.cols();
  RangeSvd r;
  if (n >= kQrFirstColumns && decompose_well_conditioned(M_tt, r)) return r;
  if (n >= kQrFirstColumns) {
    // M_ttᵀ = Q R (Householder, n × 6), then the SVD of the 6 × 6 Rᵀ = U Σ Wᵀ at compile-time
    // size, so M_tt = U Σ (Q W)ᵀ. That is the QR preconditioning Eigen's JacobiSVD applies to a
    // wide matrix itself; done here, the Jacobi sweeps run unrolled and without heap
    // allocation (the search scores every candidate through this SVD).
    using Tall = Eigen::Matrix<double, Eigen::Dynamic, 6>;
    const Eigen::HouseholderQR<Tall> qr(M_tt.transpose());
    const Matrix6 Rt = qr.matrixQR().topRows<6>().triangularView<Eigen::Upper>().toDenseMatrix().transpose();
    const Eigen::JacobiSVD<Matrix6, Eigen::NoQRPreconditioner> svd(Rt, Eigen::ComputeFullU | Eigen::ComputeFullV);
    r.U = svd.matrixU();
    r.s = svd.singularValues();
    Tall Q = Tall::Identity(n, 6);
    qr.householderQ().applyThisOnTheLeft(Q);
    r.V = Q * svd.matrixV();
  } else {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M_tt, Eigen::ComputeFullU | Eigen::ComputeThinV);
    r.U = svd.matrixU();
    r.s = svd.singularValues();
    r.V = svd.matrixV();
  }
  const double smax = r.s.size() > 0 ? r.s(0) : 0.0;
  for (Eigen::Index i = 0; i < r.s.size(); ++i) {
    if (r.s(i) > tol::kRankRelative * smax) ++r.rank;
  }
  return r;
}

}  // namespace

RangeDecomposition range_decomposition(const ActuationMatrix& M_tt) {
  RangeSvd r = decompose(M_tt);
  RangeDecomposition d;
  d.rank = r.rank;
  d.K = r.U.leftCols(r.rank);
  // M_tt⁺ = V_r Σ_r⁻¹ U_rᵀ over the singular values above the threshold.
  d.pinv = (r.V.leftCols(r.rank) * r.s.head(r.rank).cwiseInverse().asDiagonal()).lazyProduct(d.K.transpose());
  if (r.from_gram) {
    // One refinement step X ← X + X (I − M_tt X): M_tt X = I − E becomes I − E², and X stays in
    // range(M_ttᵀ); the Gram route's cond(G) ε becomes the SVD's accuracy.
    Matrix6 E = -M_tt.lazyProduct(d.pinv);
    E.diagonal().array() += 1.0;
    d.pinv += d.pinv.lazyProduct(E);
  }
  d.singular_values = std::move(r.s);
  return d;
}

std::optional<FullRankGram> full_rank_gram(const ActuationMatrix& M_tt) {
  check_actuation(M_tt);
  if (M_tt.cols() < 6) return std::nullopt;
  const Matrix6 G = M_tt.lazyProduct(M_tt.transpose());  // coefficient-based, as the Gram route
  const Eigen::LLT<Matrix6> llt(G);
  if (llt.info() != Eigen::Success) return std::nullopt;
  FullRankGram g;
  g.inverse = llt.solve(Matrix6::Identity());
  g.trace = G.trace();
  // λ_min / λ_max ≥ 1 / (tr G · tr G⁻¹); written as a product so that an overflowing or NaN
  // trace fails the test.
  const double tr_inv = g.inverse.trace();
  if (!(g.trace > 0.0 && tr_inv > 0.0 && g.trace * tr_inv * tol::kGramFullRankRatio <= 1.0)) return std::nullopt;
  return g;
}

VectorX min_norm_solution(const ActuationMatrix& M_tt, const FullRankGram& gram, const Wrench& t) {
  VectorX u = M_tt.transpose() * (gram.inverse * t);
  const Wrench r = t - M_tt * u;
  u += M_tt.transpose() * (gram.inverse * r);
  return u;
}

AllocationMatrix pseudo_inverse(const ActuationMatrix& M_tt) { return range_decomposition(M_tt).pinv; }

Eigen::Matrix<double, 6, Eigen::Dynamic> range_basis(const ActuationMatrix& M_tt) {
  const RangeSvd r = decompose(M_tt);
  return r.U.leftCols(r.rank);
}

Matrix6 range_projector(const ActuationMatrix& M_tt) {
  const auto K = range_basis(M_tt);
  return K * K.transpose();
}

ProperCheck check_proper(const ActuationMatrix& M_tt, const AllocationMatrix& C) {
  if (C.rows() != M_tt.cols()) {
    throw InputError("allocation matrix: expected " + std::to_string(M_tt.cols()) + " rows (one per module), got " +
                     std::to_string(C.rows()));
  }
  if (!C.allFinite()) throw InputError("allocation matrix: contains a non-finite entry");
  const Matrix6 H = range_projector(M_tt);
  ProperCheck r;
  r.allocation_residual = (M_tt * C - H).cwiseAbs().maxCoeff();
  r.proper_residual = (C * H - C).cwiseAbs().maxCoeff();
  r.scale = std::max(pseudo_inverse(M_tt).cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  return r;
}

}  // namespace dodeca::dynamics
