// Tangent cuts of the cones of Program V.1 and of the structural cone (eq. 44): the outer
// approximation is refined where the LP point leaves a cone.
#include "cone_cuts.hpp"

#include <OsiClpSolverInterface.hpp>
#include <OsiRowCut.hpp>

#include <algorithm>

#include "structural.hpp"

namespace dodeca::optimize::mip {

double cone_violation(const Layout& L, const double* x, double u_min, double u_max) {
  double worst = 0.0;
  for (int s = 0; s < L.N; ++s) {
    const double nrm = Vector3(x[L.d(s, 0)], x[L.d(s, 1)], x[L.d(s, 2)]).norm();
    const double m = std::min(x[L.ubar] - u_min, u_max - x[L.ubar]);
    worst = std::max(worst, (nrm - m) / (u_max - u_min));
    if (!L.perspective) continue;
    for (int k = 0; k < L.K; ++k) {
      const double nq = Vector3(x[L.q(s, k, 0)], x[L.q(s, k, 1)], x[L.q(s, k, 2)]).norm();
      const double w = x[L.w(s, k)], b = x[L.b(s, k)];
      worst = std::max(worst, (nq - std::min(w - u_min * b, u_max * b - w)) / (u_max - u_min));
    }
  }
  return worst;
}

ConeCuts::ConeCuts(const Layout& L, double u_min, double u_max, double tol, double fractional_tol,
                   Clock::time_point deadline)
    : L_(L), u_min_(u_min), u_max_(u_max), tol_(tol), fractional_tol_(std::max(tol, fractional_tol)),
      deadline_(deadline) {}

void ConeCuts::generateCuts(const OsiSolverInterface& si, OsiCuts& cs, const CglTreeInfo) {
  if (Clock::now() > deadline_) return;  // no cuts ends Cbc's cut loop; the handler then stops
  // Cbc resets Clp's limits; the LP that follows this cut pass gets the wall-clock deadline
  // again (the node is then abandoned at the limit and the handler stops Cbc).
  if (const auto* clp = dynamic_cast<const OsiClpSolverInterface*>(&si); clp && wall_deadline > 0.0)
    const_cast<OsiClpSolverInterface*>(clp)->getModelPtr()->setMaximumWallSeconds(wall_deadline);
  cuts_at(si.getColSolution(), cs);
}

void ConeCuts::cuts_at(const double* x, OsiCuts& cs) {
  bool integral = true;
  for (int s = 0; s < L_.N && integral; ++s)
    for (int k = 0; k < L_.K && integral; ++k) {
      const double b = x[L_.b(s, k)];
      integral = std::min(b, 1.0 - b) <= kIntegralityTolerance;
    }
  const double keep = tol_;
  tol_ = integral ? keep : fractional_tol_;
  generate_at(x, cs, integral);
  tol_ = keep;
}

/// At an integral point a = ŵ* (exact, see exact_w) when ‖ŵ*‖ > 1 + tol; at a fractional point
/// a = the LP's ŵ when ‖ŵ‖ > 1 + fractional_tol. Written normalised, (a/‖a‖)ᵀŵ ≤ 1.
void ConeCuts::structural_cut(const double* x, bool integral, OsiCuts& cs) {
  const Structural& st = *L_.st;
  VectorX a;
  if (integral) {
    a = exact_w(L_, x);
    if (a.size() == 0) return;  // a mechanism: not a configuration of this model (connected)
  } else {
    // Only with a fixed placement: there ŵ is unique at every LP point (K constant) and the cuts
    // converge; with free sites the fractional ŵ ranges over a polytope and tangent cuts at its
    // vertices do not (measured on 4 of 5 sites: 4205 cuts, no incumbent in 30 s; without them
    // optimal in 10 s).
    if (!st.fixed_placement) return;
    a = Eigen::Map<const VectorX>(x + st.wv0, kJointDofs * st.nj);
  }
  const double nrm = a.norm();
  if (nrm <= 1.0 + (integral ? st.tol : st.fractional_tol)) return;
  std::vector<int> idx;
  std::vector<double> val;
  for (int i = 0; i < a.size(); ++i)
    if (a(i) != 0.0) {
      idx.push_back(st.wv0 + i);
      val.push_back(a(i) / nrm);
    }
  OsiRowCut rc;
  rc.setRow(static_cast<int>(idx.size()), idx.data(), val.data());
  rc.setLb(-kInf);
  rc.setUb(1.0);
  rc.setGloballyValid(true);
  cs.insert(rc);
  ++added_;
}

void ConeCuts::generate_at(const double* x, OsiCuts& cs, bool integral) {
  if (L_.st) structural_cut(x, integral, cs);
  const double ub = x[L_.ubar];
  const double scale = u_max_ - u_min_;
  for (int s = 0; s < L_.N; ++s) {
    const Vector3 d(x[L_.d(s, 0)], x[L_.d(s, 1)], x[L_.d(s, 2)]);
    // g·d ∓ ū ≤ −u_min | u_max  (tangent plane of the cone at the current point: globally valid)
    if (!L_.perspective) {
      tangent(d, {ub - u_min_, u_max_ - ub}, {L_.d(s, 0), L_.d(s, 1), L_.d(s, 2)}, Terms{{L_.ubar, -1.0}},
              Terms{{L_.ubar, 1.0}}, {-u_min_, u_max_}, scale, cs);
      continue;
    }
    for (int k = 0; k < L_.K; ++k) {
      const Vector3 q(x[L_.q(s, k, 0)], x[L_.q(s, k, 1)], x[L_.q(s, k, 2)]);
      const double w = x[L_.w(s, k)], b = x[L_.b(s, k)];
      // g·q − w + u_min b ≤ 0,  g·q + w − u_max b ≤ 0
      tangent(q, {w - u_min_ * b, u_max_ * b - w}, {L_.q(s, k, 0), L_.q(s, k, 1), L_.q(s, k, 2)},
              Terms{{L_.w(s, k), -1.0}, {L_.b(s, k), u_min_}}, Terms{{L_.w(s, k), 1.0}, {L_.b(s, k), -u_max_}}, {0.0, 0.0},
              scale, cs);
    }
  }
}

void ConeCuts::tangent(const Vector3& v, std::array<double, 2> margin, std::array<int, 3> cols, const Terms& lower_side,
                       const Terms& upper_side, std::array<double, 2> rhs, double scale, OsiCuts& cs) {
  const double nrm = v.norm();
  if (nrm <= tol_ * scale) return;
  const Vector3 g = v / nrm;
  for (std::size_t side = 0; side < 2; ++side) {
    if (nrm <= margin[side] + tol_ * scale) continue;
    std::vector<int> idx(cols.begin(), cols.end());
    std::vector<double> val{g.x(), g.y(), g.z()};
    for (const auto& [j, a] : side == 0 ? lower_side : upper_side) {
      idx.push_back(j);
      val.push_back(a);
    }
    OsiRowCut rc;
    rc.setRow(static_cast<int>(idx.size()), idx.data(), val.data());
    rc.setLb(-kInf);
    rc.setUb(rhs[side]);
    rc.setGloballyValid(true);
    cs.insert(rc);
    ++added_;
  }
}

}  // namespace dodeca::optimize::mip
