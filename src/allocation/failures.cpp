#include "dodeca/allocation/failures.hpp"

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/allocation/zonotope.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

#include <algorithm>

namespace dodeca::allocation {
namespace {

FailureCase analyse(const PreparedProblem& p, const std::vector<int>& failed, const FailureOptions& o) {
  FailureCase fc;
  fc.failed = failed;
  const int n = p.n();
  std::vector<int> keep;
  for (int i = 0; i < n; ++i)
    if (std::find(failed.begin(), failed.end(), i) == failed.end()) keep.push_back(i);
  AllocationProblem q;
  q.M_tt.resize(6, static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) q.M_tt.col(static_cast<Eigen::Index>(k)) = p.M_tt.col(keep[k]);
  // A failed rotor gives u = 0; with u_min > 0 that is outside its box, so the others carry
  // t^h minus nothing: t^h is unchanged.
  q.t_h = p.t_h;
  q.u_min = p.u_min;
  q.u_max = p.u_max;
  const auto K = dynamics::range_basis(q.M_tt);
  fc.dof = static_cast<int>(K.cols());
  if ((p.t_h - K * (K.transpose() * p.t_h)).norm() > tol::kLpFeasibility * std::max(1.0, p.t_h.norm())) {
    fc.message = "t^h not in range of the remaining actuation matrix";
    return fc;
  }
  // Hover input: M'⁺ t^h if strictly inside the box, else the most centred one (LP).
  const VectorX u_pinv = dynamics::pseudo_inverse(q.M_tt) * p.t_h;
  auto min_margin = [&](const VectorX& u) { return std::min((p.u_max - u.array()).minCoeff(), (u.array() - p.u_min).minCoeff()); };
  q.u_h = u_pinv;
  const double strictly_inside = min_hover_margin(p.u_min, p.u_max);
  if (!(min_margin(u_pinv) > strictly_inside)) {
    const CentredHover ch = centred_hover_input(q.M_tt, p.t_h, p.u_min, p.u_max);
    if (ch.u.size() > 0 && ch.margin > min_margin(u_pinv)) q.u_h = ch.u;
  }
  PreparedProblem pq;
  try {
    // prepare() validates u_h; the global test below decides hover feasibility exactly.
    if (min_margin(*q.u_h) > strictly_inside) pq = prepare(q);
  } catch (const std::exception& e) {
    fc.message = e.what();
  }
  // Exact hover feasibility: global authority of T' needs some prepared data (K, t_h) only.
  PreparedProblem g;
  g.M_tt = q.M_tt;
  g.t_h = q.t_h;
  g.u_min = q.u_min;
  g.u_max = q.u_max;
  g.K = K;
  g.rank = fc.dof;
  g.H = K * K.transpose();
  g.u_h = *q.u_h;
  g.margin = VectorX::Zero(q.M_tt.cols());
  const GlobalAuthority ga = global_authority(g);
  fc.hover_feasible = ga.status == SolveStatus::kOptimal && ga.sphere_radius >= 0.0;
  if (ga.status == SolveStatus::kInfeasible) fc.hover_feasible = false;
  fc.global_sphere_radius = ga.status == SolveStatus::kOptimal ? ga.sphere_radius : 0.0;
  if (pq.n() > 0) {
    const ProgramResult r = largest_sphere(pq, o.program);
    fc.status = r.status;
    fc.reoptimised = r.status == SolveStatus::kOptimal || r.status == SolveStatus::kFeasible;
    if (fc.reoptimised) {
      fc.sphere_radius = r.radius;
      fc.authority = authority(pq, r.C);
    } else {
      fc.message = r.message;
    }
  } else if (fc.message.empty()) {
    fc.message = fc.hover_feasible ? "hover feasible only on the box boundary or with a hover input not found"
                                   : "cannot hover";
  }
  return fc;
}

}  // namespace

std::vector<FailureCase> rotor_failures(const PreparedProblem& p, const FailureOptions& o) {
  std::vector<FailureCase> out;
  const int n = p.n();
  for (int i = 0; i < n; ++i) out.push_back(analyse(p, {i}, o));
  if (o.pairs && n >= kPairsFromModules)
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) out.push_back(analyse(p, {i, j}, o));
  return out;
}

}  // namespace dodeca::allocation
