#include "dodeca/dynamics/pseudo_inverse.hpp"

#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace dodeca::allocation {
namespace {

/// M_tt = U diag(s) Vᵀ: U 6 × 6, s descending (min(6, n) values), V n × min(6, n).
struct RangeSvd {
  Matrix6 U;
  VectorX s;
  MatrixX V;
  int rank = 0;
};

/// Columns of M_tt from which the SVD goes through the QR of M_ttᵀ (below it, Eigen's own route).
constexpr Eigen::Index kQrFirstColumns = 6;

RangeSvd decompose(const ActuationMatrix& M_tt) {
  if (M_tt.cols() == 0) throw InputError("actuation matrix: has no columns (no modules)");
  if (!M_tt.allFinite()) throw InputError("actuation matrix: contains a non-finite entry");
  const Eigen::Index n = M_tt.cols();
  RangeSvd r;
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
  d.pinv = r.V.leftCols(r.rank) * r.s.head(r.rank).cwiseInverse().asDiagonal() * d.K.transpose();
  d.singular_values = std::move(r.s);
  return d;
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

}  // namespace dodeca::allocation

namespace dodeca::allocation {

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

}  // namespace dodeca::allocation
