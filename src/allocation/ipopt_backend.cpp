// Ipopt back-end of the row-separable programs (Programs III.3 and III.4), exact derivatives.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <vector>

#include "row_program.hpp"

namespace dodeca::allocation::detail {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class RowTnlp final : public Ipopt::TNLP {
 public:
  explicit RowTnlp(const RowProgram& p)
      : p_(p), n_(static_cast<int>(p.P.cols())), r_(static_cast<int>(p.P.rows())),
        grad_(static_cast<std::size_t>(r_)), hess_(static_cast<std::size_t>(r_ * r_)) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = n_ * r_ + 1;
    m = r_ * r_ + n_;
    nnz_jac_g = r_ * r_ * n_ + n_ * (r_ + 1);
    nnz_h_lag = n_ * r_ * (r_ + 1) / 2;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -kInf;
      x_u[i] = kInf;
    }
    x_l[n - 1] = 0.0;  // τ ≥ 0 (τ = s² or the power level λ)
    for (int a = 0; a < r_; ++a)
      for (int b = 0; b < r_; ++b) g_l[a * r_ + b] = g_u[a * r_ + b] = (a == b) ? 1.0 : 0.0;
    for (Index i = r_ * r_; i < m; ++i) {
      g_l[i] = -kInf;
      g_u[i] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (!init_x) return true;
    double tau = 0.0;
    for (int j = 0; j < n_; ++j) {
      for (int b = 0; b < r_; ++b) x[j * r_ + b] = p_.D0(j, b);
      const double v = p_.phi(j, &x[j * r_], grad_.data(), nullptr);
      tau = std::max(tau, v / p_.w(j));
    }
    x[n - 1] = tau * kStartSlack + kStartFloor;  // strictly feasible start
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = x[n - 1];
    return true;
  }
  bool eval_grad_f(Index n, const Number*, bool, Number* g) override {
    for (Index i = 0; i < n - 1; ++i) g[i] = 0.0;
    g[n - 1] = 1.0;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    for (int a = 0; a < r_; ++a)
      for (int b = 0; b < r_; ++b) {
        double acc = 0.0;
        for (int j = 0; j < n_; ++j) acc += p_.P(a, j) * x[j * r_ + b];
        g[a * r_ + b] = acc;
      }
    const double tau = x[n - 1];
    for (int j = 0; j < n_; ++j) {
      const double v = p_.phi(j, &x[j * r_], grad_.data(), nullptr);
      if (!std::isfinite(v)) return false;
      g[r_ * r_ + j] = v / p_.w(j) - tau;
    }
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* iRow, Index* jCol, Number* values) override {
    Index k = 0;
    if (values == nullptr) {
      for (int a = 0; a < r_; ++a)
        for (int b = 0; b < r_; ++b)
          for (int j = 0; j < n_; ++j) {
            iRow[k] = a * r_ + b;
            jCol[k] = j * r_ + b;
            ++k;
          }
      for (int j = 0; j < n_; ++j) {
        for (int b = 0; b < r_; ++b) {
          iRow[k] = r_ * r_ + j;
          jCol[k] = j * r_ + b;
          ++k;
        }
        iRow[k] = r_ * r_ + j;
        jCol[k] = n - 1;
        ++k;
      }
      return true;
    }
    for (int a = 0; a < r_; ++a)
      for (int b = 0; b < r_; ++b)
        for (int j = 0; j < n_; ++j) values[k++] = p_.P(a, j);
    for (int j = 0; j < n_; ++j) {
      (void)p_.phi(j, &x[j * r_], grad_.data(), nullptr);
      for (int b = 0; b < r_; ++b) values[k++] = grad_[static_cast<std::size_t>(b)] / p_.w(j);
      values[k++] = -1.0;
    }
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number, Index, const Number* lambda, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    Index k = 0;
    if (values == nullptr) {
      for (int j = 0; j < n_; ++j)
        for (int b1 = 0; b1 < r_; ++b1)
          for (int b2 = 0; b2 <= b1; ++b2) {
            iRow[k] = j * r_ + b1;
            jCol[k] = j * r_ + b2;
            ++k;
          }
      return true;
    }
    for (int j = 0; j < n_; ++j) {
      (void)p_.phi(j, &x[j * r_], grad_.data(), hess_.data());
      const double l = lambda[r_ * r_ + j] / p_.w(j);
      for (int b1 = 0; b1 < r_; ++b1)
        for (int b2 = 0; b2 <= b1; ++b2) values[k++] = l * hess_[static_cast<std::size_t>(b2 * r_ + b1)];
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    D_.resize(n_, r_);
    for (int j = 0; j < n_; ++j)
      for (int b = 0; b < r_; ++b) D_(j, b) = x[j * r_ + b];
    tau_ = x[n - 1];
  }

  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;
  Eigen::MatrixXd D_;
  double tau_ = 0.0;

 private:
  static constexpr double kInf = 2e19;          // Ipopt's default nlp_upper_bound_inf is 1e19
  static constexpr double kStartSlack = 1.05;   // start 5 % above the smallest feasible τ
  static constexpr double kStartFloor = 1e-12;  // ... and never at τ = 0
  const RowProgram& p_;
  int n_, r_;
  std::vector<double> grad_, hess_;
};

const char* return_text(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    default: return "Internal_Error";
  }
}

}  // namespace

Eigen::MatrixXd min_norm_solution(const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd PPt = P * P.transpose();
  return P.transpose() * PPt.ldlt().solve(Eigen::MatrixXd::Identity(P.rows(), P.rows()));
}

void project_onto_equalities(const Eigen::MatrixXd& P, Eigen::MatrixXd& D) {
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(P.rows(), P.rows()) - P * D;
  const Eigen::MatrixXd PPt = P * P.transpose();
  D += P.transpose() * PPt.ldlt().solve(R);
}

/// Largest unscaled KKT error (dual infeasibility, constraint violation, complementarity) of a
/// point Ipopt returns as Solved_To_Acceptable_Level that counts as optimal: Ipopt's own default
/// acceptable_tol. The programs' data are O(1) (rows scaled by 1/w_j, M_tt by 1/σ_max).
constexpr double kIpoptAcceptableKkt = 1e-6;

RowSolution solve_ipopt(const RowProgram& prog, const ProgramOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RowSolution out;
  Ipopt::SmartPtr<RowTnlp> nlp = new RowTnlp(prog);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("max_cpu_time", options.max_seconds);
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (prog.quadratic) app->Options()->SetStringValue("hessian_constant", "no");
  Ipopt::ApplicationReturnStatus st = app->Initialize();
  if (st == Ipopt::Solve_Succeeded) st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  out.solver_status = return_text(st);
  double dual_inf = 0.0, constr_viol = 0.0, complementarity = 0.0, kkt_error = 0.0;
  if (Ipopt::IsValid(app->Statistics())) {
    out.iterations = app->Statistics()->IterationCount();
    app->Statistics()->Infeasibilities(dual_inf, constr_viol, complementarity, kkt_error);
    out.dual_infeasibility = dual_inf;
  }
  switch (st) {
    case Ipopt::Solve_Succeeded: out.status = SolveStatus::kOptimal; break;
    case Ipopt::Solved_To_Acceptable_Level:
      // Ipopt stops here when `tol` cannot be met but its acceptable level held for several
      // iterations: round-off at the optimum, which depends on the BLAS kernel. The point is an
      // optimum when its own KKT error (unscaled) is within kIpoptAcceptableKkt.
      if (kkt_error <= kIpoptAcceptableKkt && constr_viol <= kIpoptAcceptableKkt) {
        out.status = SolveStatus::kOptimal;
        out.message = "Ipopt converged to its acceptable level (KKT error " + std::to_string(kkt_error) + ")";
        break;
      }
      [[fallthrough]];
    case Ipopt::Feasible_Point_Found:
      out.status = SolveStatus::kFeasible;
      out.message = "Ipopt stopped at an acceptable (not fully converged) point";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      out.status = SolveStatus::kInfeasible;
      out.message = "Ipopt detected local infeasibility";
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      out.status = SolveStatus::kLimit;
      out.message = std::string("Ipopt hit a limit: ") + out.solver_status;
      break;
    default: out.status = SolveStatus::kFailure; out.message = std::string("Ipopt failed: ") + out.solver_status;
  }
  if (nlp->D_.size() > 0) {
    out.D = nlp->D_;
    out.tau = nlp->tau_;
  } else {
    out.D = prog.D0;
    out.tau = 0.0;
    if (out.status == SolveStatus::kOptimal) out.status = SolveStatus::kFailure;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace dodeca::allocation::detail
