// The most centred hover input (Chebyshev centre of the hover fibre in the box) by an LP with Ipopt.
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include "dodeca/allocation/problem.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"

namespace dodeca::allocation {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class CentredHoverLp final : public Ipopt::TNLP {
 public:
  CentredHoverLp(const Eigen::MatrixXd& P, const Eigen::VectorXd& q, const Eigen::VectorXd& u0, double lo, double hi)
      : P_(P), q_(q), u0_(u0), lo_(lo), hi_(hi), n_(static_cast<int>(P.cols())), r_(static_cast<int>(P.rows())) {}
  bool get_nlp_info(Index& n, Index& m, Index& nnz_j, Index& nnz_h, IndexStyleEnum& st) override {
    n = n_ + 1;
    m = r_ + 2 * n_;
    nnz_j = r_ * n_ + 4 * n_;
    nnz_h = 0;
    st = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n - 1; ++i) {
      xl[i] = -kInf;
      xu[i] = kInf;
    }
    xl[n - 1] = -(hi_ - lo_);
    xu[n - 1] = 0.5 * (hi_ - lo_);
    for (int a = 0; a < r_; ++a) gl[a] = gu[a] = q_(a);
    for (int i = 0; i < n_; ++i) {
      gl[r_ + i] = lo_;  // u_i − δ ≥ u_min
      gu[r_ + i] = kInf;
      gl[r_ + n_ + i] = -kInf;  // u_i + δ ≤ u_max
      gu[r_ + n_ + i] = hi_;
    }
    (void)m;
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    double d = 0.5 * (hi_ - lo_);
    for (int i = 0; i < n_; ++i) {
      x[i] = u0_(i);
      d = std::min({d, u0_(i) - lo_, hi_ - u0_(i)});
    }
    x[n - 1] = d;
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = -x[n - 1];
    return true;
  }
  bool eval_grad_f(Index n, const Number*, bool, Number* g) override {
    for (Index i = 0; i < n; ++i) g[i] = 0.0;
    g[n - 1] = -1.0;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    for (int a = 0; a < r_; ++a) {
      double s = 0;
      for (int j = 0; j < n_; ++j) s += P_(a, j) * x[j];
      g[a] = s;
    }
    for (int i = 0; i < n_; ++i) {
      g[r_ + i] = x[i] - x[n - 1];
      g[r_ + n_ + i] = x[i] + x[n - 1];
    }
    return true;
  }
  bool eval_jac_g(Index n, const Number*, bool, Index, Index, Index* ir, Index* jc, Number* v) override {
    Index k = 0;
    for (int a = 0; a < r_; ++a)
      for (int j = 0; j < n_; ++j) {
        if (v == nullptr) { ir[k] = a; jc[k] = j; } else { v[k] = P_(a, j); }
        ++k;
      }
    for (int i = 0; i < n_; ++i)
      for (int side = 0; side < 2; ++side) {
        const Index row = r_ + side * n_ + i;
        if (v == nullptr) { ir[k] = row; jc[k] = i; ir[k + 1] = row; jc[k + 1] = n - 1; }
        else { v[k] = 1.0; v[k + 1] = side == 0 ? -1.0 : 1.0; }
        k += 2;
      }
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number, Index, const Number*, bool, Index, Index*, Index*, Number*) override {
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    u_ = Eigen::Map<const Eigen::VectorXd>(x, n_);
    delta_ = x[n - 1];
  }
  Eigen::VectorXd u_;
  double delta_ = -1.0;

 private:
  static constexpr double kInf = 2e19;
  Eigen::MatrixXd P_;
  Eigen::VectorXd q_, u0_;
  double lo_, hi_;
  int n_, r_;
};

}  // namespace

CentredHover centred_hover_input(const ActuationMatrix& M_tt, const Wrench& t_h, double u_min, double u_max) {
  const auto K = dynamics::range_basis(M_tt);
  const Eigen::MatrixXd P = K.transpose() * M_tt;
  const Eigen::VectorXd q = K.transpose() * t_h;
  const Eigen::VectorXd u0 = dynamics::pseudo_inverse(M_tt) * t_h;
  Ipopt::SmartPtr<CentredHoverLp> lp = new CentredHoverLp(P, q, u0, u_min, u_max);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetNumericValue("tol", kCentredHoverTol);
  CentredHover out;
  Ipopt::ApplicationReturnStatus st = app->Initialize();
  if (st == Ipopt::Solve_Succeeded) st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(lp)));
  out.status = (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level) ? SolveStatus::kOptimal
               : st == Ipopt::Infeasible_Problem_Detected                             ? SolveStatus::kInfeasible
                                                                                       : SolveStatus::kFailure;
  if (lp->u_.size() == M_tt.cols()) {
    // Restore M_tt u = t^h exactly (minimum-norm correction), then measure the true margin.
    out.u = lp->u_ + dynamics::pseudo_inverse(M_tt) * (t_h - M_tt * lp->u_);
    out.margin = std::min((u_max - out.u.array()).minCoeff(), (out.u.array() - u_min).minCoeff());
  }
  return out;
}

}  // namespace dodeca::allocation
