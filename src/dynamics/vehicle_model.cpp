#include "dodeca/dynamics/vehicle_model.hpp"

#include <ClpSimplex.hpp>
#include <Eigen/Eigenvalues>
#include <CoinPackedMatrix.hpp>
#include <cmath>
#include <vector>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca {

double vehicle_mass(const Configuration& c) { return c.size() * c.params().mass_kg; }

Matrix3 vehicle_inertia(const Configuration& c) {
  // Eq. (4): J_κ = Σ J^mdl + m^mdl (p_iᵀ p_i I₃ − p_i p_iᵀ), p_i about the centre of mass.
  const double m = c.params().mass_kg;
  Matrix3 J = Matrix3::Zero();
  for (int i = 0; i < c.size(); ++i) {
    const Vector3 p = c.position_m(i);
    J += c.params().inertia_kgm2 + m * (p.squaredNorm() * Matrix3::Identity() - p * p.transpose());
  }
  return J;
}

Eigen::Matrix<double, 3, Eigen::Dynamic> thrust_matrix(const Configuration& c) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> M(3, c.size());
  for (int i = 0; i < c.size(); ++i) M.col(i) = c.params().thrust_coefficient_n * c.rotor(i);
  return M;
}

Eigen::Matrix<double, 3, Eigen::Dynamic> torque_matrix(const Configuration& c) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> M(3, c.size());
  const double k_th = c.params().thrust_coefficient_n, k_to = c.params().torque_coefficient_nm;
  for (int i = 0; i < c.size(); ++i)
    M.col(i) = k_to * c.spin(i) * c.rotor(i) + k_th * c.position_m(i).cross(c.rotor(i));
  return M;
}

ActuationMatrix actuation_matrix(const Configuration& c) {
  ActuationMatrix M(6, c.size());
  M.topRows<3>() = thrust_matrix(c);
  M.bottomRows<3>() = torque_matrix(c);
  return M;
}

Wrench hover_wrench(const Configuration& c) {
  Wrench t = Wrench::Zero();
  t(kFz) = vehicle_mass(c) * kGravity;
  return t;
}

Eigen::VectorXd actuation_singular_values(const ActuationMatrix& M_tt) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(M_tt).singularValues();
}

int degrees_of_freedom(const ActuationMatrix& M_tt) {
  // Full rank from the eigenvalues of the Gram matrix when it is well conditioned
  // (tol::kGramFullRankRatio: the SVD's decision at a fraction of its cost), else the SVD.
  if (M_tt.cols() >= 6 && M_tt.allFinite()) {
    const Eigen::SelfAdjointEigenSolver<Matrix6> es(M_tt.lazyProduct(M_tt.transpose()), Eigen::EigenvaluesOnly);
    if (es.info() == Eigen::Success && dynamics::gram_proves_full_rank(es.eigenvalues())) return 6;
  }
  const Eigen::VectorXd s = actuation_singular_values(M_tt);
  if (s.size() == 0 || s(0) == 0.0) return 0;
  int r = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) r += s(i) > tol::kRankRelative * s(0);
  return r;
}

namespace {

struct LpResult {
  int status = -1;  // Clp status: 0 optimal, 1 primal infeasible, 2 dual infeasible, 3 limit, 4 error
  std::vector<double> x;
  double objective = 0.0;
};

// Solves min cᵀx s.t. A x = b, lo <= x <= hi with Clp (dual simplex, silent).
LpResult solve_lp(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const std::vector<double>& lo,
                  const std::vector<double>& hi, const std::vector<double>& cost) {
  const int rows = static_cast<int>(A.rows()), cols = static_cast<int>(A.cols());
  CoinPackedMatrix matrix(true, 0, 0);  // column ordered
  matrix.setDimensions(rows, 0);
  // Reserved: without it every appended column re-allocates and copies the whole matrix.
  matrix.reserve(cols, static_cast<CoinBigIndex>((A.array() != 0.0).count()));
  for (int j = 0; j < cols; ++j) {
    std::vector<int> idx;
    std::vector<double> val;
    for (int i = 0; i < rows; ++i)
      if (A(i, j) != 0.0) {
        idx.push_back(i);
        val.push_back(A(i, j));
      }
    matrix.appendCol(static_cast<int>(idx.size()), idx.data(), val.data());
  }
  std::vector<double> rlo(b.data(), b.data() + rows), rhi = rlo;
  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(matrix, lo.data(), hi.data(), cost.data(), rlo.data(), rhi.data());
  model.setPrimalTolerance(tol::kLpFeasibility);
  model.scaling(3);
  model.dual();
  LpResult r;
  r.status = model.status();
  r.objective = model.objectiveValue();
  r.x.assign(model.primalColumnSolution(), model.primalColumnSolution() + cols);
  return r;
}

}  // namespace

HoverFeasibility hover_feasibility(const Configuration& c) {
  HoverFeasibility h;
  const ActuationMatrix M = actuation_matrix(c);
  const Wrench t_h = hover_wrench(c);
  const int n = c.size();
  const double umin = c.params().u_min, umax = c.params().u_max;

  // Feasibility LP: find u in [u_min, u_max]^n with M_tt u = t^h (Definition III.3).
  {
    std::vector<double> lo(static_cast<std::size_t>(n), umin), hi(static_cast<std::size_t>(n), umax),
        cost(static_cast<std::size_t>(n), 0.0);
    const LpResult r = solve_lp(M, t_h, lo, hi, cost);
    if (r.status == 0) {
      h.u = Eigen::Map<const Eigen::VectorXd>(r.x.data(), n);
      h.residual = (M * h.u - t_h).cwiseAbs().maxCoeff();
      const bool in_box = h.u.minCoeff() >= umin - tol::kLpFeasibility && h.u.maxCoeff() <= umax + tol::kLpFeasibility;
      h.feasible = in_box && h.residual <= tol::kLpFeasibility * (1.0 + t_h.norm());
      h.status = h.feasible ? SolveStatus::kOptimal : SolveStatus::kFailure;
      h.message = h.feasible ? "hover input found" : "LP solution failed the residual check";
    } else if (r.status == 1) {
      h.status = SolveStatus::kInfeasible;
      h.message = "no input in [u_min, u_max] produces the hover wrench t^h (weight " +
                  std::to_string(t_h(kFz)) + " N)";
    } else {
      h.status = SolveStatus::kFailure;
      h.message = "Clp returned status " + std::to_string(r.status);
    }
  }
  // Thrust-to-weight: max λ s.t. M_tt u − λ t^h = 0, u in box, λ >= 0.
  {
    Eigen::MatrixXd A(6, n + 1);
    A.leftCols(n) = M;
    A.col(n) = -t_h;
    std::vector<double> lo(static_cast<std::size_t>(n + 1), umin), hi(static_cast<std::size_t>(n + 1), umax),
        cost(static_cast<std::size_t>(n + 1), 0.0);
    lo[static_cast<std::size_t>(n)] = 0.0;
    hi[static_cast<std::size_t>(n)] = COIN_DBL_MAX;
    cost[static_cast<std::size_t>(n)] = -1.0;
    const LpResult r = solve_lp(A, Wrench::Zero(), lo, hi, cost);
    h.thrust_to_weight = r.status == 0 ? std::max(0.0, r.x[static_cast<std::size_t>(n)]) : 0.0;
  }
  return h;
}

VehicleSummary summarize(const Configuration& c) {
  VehicleSummary s;
  s.name = c.name();
  s.modules = c.size();
  s.layers = c.num_layers();
  s.actuation_matrix = actuation_matrix(c);
  s.singular_values = actuation_singular_values(s.actuation_matrix);
  s.dof = degrees_of_freedom(s.actuation_matrix);
  s.mass_kg = vehicle_mass(c);
  s.inertia_kgm2 = vehicle_inertia(c);
  Vector3 com = Vector3::Zero();
  for (int i = 0; i < c.size(); ++i) com += c.position_m(i);
  s.center_of_mass = com / c.size();
  s.hover = hover_feasibility(c);
  s.rotor_tilts_deg.resize(c.size());
  for (int i = 0; i < c.size(); ++i)
    s.rotor_tilts_deg(i) = std::acos(std::clamp(c.rotor(i).z(), -1.0, 1.0)) * 180.0 / M_PI;
  s.hover_input_pinv = dynamics::pseudo_inverse(s.actuation_matrix) * hover_wrench(c);
  return s;
}

}  // namespace dodeca
