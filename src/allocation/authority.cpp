#include "dodeca/allocation/authority.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::allocation {

const std::array<const char*, kNumSubspaces>& subspace_names() {
  static const std::array<const char*, kNumSubspaces> names{"thrust_3d", "torque_3d", "fx", "fy",
                                                             "fz",        "tx",        "ty", "tz"};
  return names;
}

Matrix6 subspace_projector(Subspace s) {
  Matrix6 S = Matrix6::Zero();
  switch (s) {
    case Subspace::kThrust3d: S.topLeftCorner<3, 3>().setIdentity(); break;
    case Subspace::kTorque3d: S.bottomRightCorner<3, 3>().setIdentity(); break;
    default: {
      const int axis = static_cast<int>(s) - static_cast<int>(Subspace::kFx);
      S(axis, axis) = 1.0;
    }
  }
  return S;
}

namespace {
void check_size(const PreparedProblem& p, const AllocationMatrix& C) {
  if (C.rows() != p.n()) {
    throw InputError("allocation matrix: expected " + std::to_string(p.n()) + " rows (one per module), got " +
                     std::to_string(C.rows()));
  }
  if (!C.allFinite()) throw InputError("allocation matrix: contains a non-finite entry");
}
}  // namespace

double ball_radius(const PreparedProblem& p, const AllocationMatrix& C, const Matrix6& S) {
  check_size(p, C);
  // range(S) ⊂ range(M_tt) ⇔ (I − H) S = 0.
  if (((Matrix6::Identity() - p.H) * S).norm() > kSubspaceInRange * std::max(1.0, S.norm())) return 0.0;
  double r = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd CS = C * S;  // row j: (S C_jᵀ)ᵀ since S is symmetric
  for (int j = 0; j < p.n(); ++j) {
    const double g = CS.row(j).norm();
    if (g > 0.0) r = std::min(r, p.margin(j) / g);
  }
  return r;
}

Authority authority(const PreparedProblem& p, const AllocationMatrix& C) {
  Authority a;
  for (int k = 0; k < kNumSubspaces; ++k) a.radius[k] = ball_radius(p, C, subspace_projector(static_cast<Subspace>(k)));
  return a;
}

Matrix6 psd_pseudo_inverse(const Matrix6& Q, const std::string& field) {
  if (!Q.allFinite()) throw InputError(field + ": contains a non-finite entry");
  const double qmax = Q.cwiseAbs().maxCoeff();
  if (qmax == 0.0) throw InputError(field + ": is the zero matrix");
  const double asym = (Q - Q.transpose()).cwiseAbs().maxCoeff();
  if (asym > kSymmetryRelative * qmax) {
    std::ostringstream m;
    m << field << ": must be symmetric, max |Q - Q^T| = " << asym;
    throw InputError(m.str());
  }
  Eigen::SelfAdjointEigenSolver<Matrix6> es(0.5 * (Q + Q.transpose()));
  const auto& ev = es.eigenvalues();
  const double emax = ev.cwiseAbs().maxCoeff();
  if (ev(0) < -kPsdRelative * emax) {
    std::ostringstream m;
    m << field << ": must be positive semidefinite, smallest eigenvalue " << ev(0);
    throw InputError(m.str());
  }
  Matrix6 P = Matrix6::Zero();
  for (int i = 0; i < 6; ++i) {
    if (ev(i) > tol::kRankRelative * emax) P += es.eigenvectors().col(i) * es.eigenvectors().col(i).transpose() / ev(i);
  }
  return P;
}

double ellipse_radius(const PreparedProblem& p, const AllocationMatrix& C, const Matrix6& Q) {
  check_size(p, C);
  const Matrix6 Qp = psd_pseudo_inverse(Q);
  double r = std::numeric_limits<double>::infinity();
  for (int j = 0; j < p.n(); ++j) {
    const double g2 = C.row(j) * Qp * C.row(j).transpose();
    if (g2 > 0.0) r = std::min(r, p.margin(j) / std::sqrt(g2));
  }
  return r;
}

}  // namespace dodeca::allocation
