#include "dodeca/structure/dense_reference.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "dodeca/tolerances.hpp"

namespace dodeca::structure {

MatrixX dense_pseudo_inverse(const MatrixX& K, int* rank) {
  Eigen::SelfAdjointEigenSolver<MatrixX> es(K);
  const VectorX& lam = es.eigenvalues();
  const double lmax = lam.cwiseAbs().maxCoeff();
  VectorX inv = VectorX::Zero(lam.size());
  int r = 0;
  for (Eigen::Index i = 0; i < lam.size(); ++i) {
    if (lam[i] > tol::kRankRelative * lmax) {
      inv[i] = 1.0 / lam[i];
      ++r;
    }
  }
  if (rank != nullptr) *rank = r;
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

DenseIndicators dense_indicators(const FrameAnalysis& fa, bool balanced_forces_only, bool companions) {
  DenseIndicators d;
  const MatrixX K = MatrixX(fa.stiffness());
  d.pinv = dense_pseudo_inverse(K, &d.rank);
  const int n = fa.num_joints();
  MatrixX Mtr = MatrixX::Zero(3 * n, 6 * n);
  MatrixX Mrot = MatrixX::Zero(3 * n, 6 * n);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < 3; ++k) {
      Mtr(3 * j + k, 6 * j + k) = 1.0;
      Mrot(3 * j + k, 6 * j + 3 + k) = 1.0;
    }
  MatrixX Q = MatrixX::Identity(3 * n, 3 * n);
  if (balanced_forces_only) Q = fa.balance_forces(Q);
  d.compliance = Q * Mtr * d.pinv * Mtr.transpose() * Q;
  Eigen::SelfAdjointEigenSolver<MatrixX> es(0.5 * (d.compliance + d.compliance.transpose()), Eigen::EigenvaluesOnly);
  d.sigma1 = es.eigenvalues().maxCoeff();
  d.axial_map = MatrixX(fa.axial_rows()) * d.pinv * Mtr.transpose() * Q;
  Eigen::Index w = 0;
  d.sigma2 = d.axial_map.rowwise().norm().maxCoeff(&w);
  d.worst_member = static_cast<int>(w);
  if (!companions) return d;
  const MatrixX fr = Mrot * d.pinv * Mtr.transpose() * Q;
  // σ_max(X)² = λ_max(XᵀX) (avoids instantiating an SVD).
  const auto smax = [](const MatrixX& X) {
    Eigen::SelfAdjointEigenSolver<MatrixX> g(X.transpose() * X, Eigen::EigenvaluesOnly);
    return std::sqrt(std::max(g.eigenvalues().maxCoeff(), 0.0));
  };
  d.forces_to_rotations = smax(fr);
  const MatrixX mt = Q * Mtr * d.pinv * Mrot.transpose();
  d.moments_to_translations = smax(mt);
  const MatrixX mr = Mrot * d.pinv * Mrot.transpose();
  Eigen::SelfAdjointEigenSolver<MatrixX> es2(0.5 * (mr + mr.transpose()), Eigen::EigenvaluesOnly);
  d.moments_to_rotations = es2.eigenvalues().maxCoeff();
  return d;
}

}  // namespace dodeca::structure
