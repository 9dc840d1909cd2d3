#include "dodeca/allocation/programs.hpp"

#include <cmath>
#include <sstream>

#include "csdp_backend.hpp"
#include "dodeca/allocation/authority.hpp"
#include "dodeca/tolerances.hpp"
#include "row_program.hpp"

namespace dodeca::allocation {

const char* to_string(Backend b) noexcept { return b == Backend::kIpopt ? "ipopt" : "csdp"; }

Backend backend_from_string(const std::string& name) {
  if (name == "ipopt") return Backend::kIpopt;
  if (name == "csdp") return Backend::kCsdp;
  throw InputError("--solver: expected ipopt or csdp, got '" + name + "'");
}

std::string ProgramOptions::validate() const {
  std::ostringstream m;
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) m << "tolerance: must be > 0, got " << tolerance;
  else if (max_iterations <= 0) m << "max_iterations: must be > 0, got " << max_iterations;
  else if (!(max_seconds > 0.0)) m << "max_seconds: must be > 0, got " << max_seconds;
  return m.str();
}

Matrix6 ellipse_Qs(double s) {
  if (!std::isfinite(s) || !(s > 0.0)) {
    std::ostringstream m;
    m << "s: must be a finite number > 0, got " << s;
    throw InputError(m.str());
  }
  Matrix6 Q = Matrix6::Zero();
  Q.diagonal() << 1.0 / s, 1.0 / s, 1.0 / s, s, s, s;
  return Q;
}

namespace {

/// Program III.3 on a validated problem with Q⁺ given (Q = I for Program III.2).
ProgramResult solve_program_iii3(const PreparedProblem& p, const Matrix6& Q, const Matrix6& Qp,
                                 const ProgramOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError(why);
  const double sigma = p.sigma_max;
  // Scaled data: M̃ = M_tt / σ, D̃ = σ D, s̃ = σ s (all O(1)).
  const Eigen::MatrixXd P = p.K.transpose() * (p.M_tt / sigma);
  const Eigen::MatrixXd W = p.K.transpose() * Qp * p.K;
  if (W.norm() <= tol::kRankRelative * Qp.norm()) {
    throw InputError("Q: range(Q) is orthogonal to range(M_tt); the ellipse would not constrain any command");
  }
  ProgramResult res;
  detail::RowSolution sol;
  const int n = p.n();
  const int r = p.rank;
  if (n == r) {
    // The allocation is unique (Section III.B: C = M_tt⁺); nothing to optimise.
    sol.D = detail::min_norm_solution(P);
    sol.status = SolveStatus::kOptimal;
    sol.solver_status = "unique allocation (n = rank)";
    res.solver = "closed-form";
  } else if (options.solver == Backend::kIpopt) {
    detail::RowProgram prog;
    prog.P = P;
    prog.D0 = detail::min_norm_solution(P);
    prog.w = p.margin.cwiseAbs2();
    prog.quadratic = true;
    prog.phi = [&W, r](int, const double* d, double* g, double* h) {
      Eigen::Map<const Eigen::VectorXd> dv(d, r);
      const Eigen::VectorXd Wd = W * dv;
      if (g != nullptr) Eigen::Map<Eigen::VectorXd>(g, r) = 2.0 * Wd;
      if (h != nullptr) Eigen::Map<Eigen::MatrixXd>(h, r, r) = 2.0 * W;
      return dv.dot(Wd);
    };
    sol = detail::solve_ipopt(prog, options);
    sol.tau = std::sqrt(std::max(sol.tau, 0.0));
    res.solver = "ipopt";
  } else {
    sol = detail::solve_csdp_socp(P, W, p.margin, options);
    res.solver = "csdp";
  }
  detail::project_onto_equalities(P, sol.D);
  const Eigen::MatrixXd D = sol.D / sigma;
  res.C = D * p.K.transpose();
  detail::copy_outcome(sol, res);
  res.proper = check_proper(p.M_tt, res.C);
  res.radius = ellipse_radius(p, res.C, Q);
  res.s = (n == r) ? 1.0 / res.radius : sol.tau / sigma;
  return res;
}

}  // namespace

ProgramResult largest_sphere(const PreparedProblem& p, const ProgramOptions& options) {
  const Matrix6 I = Matrix6::Identity();
  return solve_program_iii3(p, I, I, options);
}

ProgramResult largest_ellipse(const PreparedProblem& p, const Matrix6& Q, const ProgramOptions& options) {
  const Matrix6 Qp = psd_pseudo_inverse(Q, "Q");
  return solve_program_iii3(p, Q, Qp, options);
}

}  // namespace dodeca::allocation
