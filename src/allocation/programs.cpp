#include "dodeca/allocation/programs.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "csdp_backend.hpp"
#include "dodeca/allocation/authority.hpp"
#include "dodeca/tolerances.hpp"
#include "row_program.hpp"

namespace dodeca::allocation {

const char* to_string(Backend b) noexcept {
  switch (b) {
    case Backend::kIpopt: return "ipopt";
    case Backend::kCsdp: return "csdp";
    case Backend::kLawson: return "lawson";
  }
  return "unknown";
}

Backend backend_from_string(const std::string& name) {
  if (name == "lawson") return Backend::kLawson;
  if (name == "ipopt") return Backend::kIpopt;
  if (name == "csdp") return Backend::kCsdp;
  throw InputError("--solver: expected lawson, ipopt or csdp, got '" + name + "'");
}

std::string ProgramOptions::validate() const {
  std::ostringstream m;
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) m << "tolerance: must be > 0, got " << tolerance;
  else if (max_iterations <= 0) m << "max_iterations: must be > 0, got " << max_iterations;
  else if (lawson_max_iterations <= 0) m << "lawson_max_iterations: must be > 0, got " << lawson_max_iterations;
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

/// Program III.3 by the Lawson iteration: its C is proper by construction and its radius a
/// certified lower bound; kOptimal once the certified gap is within the tolerance, else kLimit.
ProgramResult solve_lawson(const PreparedProblem& p, const Matrix6& Q, const ProgramOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  LawsonOptions lo;
  lo.tolerance = options.tolerance;
  lo.max_iterations = options.lawson_max_iterations;
  const MinimaxResult m = minimax_ellipse(p, Q, lo);
  ProgramResult res;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.solver = p.n() == p.rank ? "closed-form" : "lawson";
  res.C = m.C;
  res.iterations = m.iterations;
  res.upper = m.upper;
  res.gap = std::isfinite(m.upper) && m.upper > 0.0 ? (m.upper - m.radius) / m.upper : 0.0;
  res.status = m.converged ? SolveStatus::kOptimal : SolveStatus::kLimit;
  std::ostringstream st;
  st << (m.converged ? "converged" : "iteration limit") << ": certified gap " << res.gap << " after " << m.iterations
     << " iterations";
  res.solver_status = p.n() == p.rank ? "unique allocation (n = rank)" : st.str();
  if (!m.converged) {
    std::ostringstream msg;
    msg << "Lawson iteration stopped at lawson_max_iterations = " << options.lawson_max_iterations
        << " with the optimum radius in [" << m.radius << ", " << m.upper << "]";
    res.message = msg.str();
  }
  res.proper = dynamics::check_proper(p.M_tt, res.C);
  res.radius = ellipse_radius(p, res.C, Q);
  res.s = 1.0 / res.radius;
  return res;
}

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
  if (options.solver == Backend::kLawson) {
    ProgramResult l = solve_lawson(p, Q, options);
    if (l.status == SolveStatus::kOptimal) return l;
    // Lawson converges linearly and can stall short of the tolerance on degenerate problems
    // (e.g. after rotor failures): the certified bracket is then handed to Ipopt, which solves
    // the program to its own tolerance (solver "ipopt", the message says why).
    ProgramOptions io = options;
    io.solver = Backend::kIpopt;
    ProgramResult r = solve_program_iii3(p, Q, Qp, io);
    if (r.status != SolveStatus::kOptimal) {
      // Ipopt failed (seen: Diverging_Iterates, radius 5e-5, on a bracket already tight to 7
      // digits): the Lawson result is the better answer, a proper C with its certified bracket
      // (status kLimit), never the failed hand-over.
      l.seconds += r.seconds;
      l.message += " and Ipopt, handed the program, failed (" + r.solver_status +
                   "): the certified bracket is returned (raise --lawson-max-iter or --max-iter)";
      return l;
    }
    r.seconds += l.seconds;
    r.message = "lawson bracket [" + std::to_string(l.radius) + ", " + std::to_string(l.upper) + "] after " +
                std::to_string(l.iterations) + " iterations; solved by ipopt" +
                (r.message.empty() ? "" : "; " + r.message);
    return r;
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
  res.proper = dynamics::check_proper(p.M_tt, res.C);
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
