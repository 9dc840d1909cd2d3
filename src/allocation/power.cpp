#include "dodeca/allocation/power.hpp"

#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/hypergeometric_1F1.hpp>
#include <cmath>
#include <sstream>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/status.hpp"
#include "row_program.hpp"

namespace dodeca::allocation {
namespace {

/// Number of terms of the asymptotic series; at z ≥ kPowerAsymptoticZ the k-th term is below
/// k!/z^k and the sum is converged to round-off long before the series starts to diverge.
constexpr int kSeriesTerms = 12;

double moment_constant() {
  static const double c = std::pow(2.0, 0.75) * boost::math::tgamma(1.25) / std::sqrt(M_PI);
  return c;
}

}  // namespace

AbsoluteMoment absolute_moment_3_2(double mu, double v) {
  if (!std::isfinite(mu) || !std::isfinite(v)) throw InputError("absolute moment: non-finite mean or variance");
  if (v < 0.0) throw InputError("absolute moment: variance must be >= 0");
  const double mu2 = mu * mu;
  if (mu2 == 0.0 && v == 0.0) throw InputError("absolute moment: mean and variance are both 0 (not differentiable)");
  AbsoluteMoment r;
  if (v == 0.0 || mu2 / (2.0 * v) > kPowerAsymptoticZ) {
    // Asymptotic series in w = 2v/μ²: E|X|^{3/2} = |μ|^{3/2} Σ c_k w^k, c_k = (−3/4)_k (−1/4)_k / k!.
    const double w = 2.0 * v / mu2;
    const double dw = 2.0 / mu2;
    double ck = 1.0, wk = 1.0;  // c_k, w^k
    double S = 0.0, S1 = 0.0, S2 = 0.0;
    double wkm1 = 0.0, wkm2 = 0.0;  // w^{k-1}, w^{k-2}
    for (int k = 0; k < kSeriesTerms; ++k) {
      S += ck * wk;
      if (k >= 1) S1 += k * ck * wkm1;
      if (k >= 2) S2 += k * (k - 1) * ck * wkm2;
      ck *= (-0.75 + k) * (-0.25 + k) / (k + 1.0);
      wkm2 = wkm1;
      wkm1 = wk;
      wk *= w;
    }
    const double m32 = std::pow(std::abs(mu), 1.5);
    r.value = m32 * S;
    r.d_v = m32 * S1 * dw;
    r.d_vv = m32 * S2 * dw * dw;
    return r;
  }
  using boost::math::hypergeometric_1F1;
  const double x = -mu2 / (2.0 * v);
  const double F = hypergeometric_1F1(-0.75, 0.5, x);
  const double F1 = -1.5 * hypergeometric_1F1(0.25, 1.5, x);    // d/dx 1F1(a,b,x) = (a/b) 1F1(a+1,b+1,x)
  const double F2 = -0.25 * hypergeometric_1F1(1.25, 2.5, x);   // (a(a+1))/(b(b+1)) 1F1(a+2,b+2,x)
  const double c = moment_constant();
  const double h = 0.75 * F - x * F1;
  r.value = c * std::pow(v, 0.75) * F;
  r.d_v = c * std::pow(v, -0.25) * h;
  r.d_vv = c * std::pow(v, -1.25) * (-0.25 * h + x * (0.25 * F1 + x * F2));
  return r;
}

Matrix6 default_command_covariance(const PreparedProblem& p) {
  const double sf = kDefaultCommandStdFraction * p.t_h.norm();
  const double th = p.M_tt.topRows<3>().norm();
  const double arm = th > 0.0 ? p.M_tt.bottomRows<3>().norm() / th : 1.0;
  const double st = sf * arm;
  Matrix6 S = Matrix6::Zero();
  S.diagonal() << sf * sf, sf * sf, sf * sf, st * st, st * st, st * st;
  return S;
}

VectorX module_avg_power(const PreparedProblem& p, const AllocationMatrix& C, const Matrix6& Sigma) {
  (void)psd_pseudo_inverse(Sigma, "Sigma");  // validates symmetry and PSD
  if (C.rows() != p.n()) {
    throw InputError("allocation matrix: expected " + std::to_string(p.n()) + " rows (one per module), got " +
                     std::to_string(C.rows()));
  }
  VectorX P(p.n());
  for (int j = 0; j < p.n(); ++j) {
    const double v = std::max(0.0, static_cast<double>(C.row(j) * Sigma * C.row(j).transpose()));
    P(j) = absolute_moment_3_2(p.u_h(j), v).value;
  }
  return P;
}

double max_avg_power(const PreparedProblem& p, const AllocationMatrix& C, const Matrix6& Sigma) {
  return module_avg_power(p, C, Sigma).maxCoeff();
}

ProgramResult power_optimal(const PreparedProblem& p, const Matrix6& Sigma, const ProgramOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError(why);
  // Program III.4 is not conic and has no Lawson form: the default back-end (lawson) means Ipopt here.
  if (options.solver == Backend::kCsdp) {
    throw InputError("--solver: Program III.4 (power) needs ipopt; csdp solves only the conic Programs III.2/III.3");
  }
  (void)psd_pseudo_inverse(Sigma, "Sigma");
  const double sigma = p.sigma_max;
  const Eigen::MatrixXd P = p.K.transpose() * (p.M_tt / sigma);
  const Eigen::MatrixXd Sk = p.K.transpose() * Sigma * p.K / (sigma * sigma);  // Σ in scaled D̃ variables
  const int r = p.rank;
  const Eigen::VectorXd mu = p.u_h;
  ProgramResult res;
  detail::RowSolution sol;
  if (p.n() == r) {
    sol.D = detail::min_norm_solution(P);
    sol.status = SolveStatus::kOptimal;
    sol.solver_status = "unique allocation (n = rank)";
    res.solver = "closed-form";
  } else {
    detail::RowProgram prog;
    prog.P = P;
    prog.D0 = detail::min_norm_solution(P);
    prog.w = Eigen::VectorXd::Ones(p.n());
    prog.phi = [&Sk, &mu, r](int j, const double* d, double* g, double* h) {
      Eigen::Map<const Eigen::VectorXd> dv(d, r);
      const Eigen::VectorXd Sd = Sk * dv;
      const double v = std::max(0.0, dv.dot(Sd));
      const AbsoluteMoment m = absolute_moment_3_2(mu(j), v);
      if (g != nullptr) Eigen::Map<Eigen::VectorXd>(g, r) = 2.0 * m.d_v * Sd;
      if (h != nullptr) Eigen::Map<Eigen::MatrixXd>(h, r, r) = 4.0 * m.d_vv * Sd * Sd.transpose() + 2.0 * m.d_v * Sk;
      return m.value;
    };
    sol = detail::solve_ipopt(prog, options);
    res.solver = "ipopt";
  }
  detail::project_onto_equalities(P, sol.D);
  res.C = (sol.D / sigma) * p.K.transpose();
  detail::copy_outcome(sol, res);
  res.proper = dynamics::check_proper(p.M_tt, res.C);
  res.radius = ellipse_radius(p, res.C, Matrix6::Identity());
  res.s = max_avg_power(p, res.C, Sigma);
  return res;
}

}  // namespace dodeca::allocation
