#include "dodeca/dynamics/pseudo_inverse.hpp"

#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace dodeca::allocation {
namespace {

struct RangeSvd {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd;
  int rank = 0;
};

RangeSvd decompose(const ActuationMatrix& M_tt) {
  if (M_tt.cols() == 0) throw InputError("actuation matrix: has no columns (no modules)");
  if (!M_tt.allFinite()) throw InputError("actuation matrix: contains a non-finite entry");
  RangeSvd r{Eigen::JacobiSVD<Eigen::MatrixXd>(M_tt, Eigen::ComputeFullU | Eigen::ComputeThinV), 0};
  const auto& s = r.svd.singularValues();
  const double smax = s.size() > 0 ? s(0) : 0.0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s(i) > tol::kRankRelative * smax) ++r.rank;
  }
  return r;
}

}  // namespace

RangeDecomposition range_decomposition(const ActuationMatrix& M_tt) {
  const RangeSvd r = decompose(M_tt);
  const auto& U = r.svd.matrixU();
  const auto& V = r.svd.matrixV();
  RangeDecomposition d;
  d.singular_values = r.svd.singularValues();
  d.rank = r.rank;
  d.K = U.leftCols(r.rank);
  d.pinv = AllocationMatrix::Zero(M_tt.cols(), 6);
  for (int i = 0; i < r.rank; ++i) d.pinv += (V.col(i) / d.singular_values(i)) * U.col(i).transpose();
  return d;
}

AllocationMatrix pseudo_inverse(const ActuationMatrix& M_tt) { return range_decomposition(M_tt).pinv; }

Eigen::Matrix<double, 6, Eigen::Dynamic> range_basis(const ActuationMatrix& M_tt) {
  const RangeSvd r = decompose(M_tt);
  return r.svd.matrixU().leftCols(r.rank);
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
