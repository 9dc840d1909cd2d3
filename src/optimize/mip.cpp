#include "dodeca/optimize/mip.hpp"

#include <CbcModel.hpp>
#include <CbcCutGenerator.hpp>
#include <CbcEventHandler.hpp>
#include <CglCutGenerator.hpp>
#include <CoinPackedMatrix.hpp>
#include <CoinTime.hpp>
#include <CoinPackedVector.hpp>
#include <OsiAuxInfo.hpp>
#include <OsiClpSolverInterface.hpp>
#include <OsiCuts.hpp>
#include <OsiRowCut.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <random>

#include "dodeca/config/configuration.hpp"
#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/structure/beam_element.hpp"
#include "dodeca/structure/compliance_solver.hpp"
#include "dodeca/structure/indicators.hpp"
#include "dodeca/structure/load_cases.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::optimize {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = 1e30;  // Osi's infinity convention (COIN_DBL_MAX is also accepted)
/// Integrality threshold when decoding a Cbc solution.
constexpr double kBinaryHalf = 0.5;
/// A binary within this of 0 or 1 counts as integral (Cbc's default integer tolerance).
constexpr double kIntegralityTolerance = 1e-6;
/// Seconds between progress reports from the event handler.
constexpr double kProgressPeriod = 1.0;
/// Cut passes at the root and at other nodes (tangent cuts converge geometrically).
constexpr int kRootCutPasses = 50;
constexpr int kNodeCutPasses = 5;
/// Symmetric start (symmetric_start): orbit size of C3v, the box |coordinate| <= kOrbitBox of the
/// orbit representatives, and the angle (degrees) within which an image of a rotor must be in H.
constexpr int kOrbitSize = 6;
constexpr int kOrbitBox = 3;
constexpr double kOrbitAngleDeg = 1e-6;
/// Least time (seconds) left for Cbc's branch and bound to be started at all.
constexpr double kMinBranchAndBoundSeconds = 0.5;
/// Cbc is started only if its budget exceeds this many root-LP times (it cannot stop inside an LP).
constexpr double kRootLpRepeats = 1.0;
/// Cut-and-resolve rounds for the LP of a warm start (binaries fixed) to reach the cones.
constexpr int kStartCutRounds = 500;
/// CbcModel special option bit 2 (4): do not re-solve an integral solution with the integers
/// fixed (that LP lacks the node's local cone cuts).
constexpr int kKeepNodeSolution = 4;
/// Cbc's own stopping gaps (relative, absolute) on the outer approximation's objective r.
constexpr double kCbcRelativeGap = 1e-7;
constexpr double kCbcAbsoluteGap = 1e-9;
/// Relative agreement of the model value and the exact re-score for status `optimal` (on top of
/// the Lawson bracket `minimax_tolerance`).
constexpr double kOptimalAgreement = 1e-6;

/// Relative agreement of the model's ‖K⁺c‖ (J_V, k_D) and the structure library's (its own
/// frame) for status `optimal` with the structural constraint; both are sparse Cholesky solves
/// of the same frame (measured agreement ~1e-12).
constexpr double kDeflectionAgreement = 1e-6;
/// Clp scaling mode with the structural rows: 1 = equilibrium (the default, 3 = automatic,
/// picked geometric scaling and took 2–3× longer on the ring-of-six test, measured).
constexpr int kStructuralScaling = 1;
/// Entries of k_D below this times its largest are round-off (the smallest genuine ones, the
/// rotational terms, are ~1e-6 of the largest).
constexpr double kStiffnessRoundoff = 1e-12;
/// DOFs per joint and per module (20 vertex joints).
constexpr int kJointDofs = 6;
constexpr int kModuleDofs = kJointDofs * geometry::kNumVertices;

/// One rotor/spin option of a site.
struct Option {
  int rotor;
  Spin spin;
};

/// The structural constraint eqs. (40)–(44) in the model. Scaling (docs/optimize.md): the
/// displacement is ŵ = w/λ (so ‖ŵ‖ ≤ 1, box |ŵ_j| ≤ 1) and loads are in units of c_ref = m g/20
/// (a joint's weight share), so the balance rows (λ/c_ref) Σ_x (k_x ŵ_x)_d = c_d/c_ref have O(1)
/// load terms and stiffness terms λ k/c_ref (about 1e-2 .. 2e4 at λ = 2 mm). The per-site columns
/// ("ŷ") are the copies ŵ_x of ŵ on site x's joints with `deflection_copies` (box 1), otherwise the
/// products y_{x,d}/c_ref = χ_x (λ/c_ref)(k_x ŵ)_d (box M̂).
struct Structural {
  double lambda = 0.0;   ///< λ (m)
  double load_ref = 1.0;  ///< c_ref (N): scale of the joint loads
  int nj = 0;            ///< |J_V|
  int wv0 = 0;           ///< first column of ŵ (6 nj)
  /// First per-site column of each site (120 columns), −1 for a site that is always occupied (the
  /// root, or every site with fixed positions): there χ_x = 1 and k_x ŵ enters the balance rows directly.
  std::vector<int> y0;
  ExtendedJointList ext;
  std::vector<Vector3> eta;  ///< rotor direction of each option
  std::vector<double> eps;   ///< spin sign of each option
  double k_th = 0.0, k_to = 0.0, weight = 0.0;  ///< weight = m g of one module
  double tol = 0.0, fractional_tol = 0.0;
  bool fixed_placement = false;  ///< every site always occupied (K constant)
  int wv(int j, int c) const { return wv0 + kJointDofs * j + c; }
  int y(int s, int l) const { return y0[static_cast<std::size_t>(s)] + l; }
};

/// Column indices of the model.
struct Layout {
  int N = 0, K = 0;
  int n = 0;
  int fcols = 0;                  ///< number of force columns (3 for 6DOF, 1 for 4DOF)
  std::vector<int> force_axes;    ///< the force axes in range(H)
  int b0 = 0, chi0 = 0, w0 = 0, ws0 = 0, d0 = 0, q0 = 0, p0 = 0, flow0 = 0, ubar = 0, r = 0, total = 0;
  std::vector<std::array<int, 2>> arcs;  ///< directed edges (site, site)
  bool perspective = true;               ///< option cones (perspective formulation) present
  std::shared_ptr<const Structural> st;  ///< structural constraint (eqs. 43–44), or null
  int b(int s, int k) const { return b0 + s * K + k; }
  int chi(int s) const { return chi0 + s; }
  int w(int s, int k) const { return w0 + s * K + k; }
  int ws(int s) const { return ws0 + s; }
  int d(int s, int c) const { return d0 + 3 * s + c; }
  int q(int s, int k, int c) const { return q0 + (s * K + k) * 3 + c; }
  int p(int s, int k, int c) const { return p0 + (s * K + k) * fcols + c; }
  int flow(int a) const { return flow0 + a; }
};

/// K⁺c (m) on J_V for the K of the occupied sites (eq. 42, assembled from k_D) and a load c on J_V:
/// zero on the joints of empty sites. The occupied joints' K, their rigid modes (eq. 21) and the
/// structure library's sparse K⁺ solver. Empty if the placed frame is a mechanism.
VectorX model_displacement(const ExtendedJointList& ext, const std::vector<int>& occupied, const VectorX& c) {
  const auto nj = static_cast<int>(ext.joints_m.size());
  std::vector<int> local(static_cast<std::size_t>(nj), -1), global;
  for (int s : occupied)
    for (int j : ext.site_joints[static_cast<std::size_t>(s)])
      if (local[static_cast<std::size_t>(j)] < 0) {
        local[static_cast<std::size_t>(j)] = static_cast<int>(global.size());
        global.push_back(j);
      }
  const auto m = static_cast<int>(global.size());
  if (m < 2) return {};
  std::vector<Eigen::Triplet<double, int>> trip;
  const MatrixX& kD = ext.module_stiffness;
  for (int s : occupied) {
    const auto& J = ext.site_joints[static_cast<std::size_t>(s)];
    for (int a = 0; a < kModuleDofs; ++a)
      for (int b = 0; b < kModuleDofs; ++b)
        if (kD(a, b) != 0.0)
          trip.emplace_back(kJointDofs * local[static_cast<std::size_t>(J[static_cast<std::size_t>(a / kJointDofs)])] + a % kJointDofs,
                            kJointDofs * local[static_cast<std::size_t>(J[static_cast<std::size_t>(b / kJointDofs)])] + b % kJointDofs,
                            kD(a, b));
  }
  structure::SparseMatrix K(kJointDofs * m, kJointDofs * m);
  K.setFromTriplets(trip.begin(), trip.end());
  K.makeCompressed();
  structure::Frame f;  // joints only (metres), for the rigid modes
  f.length_unit_m = 1.0;
  for (int j : global) f.joints.push_back(ext.joints_m[static_cast<std::size_t>(j)]);
  const structure::CompliancePseudoInverse solver(K, structure::rigid_body_modes(f));
  if (!solver.ok()) return {};
  VectorX cl(kJointDofs * m);
  for (int i = 0; i < m; ++i) cl.segment<kJointDofs>(kJointDofs * i) = c.segment<kJointDofs>(kJointDofs * global[static_cast<std::size_t>(i)]);
  const VectorX v = solver.apply(cl);
  VectorX out = VectorX::Zero(kJointDofs * nj);
  for (int i = 0; i < m; ++i) out.segment<kJointDofs>(kJointDofs * global[static_cast<std::size_t>(i)]) = v.segment<kJointDofs>(kJointDofs * i);
  return out;
}

/// The hover load c on J_V from the column values x (w_{s,k}, χ_s): linear in the variables; at
/// integral points w_{s,k} = ū b_{s,k} and c is the load of `hover_load`.
VectorX model_load(const Layout& L, const double* x) {
  const Structural& st = *L.st;
  VectorX c = VectorX::Zero(kJointDofs * st.nj);
  constexpr double share = 1.0 / geometry::kNumVertices;
  for (int s = 0; s < L.N; ++s) {
    Vector3 f = -st.weight * x[L.chi(s)] * Vector3::UnitZ(), t = Vector3::Zero();
    for (int k = 0; k < L.K; ++k) {
      f += st.k_th * x[L.w(s, k)] * st.eta[static_cast<std::size_t>(k)];
      t += st.k_to * st.eps[static_cast<std::size_t>(k)] * x[L.w(s, k)] * st.eta[static_cast<std::size_t>(k)];
    }
    for (int j : st.ext.site_joints[static_cast<std::size_t>(s)]) {
      c.segment<3>(kJointDofs * j) += share * f;
      c.segment<3>(kJointDofs * j + 3) += share * t;
    }
  }
  return c;
}

/// The exact min-norm ŵ* = K⁺c/λ of the configuration at an integral point x (eqs. 43–44: every
/// feasible ŵ there is ŵ* + null(K) with (ŵ*)ᵀ(null part) = 0, so the tangent cut at a = ŵ*
/// decides ‖K⁺c‖ ≤ λ exactly). Empty for a mechanism.
VectorX exact_w(const Layout& L, const double* x) {
  std::vector<int> occupied;
  for (int s = 0; s < L.N; ++s)
    if (x[L.chi(s)] >= kBinaryHalf) occupied.push_back(s);
  VectorX v = model_displacement(L.st->ext, occupied, model_load(L, x));
  if (v.size() > 0) v /= L.st->lambda;
  return v;
}

/// ‖ŵ*‖ − 1 at an integral point (relative violation of ‖K⁺c‖ ≤ λ); +inf for a mechanism, 0 if off.
double structural_violation(const Layout& L, const double* x) {
  if (!L.st) return 0.0;
  const VectorX a = exact_w(L, x);
  return a.size() == 0 ? kInf : a.norm() - 1.0;
}

/// Tangent cuts for the cones ‖d_s‖ ≤ ū − u_min and ‖d_s‖ ≤ u_max − ū (Program V.1).
class ConeCuts : public CglCutGenerator {
 public:
  using Terms = std::vector<std::pair<int, double>>;
  /// `tol`: violation (relative to u_max − u_min) cut off at integral points; `fractional_tol`:
  /// the (looser) one at LP points with a fractional binary, where cuts only tighten the bound.
  ConeCuts(const Layout& L, double u_min, double u_max, double tol, double fractional_tol = 0.0,
           Clock::time_point deadline = Clock::time_point::max())
      : L_(L), u_min_(u_min), u_max_(u_max), tol_(tol), fractional_tol_(std::max(tol, fractional_tol)),
        deadline_(deadline) {}
  void generateCuts(const OsiSolverInterface& si, OsiCuts& cs, const CglTreeInfo = CglTreeInfo()) override {
    if (Clock::now() > deadline_) return;  // no cuts ends Cbc's cut loop; the handler then stops
    // Cbc resets Clp's limits; the LP that follows this cut pass gets the wall-clock deadline
    // again (the node is then abandoned at the limit and the handler stops Cbc).
    if (const auto* clp = dynamic_cast<const OsiClpSolverInterface*>(&si); clp && wall_deadline_ > 0.0)
      const_cast<OsiClpSolverInterface*>(clp)->getModelPtr()->setMaximumWallSeconds(wall_deadline_);
    const double* x = si.getColSolution();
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
  /// Tangent cuts aᵀŵ ≤ ‖a‖ of the structural cone ‖ŵ‖ ≤ 1 (eq. 44, scaled): at an integral point
  /// a = ŵ* (exact, see exact_w) when ‖ŵ*‖ > 1 + tol; at a fractional point a = the LP's ŵ when
  /// ‖ŵ‖ > 1 + fractional_tol. Written normalised, (a/‖a‖)ᵀŵ ≤ 1.
  void structural_cut(const double* x, bool integral, OsiCuts& cs) {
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
  /// Tangent cuts of every cone violated at the point x (column values): the site cones
  /// ‖d_s‖ ≤ ū − u_min, ‖d_s‖ ≤ u_max − ū and, with `perspective`, the option cones
  /// ‖q_{s,k}‖ ≤ w_{s,k} − u_min b_{s,k}, ‖q_{s,k}‖ ≤ u_max b_{s,k} − w_{s,k}.
  void generate_at(const double* x, OsiCuts& cs, bool integral = true) {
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
  CglCutGenerator* clone() const override { return new ConeCuts(*this); }
  int added() const { return added_; }

 private:
  /// Cuts g·v + terms[side] ≤ rhs[side] for the sides whose cone ‖v‖ ≤ margin[side] is
  /// violated by more than tol·scale (g = v/‖v‖).
  void tangent(const Vector3& v, std::array<double, 2> margin, std::array<int, 3> cols, const Terms& lower_side,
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
  Layout L_;
  double u_min_, u_max_, tol_, fractional_tol_;
  Clock::time_point deadline_;

 public:
  double wall_deadline_ = 0.0;  ///< CoinWallclockTime() at the deadline (0: none)

 private:
  int added_ = 0;
};

/// Largest cone violation of a solution vector (relative to u_max − u_min), site and option cones.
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

std::vector<ModuleSpec> decode(const Layout& L, const std::vector<LatticePoint>& sites,
                               const std::vector<Option>& opts, const double* x) {
  std::vector<ModuleSpec> m;
  for (int s = 0; s < L.N; ++s) {
    if (x[L.chi(s)] < kBinaryHalf) continue;
    int kbest = 0;
    for (int k = 1; k < L.K; ++k)
      if (x[L.b(s, k)] > x[L.b(s, kbest)]) kbest = k;
    m.push_back({sites[static_cast<std::size_t>(s)], opts[static_cast<std::size_t>(kbest)].rotor,
                 opts[static_cast<std::size_t>(kbest)].spin});
  }
  return m;
}

/// Event handler: rejects incumbents that violate the cones, re-scores accepted ones exactly
/// outside the model, reports progress.
class Handler : public CbcEventHandler {
 public:
  Handler(const Layout& L, const std::vector<LatticePoint>& sites, const std::vector<Option>& opts,
          const MipOptions& o, const ModuleParams& params, const ProgressCallback& progress, Clock::time_point t0,
          MipResult* out)
      : L_(L), sites_(sites), opts_(opts), o_(o), params_(params), progress_(progress), t0_(t0), out_(out) {}
  CbcAction event(CbcEvent e) override {
    const double t = std::chrono::duration<double>(Clock::now() - t0_).count();
    if (t > stop_at_ || o_.cancel.requested()) {
      timed_out_ = true;
      return stop;  // Cbc checks maximumSeconds only between nodes; this also stops long cut loops
    }
    if (e == beforeSolution1 || e == beforeSolution2) {
      // Cbc puts the candidate in bestSolution() for this event. A candidate outside a cone
      // (e.g. from a heuristic) is rejected, and its tangent cuts go to the global cut pool so
      // that no node accepts the same point again (outer approximation stays exact at
      // incumbents).
      const double* x = model_->bestSolution();
      if (!x) return noAction;
      if (cone_violation(L_, x, params_.u_min, params_.u_max) <= o_.cone_violation &&
          structural_violation(L_, x) <= o_.deflection_violation)
        return noAction;
      OsiCuts cs;
      ConeCuts at(L_, params_.u_min, params_.u_max, o_.cone_violation);
      at.generate_at(x, cs);
      for (int i = 0; i < cs.sizeRowCuts(); ++i) {
        model_->makeGlobalCut(cs.rowCutPtr(i));
        ++global_cuts_;
      }
      ++rejected_;
      return killSolution;
    }
    if (e == solution || e == heuristicSolution) {
      const double* x = model_->bestSolution();
      if (x) {
        const auto m = decode(L_, sites_, opts_, x);
        Constraints k = o_.constraints;
        const Score s = score(m, params_, o_.objective, k, o_.score);
        if (s.feasible && (!out_->found || s.merit > out_->score.merit)) {
          out_->found = true;
          out_->best = m;
          out_->score = s;
          out_->model_value = x[L_.r];
        }
      }
    }
    if (progress_ && (t - last_ >= kProgressPeriod || e == solution)) {
      last_ = t;
      Progress p;
      p.seconds = t;
      p.phase = "mip";
      p.has_incumbent = out_->found;
      p.incumbent = out_->score.value;
      // Cbc's best possible value is a bound once the root is processed; before, the root LP's.
      p.bound = model_->getNodeCount() > 0 ? -model_->getBestPossibleObjValue() : root_bound_;
      p.has_bound = std::isfinite(p.bound) && std::abs(p.bound) < kInf;
      if (p.has_incumbent && p.has_bound && p.incumbent > 0.0) p.gap = std::max(0.0, (p.bound - p.incumbent) / p.incumbent);
      p.nodes = model_->getNodeCount();
      progress_(p);
    }
    return noAction;
  }
  CbcEventHandler* clone() const override { return new Handler(*this); }

 private:
  Layout L_;
  const std::vector<LatticePoint>& sites_;
  const std::vector<Option>& opts_;
  const MipOptions& o_;
  const ModuleParams& params_;
  const ProgressCallback& progress_;
  Clock::time_point t0_;
  MipResult* out_;
  double last_ = -1.0;

 public:
  bool timed_out_ = false;
  double root_bound_ = kInf;  ///< the root LP's value (set before the branch and bound)
  double stop_at_ = kInf;     ///< seconds since t0 at which Cbc is stopped
  int rejected_ = 0;     ///< candidate incumbents killed for a cone violation
  int global_cuts_ = 0;  ///< tangent cuts added to the global pool at rejected candidates
};

/// The first `count` (≥ 6) of the 26 directions of {−1, 0, 1}³ \ 0, normalised: the 6 axes, then
/// the 12 edge and the 8 corner diagonals.
std::vector<Vector3> initial_directions(int count) {
  std::vector<Vector3> axes, edges, corners;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        const int nz = (a != 0) + (b != 0) + (c != 0);
        if (nz == 0) continue;
        (nz == 1 ? axes : nz == 2 ? edges : corners).push_back(Vector3(a, b, c).normalized());
      }
  std::vector<Vector3> all = axes;
  all.insert(all.end(), edges.begin(), edges.end());
  all.insert(all.end(), corners.begin(), corners.end());
  all.resize(std::min<std::size_t>(all.size(), static_cast<std::size_t>(std::max(6, count))));
  return all;
}

/// True when every module of `start` lies in `sites` after translating some module to the root
/// (and rotating by 0, 120 or 240° about z).
bool start_fits(const std::vector<ModuleSpec>& start, const std::vector<LatticePoint>& sites) {
  const std::set<LatticePoint> V(sites.begin(), sites.end());
  std::vector<LatticePoint> pts;
  for (const auto& x : start) pts.push_back(x.lattice);
  for (int rot = 0; rot < 3; ++rot) {
    for (const auto& r : pts) {
      bool all = true;
      for (const auto& x : pts) all = all && V.count(LatticePoint{x[0] - r[0], x[1] - r[1], x[2] - r[2]});
      if (all) return true;
    }
    for (auto& x : pts) x = geometry::rotate_120_about_z(x);
  }
  return false;
}

/// Where a start configuration sits in the model.
struct StartPlacement {
  std::vector<int> option;  ///< option index per site, −1 for an empty site
  int root_module = 0;      ///< the module placed at the root
  int rotation = 0;         ///< number of 120° rotations about z applied
};

/// Places `start` in the site set: every module as the root in turn, each of the 3 rotations
/// about z (only the identity without symmetry rows); returns "" and fills `placement`, or why
/// no placement fits.
std::string place_start(const std::vector<ModuleSpec>& start, const std::vector<LatticePoint>& sites,
                        const std::vector<Option>& opts, bool symmetry_rows, StartPlacement& placement) {
  std::map<LatticePoint, int> site_index;
  for (std::size_t s = 0; s < sites.size(); ++s) site_index[sites[s]] = static_cast<int>(s);
  std::string why = "start: no module can be the root with all modules inside the " + std::to_string(sites.size()) +
                    " sites";
  for (int rot = 0; rot < (symmetry_rows ? 3 : 1); ++rot) {
    std::vector<ModuleSpec> m = start;
    for (auto& x : m)
      for (int t = 0; t < rot; ++t) {
        x.lattice = geometry::rotate_120_about_z(x.lattice);
        x.rotor = geometry::rotate_rotor_120_about_z(x.rotor);
      }
    for (std::size_t root = 0; root < m.size(); ++root) {
      std::vector<int> option(sites.size(), -1);
      bool fits = true;
      for (const auto& x : m) {
        LatticePoint p{x.lattice[0] - m[root].lattice[0], x.lattice[1] - m[root].lattice[1],
                       x.lattice[2] - m[root].lattice[2]};
        const auto it = site_index.find(p);
        if (it == site_index.end() || option[static_cast<std::size_t>(it->second)] >= 0) {
          fits = false;
          break;
        }
        int k_on = -1;
        for (std::size_t k = 0; k < opts.size(); ++k)
          if (opts[k].rotor == x.rotor && opts[k].spin == x.spin) k_on = static_cast<int>(k);
        if (k_on < 0) {
          why = "start: rotor " + std::to_string(x.rotor) + " is not among the model's rotor options";
          fits = false;
          break;
        }
        option[static_cast<std::size_t>(it->second)] = k_on;
      }
      if (!fits) continue;
      if (symmetry_rows) {
        long long t1 = 0, t2 = 0;
        for (std::size_t s = 0; s < sites.size(); ++s)
          if (option[s] >= 0) {
            t1 += sites[s][0] - sites[s][1];
            t2 += sites[s][0] - sites[s][2];
          }
        if (t1 < 0 || t2 < 0) {
          why = "start: no placement satisfies the symmetry-breaking rows";
          continue;
        }
      }
      placement.option = option;
      placement.root_module = static_cast<int>(root);
      placement.rotation = rot;
      return {};
    }
  }
  return why;
}

}  // namespace

std::string MipOptions::validate() const {
  if (objective != Objective::kTorque)
    return std::string("--method mip: objective '") + to_string(objective) +
           "' is not in the mixed-integer model (only torque, Program V.1); use --method search";
  if (constraints.dof != 6 && constraints.dof != 4) return "--method mip: --dof must be 6 or 4 (H fixed), got " + std::to_string(constraints.dof);
  if (modules < 1) return "--modules: must be >= 1";
  if (!(time_limit > 0.0)) return "--time-limit: must be > 0";
  if (threads < 1) return "--threads: must be >= 1";
  if (!(force_big_m > 0.0)) return "force_big_m: must be > 0";
  if (!(cone_violation > 0.0)) return "cone_violation: must be > 0";
  if (!(fractional_cone_violation >= cone_violation)) return "fractional_cone_violation: must be >= cone_violation";
  if (initial_cone_directions < 6 || initial_cone_directions > 26) return "initial_cone_directions: must be in 6..26";
  if (initial_option_directions < 6 || initial_option_directions > 26) return "initial_option_directions: must be in 6..26";
  if (sites) {
    if (std::find(sites->begin(), sites->end(), LatticePoint{0, 0, 0}) == sites->end())
      return "sites: must contain the root (0, 0, 0)";
    if (fixed_positions && static_cast<int>(sites->size()) != modules)
      return "sites: with fixed_positions the number of sites must equal --modules";
  }
  if (!constraints.min_authority.empty()) return "--method mip: --min-authority is not in the model; use --method search";
  if (!(std::isfinite(max_hover_deflection) && max_hover_deflection >= 0.0)) {
    std::ostringstream os;
    os << "max_hover_deflection: must be finite and >= 0 (metres, 0 = off), got " << max_hover_deflection;
    return os.str();
  }
  if (!(deflection_violation > 0.0)) return "deflection_violation: must be > 0";
  if (!(fractional_deflection_violation >= deflection_violation))
    return "fractional_deflection_violation: must be >= deflection_violation";
  if (std::string w = constraints.validate(); !w.empty()) return w;
  return score.validate();
}

ExtendedJointList extended_joint_list(const std::vector<LatticePoint>& sites, const ModuleParams& params) {
  const auto& D = geometry::dodecahedron();
  const double merge = structure::FrameOptions{}.merge_tolerance;  // inradius units, as build_frame
  ExtendedJointList ext;
  std::vector<Vector3> pts;  // inradius units
  std::map<std::array<long long, 3>, std::vector<int>> cells;
  auto cell = [&](const Vector3& p) {
    return std::array<long long, 3>{std::llround(p.x() / merge), std::llround(p.y() / merge), std::llround(p.z() / merge)};
  };
  for (const auto& site : sites) {
    std::array<int, geometry::kNumVertices> J{};
    const Vector3 centre = geometry::lattice_to_body(site);
    for (int g = 0; g < geometry::kNumVertices; ++g) {
      const Vector3 p = centre + D.vertices[static_cast<std::size_t>(g)];
      const auto c = cell(p);
      int idx = -1;
      for (long long dx = -1; dx <= 1 && idx < 0; ++dx)
        for (long long dy = -1; dy <= 1 && idx < 0; ++dy)
          for (long long dz = -1; dz <= 1 && idx < 0; ++dz) {
            const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == cells.end()) continue;
            for (int q : it->second)
              if ((pts[static_cast<std::size_t>(q)] - p).norm() <= merge) idx = q;
          }
      if (idx < 0) {
        idx = static_cast<int>(pts.size());
        pts.push_back(p);
        cells[c].push_back(idx);
      }
      J[static_cast<std::size_t>(g)] = idx;
    }
    ext.site_joints.push_back(J);
  }
  for (const auto& p : pts) ext.joints_m.push_back(p * params.inradius_m);
  // k_D: the 30 members of one module (structure::global_beam_stiffness, metres), DOF 6g + c.
  const structure::BeamSection section = structure::tube_section(params.tube);
  ext.module_stiffness = MatrixX::Zero(kModuleDofs, kModuleDofs);
  for (const auto& e : D.edges) {
    const structure::BeamMatrix k = structure::global_beam_stiffness(
        section, D.vertices[static_cast<std::size_t>(e[0])] * params.inradius_m,
        D.vertices[static_cast<std::size_t>(e[1])] * params.inradius_m);
    for (int r = 0; r < 12; ++r)
      for (int c = 0; c < 12; ++c)
        ext.module_stiffness(kJointDofs * e[static_cast<std::size_t>(r / 6)] + r % 6,
                             kJointDofs * e[static_cast<std::size_t>(c / 6)] + c % 6) += k(r, c);
  }
  // Entries at round-off level (Tᵀ k T of the rotated members leaves ~1e-16 relative residue where
  // the exact value is 0: 200 of 2344 non-zeros) are zeroed: they would enter the LP as
  // meaningless tiny coefficients.
  const double floor = kStiffnessRoundoff * ext.module_stiffness.cwiseAbs().maxCoeff();
  ext.module_stiffness = ext.module_stiffness.unaryExpr([floor](double v) { return std::abs(v) < floor ? 0.0 : v; });
  return ext;
}

Eigen::SparseMatrix<double> placed_stiffness(const ExtendedJointList& ext, const std::vector<int>& occupied_sites) {
  std::vector<Eigen::Triplet<double, int>> trip;
  for (int s : occupied_sites) {
    const auto& J = ext.site_joints.at(static_cast<std::size_t>(s));
    for (int a = 0; a < kModuleDofs; ++a)
      for (int b = 0; b < kModuleDofs; ++b)
        if (ext.module_stiffness(a, b) != 0.0)
          trip.emplace_back(kJointDofs * J[static_cast<std::size_t>(a / kJointDofs)] + a % kJointDofs,
                            kJointDofs * J[static_cast<std::size_t>(b / kJointDofs)] + b % kJointDofs,
                            ext.module_stiffness(a, b));
  }
  const auto n = static_cast<int>(kJointDofs * ext.joints_m.size());
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(trip.begin(), trip.end());
  K.makeCompressed();
  return K;
}

VectorX hover_load(const ExtendedJointList& ext, const std::vector<std::optional<ModuleSpec>>& placement,
                   const ModuleParams& params, double ubar) {
  if (placement.size() != ext.site_joints.size())
    throw InputError("placement: expected " + std::to_string(ext.site_joints.size()) + " sites, got " +
                     std::to_string(placement.size()));
  const auto& H = geometry::rotor_directions();
  VectorX c = VectorX::Zero(static_cast<Eigen::Index>(kJointDofs * ext.joints_m.size()));
  constexpr double share = 1.0 / geometry::kNumVertices;
  for (std::size_t s = 0; s < placement.size(); ++s) {
    if (!placement[s]) continue;
    const Vector3& eta = H.at(static_cast<std::size_t>(placement[s]->rotor)).eta;
    const Vector3 f = params.thrust_coefficient_n * ubar * eta - params.mass_kg * kGravity * Vector3::UnitZ();
    const Vector3 t = params.torque_coefficient_nm * spin_sign(placement[s]->spin) * ubar * eta;
    for (int j : ext.site_joints[s]) {
      c.segment<3>(kJointDofs * j) += share * f;
      c.segment<3>(kJointDofs * j + 3) += share * t;
    }
  }
  return c;
}

double uniform_hover_deflection(const std::vector<ModuleSpec>& modules, const ModuleParams& params) {
  return hover_deflection(modules, params, HoverMode::kUniform);
}

namespace {
/// ‖K⁺c‖ (m) by the model's data (J_V, k_D) for a placement (module per site or none) at its
/// uniform hover input ū = n m g/(k_th Σ η_z). NaN for a mechanism or Σ η_z ≤ 0.
double placement_deflection(const ExtendedJointList& ext, const std::vector<std::optional<ModuleSpec>>& placement,
                            const ModuleParams& params) {
  const auto& H = geometry::rotor_directions();
  std::vector<int> occupied;
  double sum_z = 0.0;
  for (std::size_t s = 0; s < placement.size(); ++s)
    if (placement[s]) {
      occupied.push_back(static_cast<int>(s));
      sum_z += H.at(static_cast<std::size_t>(placement[s]->rotor)).eta.z();
    }
  if (!(sum_z > 0.0)) return std::nan("");
  const double ubar = static_cast<double>(occupied.size()) * params.mass_kg * kGravity / (params.thrust_coefficient_n * sum_z);
  const VectorX v = model_displacement(ext, occupied, hover_load(ext, placement, params, ubar));
  return v.size() ? v.norm() : std::nan("");
}
}  // namespace

std::vector<LatticePoint> graph_sites(int k) {
  std::set<LatticePoint> V{{0, 0, 0}};
  std::vector<LatticePoint> frontier{{0, 0, 0}};
  for (int i = 0; i < k; ++i) {
    std::vector<LatticePoint> next;
    for (const auto& x : frontier)
      for (const auto& d : geometry::neighbour_offsets()) {
        const LatticePoint y = geometry::operator+(x, d);
        if (V.insert(y).second) next.push_back(y);
      }
    frontier.swap(next);
  }
  return {V.begin(), V.end()};
}

MipResult solve_mip(const MipOptions& o_in, const ModuleParams& params, const ProgressCallback& progress) {
  if (std::string why = o_in.validate(); !why.empty()) throw InputError(why);
  MipOptions o = o_in;
  o.constraints.hover = HoverMode::kUniform;
  const auto t0 = Clock::now();
  auto elapsed_s = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  MipResult out;
  const int n = o.modules;
  if (n < o.constraints.dof) {
    out.status = SolveStatus::kInfeasible;
    out.message = std::to_string(o.constraints.dof) + "DOF needs at least " + std::to_string(o.constraints.dof) +
                  " modules (rank M_tt <= n), got " + std::to_string(n);
    return out;
  }
  // Sites.
  std::vector<LatticePoint> sites = o.sites ? *o.sites : graph_sites(o.graph_radius >= 0 ? o.graph_radius : n / 2);
  // Layers: restrict to layers within ±(L − 1) of the root (the layer-count rows are below).
  if (o.constraints.max_layers > 0) {
    std::vector<LatticePoint> kept;
    for (const auto& s : sites)
      if (std::abs(geometry::layer_of(s)) < o.constraints.max_layers) kept.push_back(s);
    sites.swap(kept);
  }
  // A warm start outside G_k (for no choice of root) extends the site set by its positions
  // around its most central module, with their 120° rotations (the set stays invariant).
  std::string site_note;
  if (o.start && !o.sites && !o.fixed_positions && !start_fits(*o.start, sites)) {
    const auto& st = *o.start;
    std::size_t centre = 0;
    double best_radius = kInf;
    for (std::size_t i = 0; i < st.size(); ++i) {
      double radius = 0.0;
      for (const auto& x : st)
        radius = std::max(radius, (geometry::lattice_to_body(x.lattice) - geometry::lattice_to_body(st[i].lattice)).norm());
      if (radius < best_radius) {
        best_radius = radius;
        centre = i;
      }
    }
    std::set<LatticePoint> V(sites.begin(), sites.end());
    const std::size_t before = V.size();
    for (const auto& x : st) {
      LatticePoint p{x.lattice[0] - st[centre].lattice[0], x.lattice[1] - st[centre].lattice[1],
                     x.lattice[2] - st[centre].lattice[2]};
      for (int t = 0; t < 3; ++t) {
        if (o.constraints.max_layers <= 0 || std::abs(geometry::layer_of(p)) < o.constraints.max_layers) V.insert(p);
        p = geometry::rotate_120_about_z(p);
      }
    }
    sites.assign(V.begin(), V.end());
    site_note = "sites G_k extended by " + std::to_string(V.size() - before) + " points of the start; ";
  }
  std::sort(sites.begin(), sites.end());
  if (static_cast<int>(sites.size()) > o.max_sites)
    throw InputError("--method mip: " + std::to_string(sites.size()) + " sites exceed max_sites = " +
                     std::to_string(o.max_sites) + " (lower the graph radius)");
  const int root = static_cast<int>(std::find(sites.begin(), sites.end(), LatticePoint{0, 0, 0}) - sites.begin());
  // Options (rotor, spin). 4DOF: H = projector on f_z and torques forces vertical rotors.
  std::vector<int> rotors = o.constraints.allowed_rotors.empty() ? upward_rotors() : o.constraints.allowed_rotors;
  if (o.constraints.dof == 4) {
    rotors.erase(std::remove_if(rotors.begin(), rotors.end(), [](int r) { return r != geometry::up_direction(); }),
                 rotors.end());
  }
  if (rotors.empty()) {
    out.status = SolveStatus::kInfeasible;
    out.message = "no allowed rotor direction is compatible with the fixed H of " + std::to_string(o.constraints.dof) + "DOF";
    return out;
  }
  std::vector<Option> opts;
  for (int r : rotors) {
    opts.push_back({r, Spin::kCW});
    opts.push_back({r, Spin::kCCW});
  }
  Layout L;
  L.N = static_cast<int>(sites.size());
  L.K = static_cast<int>(opts.size());
  L.n = n;
  L.perspective = o.perspective;
  L.force_axes = o.constraints.dof == 6 ? std::vector<int>{0, 1, 2} : std::vector<int>{2};
  L.fcols = static_cast<int>(L.force_axes.size());
  for (int a = 0; a < L.N; ++a)
    for (int b = 0; b < L.N; ++b)
      if (a != b && geometry::are_neighbours(sites[static_cast<std::size_t>(a)], sites[static_cast<std::size_t>(b)]))
        L.arcs.push_back({a, b});
  int c = 0;
  L.b0 = c; c += L.N * L.K;
  L.chi0 = c; c += L.N;
  L.w0 = c; c += L.N * L.K;
  L.ws0 = c; c += L.N;
  L.d0 = c; c += 3 * L.N;
  L.q0 = c; c += 3 * L.N * L.K;
  L.p0 = c; c += L.fcols * L.N * L.K;
  L.flow0 = c; c += static_cast<int>(L.arcs.size());
  L.ubar = c++;
  L.r = c++;
  L.total = c;

  const double umin = params.u_min, umax = params.u_max;
  const double Md = (umax - umin) / 2.0;
  const double Mf = o.force_big_m / params.thrust_coefficient_n;
  const double kth = params.thrust_coefficient_n, kto = params.torque_coefficient_nm;
  const double W = n * params.mass_kg * kGravity;
  const auto& H = geometry::rotor_directions();
  std::vector<Vector3> xs(static_cast<std::size_t>(L.N));
  for (int s = 0; s < L.N; ++s) xs[static_cast<std::size_t>(s)] = geometry::lattice_to_body(sites[static_cast<std::size_t>(s)]) * params.inradius_m;
  // Column a_{s,k} of M_tt(0) (uncentred positions x_s).
  auto column = [&](int s, int k) {
    Eigen::Matrix<double, 6, 1> a;
    const Vector3& eta = H[static_cast<std::size_t>(opts[static_cast<std::size_t>(k)].rotor)].eta;
    a.head<3>() = kth * eta;
    a.tail<3>() = kto * spin_sign(opts[static_cast<std::size_t>(k)].spin) * eta + kth * xs[static_cast<std::size_t>(s)].cross(eta);
    return a;
  };

  std::vector<double> collb(static_cast<std::size_t>(L.total), 0.0), colub(static_cast<std::size_t>(L.total), kInf),
      obj(static_cast<std::size_t>(L.total), 0.0);
  auto bounds = [&](int j, double lo, double hi) {
    collb[static_cast<std::size_t>(j)] = lo;
    colub[static_cast<std::size_t>(j)] = hi;
  };
  for (int s = 0; s < L.N; ++s) {
    for (int k = 0; k < L.K; ++k) {
      bounds(L.b(s, k), 0, 1);
      bounds(L.w(s, k), 0, umax);
      for (int cc = 0; cc < 3; ++cc) bounds(L.q(s, k, cc), -Md, Md);
      for (int cc = 0; cc < L.fcols; ++cc) bounds(L.p(s, k, cc), -Mf, Mf);
    }
    bounds(L.chi(s), s == root ? 1 : 0, 1);
    bounds(L.ws(s), 0, umax);
    for (int cc = 0; cc < 3; ++cc) bounds(L.d(s, cc), -Md, Md);
  }
  if (o.fixed_positions)
    for (int s = 0; s < L.N; ++s) bounds(L.chi(s), 1, 1);
  for (std::size_t a = 0; a < L.arcs.size(); ++a) bounds(L.flow(static_cast<int>(a)), 0, n - 1);
  bounds(L.ubar, umin, umax);
  bounds(L.r, 0, kInf);
  obj[static_cast<std::size_t>(L.r)] = -1.0;  // maximise r

  CoinPackedMatrix A(false, 0, 0);
  std::vector<double> rlb, rub;
  auto row = [&](const std::vector<std::pair<int, double>>& terms, double lo, double hi) {
    CoinPackedVector v;
    std::map<int, double> acc;
    for (const auto& [j, a] : terms) acc[j] += a;
    for (const auto& [j, a] : acc)
      if (a != 0.0) v.insert(j, a);
    A.appendRow(v);
    rlb.push_back(lo);
    rub.push_back(hi);
  };
  // Eqs. (32)-(33): one option per placed site; Σ χ = n.
  for (int s = 0; s < L.N; ++s) {
    std::vector<std::pair<int, double>> t{{L.chi(s), -1.0}};
    for (int k = 0; k < L.K; ++k) t.push_back({L.b(s, k), 1.0});
    row(t, 0, 0);
  }
  {
    std::vector<std::pair<int, double>> t;
    for (int s = 0; s < L.N; ++s) t.push_back({L.chi(s), 1.0});
    row(t, n, n);
  }
  // Eqs. (35)-(37): flow to the root sink (γ_root = 1).
  {  // also with fixed positions (the rows are then trivially satisfiable)
    for (int s = 0; s < L.N; ++s) {
      std::vector<std::pair<int, double>> net{{L.chi(s), -1.0}}, outflow{{L.chi(s), -(n - 1.0)}};
      for (std::size_t a = 0; a < L.arcs.size(); ++a) {
        if (L.arcs[a][0] == s) {
          net.push_back({L.flow(static_cast<int>(a)), 1.0});
          outflow.push_back({L.flow(static_cast<int>(a)), 1.0});
        }
        if (L.arcs[a][1] == s) net.push_back({L.flow(static_cast<int>(a)), -1.0});
      }
      row(net, -kInf, s == root ? -static_cast<double>(n) : 0.0);
      row(outflow, -kInf, 0.0);
    }
  }
  // Eq. (38): wake exclusion.
  if (o.constraints.wake) {
    for (int x = 0; x < L.N; ++x)
      for (int y = 0; y < L.N; ++y) {
        if (x == y) continue;
        std::vector<std::pair<int, double>> t{{L.chi(x), 1.0}};
        for (int k = 0; k < L.K; ++k)
          if (in_wake(xs[static_cast<std::size_t>(x)], xs[static_cast<std::size_t>(y)],
                      H[static_cast<std::size_t>(opts[static_cast<std::size_t>(k)].rotor)].eta,
                      o.constraints.wake_disc_radius_m))
            t.push_back({L.b(y, k), 1.0});
        if (t.size() > 1) row(t, -kInf, 1.0);
      }
  }
  // Layer count: ℓ_j ≥ χ_x for x in layer j, Σ ℓ ≤ L (ℓ as extra binaries).
  std::vector<int> layer_cols;
  std::map<int, int> layer_col;  // layer -> column of its binary ℓ_j
  if (o.constraints.max_layers > 0) {
    for (int s = 0; s < L.N; ++s) {
      const int l = geometry::layer_of(sites[static_cast<std::size_t>(s)]);
      if (!layer_col.count(l)) {
        layer_col[l] = L.total + static_cast<int>(layer_cols.size());
        layer_cols.push_back(l);
      }
    }
    const int extra = static_cast<int>(layer_cols.size());
    for (int e = 0; e < extra; ++e) {
      collb.push_back(0);
      colub.push_back(1);
      obj.push_back(0);
    }
    A.setDimensions(static_cast<int>(rlb.size()), L.total + extra);
    for (int s = 0; s < L.N; ++s)
      row({{L.chi(s), 1.0}, {layer_col[geometry::layer_of(sites[static_cast<std::size_t>(s)])], -1.0}}, -kInf, 0.0);
    std::vector<std::pair<int, double>> t;
    for (const auto& [l, col] : layer_col) t.push_back({col, 1.0});
    row(t, -kInf, o.constraints.max_layers);
  }
  const int ncols = static_cast<int>(collb.size());  // the integer columns end here
  A.setDimensions(static_cast<int>(rlb.size()), ncols);
  // Structural constraint, eqs. (40)–(44) (docs/optimize.md, "Structural constraint"): K w = c
  // with K = Σ χ_x k_x (eq. 42) over the extended joint list J_V (eq. 41), products χ_x (k_x w)
  // linearised by big-M, ‖w‖ ≤ λ by tangent cuts (ConeCuts::structural_cut). Scaled: ŵ = w/λ,
  // loads / c_ref (see Structural).
  if (o.max_hover_deflection > 0.0) {
    auto st = std::make_shared<Structural>();
    st->lambda = o.max_hover_deflection;
    st->ext = extended_joint_list(sites, params);
    st->nj = static_cast<int>(st->ext.joints_m.size());
    st->load_ref = params.mass_kg * kGravity / geometry::kNumVertices;
    st->k_th = kth;
    st->k_to = kto;
    st->weight = params.mass_kg * kGravity;
    st->tol = o.deflection_violation;
    st->fractional_tol = o.fractional_deflection_violation;
    for (const auto& op : opts) {
      st->eta.push_back(H[static_cast<std::size_t>(op.rotor)].eta);
      st->eps.push_back(spin_sign(op.spin));
    }
    st->wv0 = ncols;
    int next_col = ncols + kJointDofs * st->nj;
    for (int sidx = 0; sidx < L.N; ++sidx) {
      const bool always = collb[static_cast<std::size_t>(L.chi(sidx))] >= 1.0;
      st->y0.push_back(always ? -1 : next_col);
      if (!always) next_col += kModuleDofs;
    }
    st->fixed_placement = std::all_of(st->y0.begin(), st->y0.end(), [](int c0) { return c0 < 0; });
    const MatrixX kh = st->ext.module_stiffness * (st->lambda / st->load_ref);
    // M̂_l = Σ_j |k̂_D[l, j]| = λ Σ_j |k_D[l, j]|/c_ref (valid since |ŵ_j| ≤ ‖ŵ‖ ≤ 1).
    const VectorX Mhat = kh.cwiseAbs().rowwise().sum();
    for (int j = 0; j < kJointDofs * st->nj; ++j) {
      collb.push_back(-1.0);
      colub.push_back(1.0);
      obj.push_back(0.0);
    }
    const bool copies = o.deflection_copies;
    std::vector<std::vector<int>> joint_sites(static_cast<std::size_t>(st->nj));
    for (int sidx = 0; sidx < L.N; ++sidx)
      for (int j : st->ext.site_joints[static_cast<std::size_t>(sidx)]) joint_sites[static_cast<std::size_t>(j)].push_back(sidx);
    // With copies, a joint of a single site x needs none: ŵ_j vanishes unless χ_x = 1 (the rows
    // |ŵ_j| ≤ Σ_{s ∋ j} χ_s below), so χ_x ŵ_j = ŵ_j. Only the joints shared by neighbouring sites
    // (the connection joints) get copies.
    auto own_joint = [&](int sidx, int l) {
      const int j = st->ext.site_joints[static_cast<std::size_t>(sidx)][static_cast<std::size_t>(l / kJointDofs)];
      return copies && joint_sites[static_cast<std::size_t>(j)].size() == 1;
    };
    for (int sidx = 0; sidx < L.N; ++sidx)
      for (int l = 0; l < kModuleDofs && st->y0[static_cast<std::size_t>(sidx)] >= 0; ++l) {
        const double bound = own_joint(sidx, l) ? 0.0 : copies ? 1.0 : Mhat(l);  // unused copies fixed at 0
        collb.push_back(-bound);
        colub.push_back(bound);
        obj.push_back(0.0);
      }
    A.setDimensions(static_cast<int>(rlb.size()), static_cast<int>(collb.size()));
    // Deviation (default, `deflection_copies`): the product is linearised one step earlier,
    // χ_x k_x w = k_x (χ_x w), with per-site copies ŵ_x of ŵ on x's joints:
    // |ŵ_{x,l} − ŵ_{J(l)}| ≤ 1 − χ_x, |ŵ_{x,l}| ≤ χ_x (M = λ, i.e. 1 scaled, instead of
    // λ Σ|k|: the stiffness stays out of the big-M rows; measured much faster in Clp).
    for (int sidx = 0; sidx < L.N && copies; ++sidx) {
      if (st->y0[static_cast<std::size_t>(sidx)] < 0) continue;
      const auto& J = st->ext.site_joints[static_cast<std::size_t>(sidx)];
      for (int l = 0; l < kModuleDofs; ++l) {
        if (own_joint(sidx, l)) continue;
        const int jw = st->wv(J[static_cast<std::size_t>(l / kJointDofs)], l % kJointDofs);
        row({{st->y(sidx, l), 1.0}, {jw, -1.0}, {L.chi(sidx), 1.0}}, -kInf, 1.0);
        row({{st->y(sidx, l), 1.0}, {jw, -1.0}, {L.chi(sidx), -1.0}}, -1.0, kInf);
        row({{st->y(sidx, l), 1.0}, {L.chi(sidx), -1.0}}, -kInf, 0.0);
        row({{st->y(sidx, l), 1.0}, {L.chi(sidx), 1.0}}, 0.0, kInf);
      }
    }
    // The brief's form: |ŷ_{x,l} − (k̂_x ŵ)_l| ≤ M̂_l (1 − χ_x),  |ŷ_{x,l}| ≤ M̂_l χ_x.
    for (int sidx = 0; sidx < L.N && !copies; ++sidx) {
      if (st->y0[static_cast<std::size_t>(sidx)] < 0) continue;
      const auto& J = st->ext.site_joints[static_cast<std::size_t>(sidx)];
      for (int l = 0; l < kModuleDofs; ++l) {
        std::vector<std::pair<int, double>> t{{st->y(sidx, l), 1.0}};
        for (int b = 0; b < kModuleDofs; ++b)
          if (kh(l, b) != 0.0) t.push_back({st->wv(J[static_cast<std::size_t>(b / kJointDofs)], b % kJointDofs), -kh(l, b)});
        auto up = t, lo = t;
        up.push_back({L.chi(sidx), Mhat(l)});
        lo.push_back({L.chi(sidx), -Mhat(l)});
        row(up, -kInf, Mhat(l));
        row(lo, -Mhat(l), kInf);
        row({{st->y(sidx, l), 1.0}, {L.chi(sidx), -Mhat(l)}}, -kInf, 0.0);
        row({{st->y(sidx, l), 1.0}, {L.chi(sidx), Mhat(l)}}, 0.0, kInf);
      }
    }
    // Σ_{x ∋ d} ŷ_{x,d} = c_d/c_ref, c_d linear in w_{s,k} and χ_s (the hover load).
    const double cs = 1.0 / st->load_ref;
    const double share = 1.0 / geometry::kNumVertices;
    std::vector<std::vector<std::pair<int, double>>> bal(static_cast<std::size_t>(kJointDofs * st->nj));
    for (int sidx = 0; sidx < L.N; ++sidx) {
      const auto& J = st->ext.site_joints[static_cast<std::size_t>(sidx)];
      for (int g = 0; g < geometry::kNumVertices; ++g) {
        const int j = J[static_cast<std::size_t>(g)];
        for (int cc = 0; cc < kJointDofs; ++cc) {
          auto& t = bal[static_cast<std::size_t>(kJointDofs * j + cc)];
          const int l = kJointDofs * g + cc;
          if (st->y0[static_cast<std::size_t>(sidx)] >= 0 && !copies) {
            t.push_back({st->y(sidx, l), 1.0});
          } else if (st->y0[static_cast<std::size_t>(sidx)] >= 0) {
            for (int b = 0; b < kModuleDofs; ++b)
              if (kh(l, b) != 0.0)
                t.push_back({own_joint(sidx, b) ? st->wv(J[static_cast<std::size_t>(b / kJointDofs)], b % kJointDofs)
                                                : st->y(sidx, b),
                             kh(l, b)});
          } else {
            for (int b = 0; b < kModuleDofs; ++b)
              if (kh(l, b) != 0.0) t.push_back({st->wv(J[static_cast<std::size_t>(b / kJointDofs)], b % kJointDofs), kh(l, b)});
          }
          for (int k = 0; k < L.K; ++k) {
            const Vector3& eta = st->eta[static_cast<std::size_t>(k)];
            const double a = cc < 3 ? kth * eta(cc) : kto * st->eps[static_cast<std::size_t>(k)] * eta(cc - 3);
            t.push_back({L.w(sidx, k), -cs * share * a});
          }
          if (cc == 2) t.push_back({L.chi(sidx), cs * share * st->weight});
        }
      }
    }
    // The 6 balance rows of one joint of the root (always occupied) are left out: at integral points
    // they are implied by the others and the hover rows (net force and moment of c zero), by the
    // argument of compliance_solver.hpp (a residual vanishing outside one joint and orthogonal to
    // the rigid modes vanishes); kept, they make the equality system exactly rank deficient,
    // which Clp's simplex handles badly (repeated refactorisations, measured).
    const int pinned = st->ext.site_joints[static_cast<std::size_t>(root)][0];
    for (std::size_t d = 0; d < bal.size(); ++d)
      if (static_cast<int>(d) / kJointDofs != pinned) row(bal[d], 0.0, 0.0);
    // ŵ ∈ range(K) (the min-norm solution, eq. 23's K⁺): ŵ vanishes on the joints of empty sites,
    // |ŵ_{j,c}| ≤ Σ_{s ∋ j} χ_s, and is orthogonal to the rigid modes (eq. 21) of the occupied
    // joints, Σ_j s_j = 0 and Σ_j (p_j × s_j + r_j) = 0 (the empty joints add nothing). At an
    // integral point ŵ is then unique, ŵ = K⁺c/λ, so the LP's ŵ is the exact one and tangent
    // cuts at fractional points do not chase null-space components.
    for (int j = 0; j < st->nj; ++j) {
      bool always = false;
      for (int sidx : joint_sites[static_cast<std::size_t>(j)]) always = always || st->y0[static_cast<std::size_t>(sidx)] < 0;
      if (always) continue;
      for (int cc = 0; cc < kJointDofs; ++cc) {
        std::vector<std::pair<int, double>> up{{st->wv(j, cc), 1.0}}, lo{{st->wv(j, cc), 1.0}};
        for (int sidx : joint_sites[static_cast<std::size_t>(j)]) {
          up.push_back({L.chi(sidx), -1.0});
          lo.push_back({L.chi(sidx), 1.0});
        }
        row(up, -kInf, 0.0);
        row(lo, 0.0, kInf);
      }
    }
    for (int k = 0; k < 3; ++k) {
      std::vector<std::pair<int, double>> tr, rot;
      for (int j = 0; j < st->nj; ++j) {
        const Vector3& p = st->ext.joints_m[static_cast<std::size_t>(j)];
        tr.push_back({st->wv(j, k), 1.0});
        // e_k · (p × s) = (e_k × p) · s... written per component: (p × s)_k = p_{k+1} s_{k+2} − p_{k+2} s_{k+1}.
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        rot.push_back({st->wv(j, k2), p(k1)});
        rot.push_back({st->wv(j, k1), -p(k2)});
        rot.push_back({st->wv(j, 3 + k), 1.0});
      }
      row(tr, 0.0, 0.0);
      row(rot, 0.0, 0.0);
    }
    L.st = st;
  }
  // Hover with a uniform input ū: w_{s,k} = ū b_{s,k} by big-M, aggregated per site.
  for (int s = 0; s < L.N; ++s) {
    std::vector<std::pair<int, double>> agg{{L.ws(s), -1.0}};
    for (int k = 0; k < L.K; ++k) {
      agg.push_back({L.w(s, k), 1.0});
      row({{L.w(s, k), 1.0}, {L.b(s, k), -umax}}, -kInf, 0.0);
    }
    row(agg, 0, 0);
    row({{L.ws(s), 1.0}, {L.ubar, -1.0}}, -kInf, 0.0);
    row({{L.ws(s), 1.0}, {L.ubar, -1.0}, {L.chi(s), -umax}}, -umax, kInf);
    row({{L.ws(s), 1.0}, {L.chi(s), -umax}}, -kInf, 0.0);
  }
  for (int i = 0; i < 6; ++i) {
    std::vector<std::pair<int, double>> t;
    for (int s = 0; s < L.N; ++s)
      for (int k = 0; k < L.K; ++k) t.push_back({L.w(s, k), column(s, k)(i)});
    // Torque about the centre: + z × (0, 0, W) with z = −(1/n) Σ x_s χ_s: (W z_y, −W z_x, 0).
    if (i == 3)
      for (int s = 0; s < L.N; ++s) t.push_back({L.chi(s), -W / n * xs[static_cast<std::size_t>(s)].y()});
    if (i == 4)
      for (int s = 0; s < L.N; ++s) t.push_back({L.chi(s), W / n * xs[static_cast<std::size_t>(s)].x()});
    const double rhs = i == 2 ? W : 0.0;
    row(t, rhs, rhs);
  }
  // Scaled torque columns D = r C_τ (Fact V.2): Σ_k q_{s,k} = d_s, |q_{s,k}| ≤ M_d b_{s,k},
  // M_tt(0) D = r E_τ.
  for (int s = 0; s < L.N; ++s)
    for (int cc = 0; cc < 3; ++cc) {
      std::vector<std::pair<int, double>> t{{L.d(s, cc), -1.0}};
      for (int k = 0; k < L.K; ++k) {
        t.push_back({L.q(s, k, cc), 1.0});
        row({{L.q(s, k, cc), 1.0}, {L.b(s, k), -Md}}, -kInf, 0.0);
        row({{L.q(s, k, cc), 1.0}, {L.b(s, k), Md}}, 0.0, kInf);
      }
      row(t, 0, 0);
    }
  for (int cc = 0; cc < 3; ++cc)
    for (int i = 0; i < 6; ++i) {
      if (o.constraints.dof == 4 && (i == 0 || i == 1)) continue;  // rows outside range(H) vanish
      std::vector<std::pair<int, double>> t;
      for (int s = 0; s < L.N; ++s)
        for (int k = 0; k < L.K; ++k) t.push_back({L.q(s, k, cc), column(s, k)(i)});
      if (i == 3 + cc) t.push_back({L.r, -1.0});
      row(t, 0, 0);
    }
  // Force columns C_f: M_th C_f = E_f, M_to(0) C_f = −[z]× E_f = −(1/n) Σ (e_c × x_s) χ_s · (−1).
  for (int f = 0; f < L.fcols; ++f) {
    const int axis = L.force_axes[static_cast<std::size_t>(f)];
    Vector3 e = Vector3::Zero();
    e(axis) = 1.0;
    for (int s = 0; s < L.N; ++s)
      for (int k = 0; k < L.K; ++k) {
        row({{L.p(s, k, f), 1.0}, {L.b(s, k), -Mf}}, -kInf, 0.0);
        row({{L.p(s, k, f), 1.0}, {L.b(s, k), Mf}}, 0.0, kInf);
      }
    for (int i = 0; i < 6; ++i) {
      if (o.constraints.dof == 4 && (i == 0 || i == 1)) continue;
      std::vector<std::pair<int, double>> t;
      for (int s = 0; s < L.N; ++s)
        for (int k = 0; k < L.K; ++k) t.push_back({L.p(s, k, f), column(s, k)(i)});
      if (i >= 3)
        for (int s = 0; s < L.N; ++s) t.push_back({L.chi(s), e.cross(xs[static_cast<std::size_t>(s)])(i - 3) / n});
      const double rhs = i == axis ? 1.0 : 0.0;
      row(t, rhs, rhs);
    }
  }
  // Initial outer approximation of the cones: g·d_s ≤ ū − u_min and g·d_s ≤ u_max − ū; for the
  // option cones g·q_{s,k} ≤ w_{s,k} − u_min b_{s,k}, g·q_{s,k} ≤ u_max b_{s,k} − w_{s,k}.
  const std::vector<Vector3> dirs = initial_directions(o.initial_cone_directions);
  const std::vector<Vector3> odirs = initial_directions(o.initial_option_directions);
  for (int s = 0; s < L.N; ++s) {
    for (const auto& g : dirs) {
      if (L.perspective) break;  // implied by the option cones at integral points (triangle inequality)
      row({{L.d(s, 0), g.x()}, {L.d(s, 1), g.y()}, {L.d(s, 2), g.z()}, {L.ubar, -1.0}}, -kInf, -umin);
      row({{L.d(s, 0), g.x()}, {L.d(s, 1), g.y()}, {L.d(s, 2), g.z()}, {L.ubar, 1.0}}, -kInf, umax);
    }
    if (!L.perspective) continue;
    for (int k = 0; k < L.K; ++k) {
      // w_{s,k} = ū b_{s,k} with u_min ≤ ū: w ≥ u_min b (implied by the option cones, kept for the LP).
      row({{L.w(s, k), 1.0}, {L.b(s, k), -umin}}, 0.0, kInf);
      for (const auto& g : odirs) {
        row({{L.q(s, k, 0), g.x()}, {L.q(s, k, 1), g.y()}, {L.q(s, k, 2), g.z()}, {L.w(s, k), -1.0}, {L.b(s, k), umin}},
            -kInf, 0.0);
        row({{L.q(s, k, 0), g.x()}, {L.q(s, k, 1), g.y()}, {L.q(s, k, 2), g.z()}, {L.w(s, k), 1.0}, {L.b(s, k), -umax}},
            -kInf, 0.0);
      }
    }
  }
  // Symmetry breaking for the 120° rotation about z, when the model is invariant under it.
  bool symmetry_rows = false;
  if (o.symmetry_breaking) {
    std::set<LatticePoint> V(sites.begin(), sites.end());
    bool inv = true;
    for (const auto& s : sites) inv = inv && V.count(geometry::rotate_120_about_z(s));
    std::set<int> rs(rotors.begin(), rotors.end());
    for (int r : rotors) inv = inv && rs.count(geometry::rotate_rotor_120_about_z(r));
    if (inv) {
      std::vector<std::pair<int, double>> t1, t2;
      for (int s = 0; s < L.N; ++s) {
        const auto& q = sites[static_cast<std::size_t>(s)];
        t1.push_back({L.chi(s), static_cast<double>(q[0] - q[1])});
        t2.push_back({L.chi(s), static_cast<double>(q[0] - q[2])});
      }
      row(t1, 0, kInf);
      row(t2, 0, kInf);
      symmetry_rows = true;
    }
  }

  OsiClpSolverInterface solver;
  solver.loadProblem(A, collb.data(), colub.data(), obj.data(), rlb.data(), rub.data());
  for (int s = 0; s < L.N; ++s)
    for (int k = 0; k < L.K; ++k) solver.setInteger(L.b(s, k));
  for (int j = L.total; j < ncols; ++j) solver.setInteger(j);
  solver.messageHandler()->setLogLevel(0);
  if (L.st) solver.getModelPtr()->scaling(kStructuralScaling);

  // Warm start: place the given configuration in the model (a module at the root, rotated so the
  // symmetry rows hold), fix its binaries, and solve the LP for the continuous variables with
  // tangent cuts until the point lies in the cones; the cuts (globally valid) stay in the model.
  std::vector<double> start_x;
  bool start_basis = false;
  if (o.start) {
    StartPlacement placement;
    out.start_message = place_start(*o.start, sites, opts, symmetry_rows, placement);
    if (!out.start_message.empty()) out.start_message = site_note + out.start_message;
    if (out.start_message.empty()) {
      OsiClpSolverInterface lp(solver);
      lp.messageHandler()->setLogLevel(0);
      lp.getModelPtr()->setMaximumWallSeconds(CoinWallclockTime() + std::max(0.0, o.time_limit - elapsed_s()));
      for (int s = 0; s < L.N; ++s) {
        const int k_on = placement.option[static_cast<std::size_t>(s)];
        lp.setColBounds(L.chi(s), k_on >= 0 ? 1.0 : 0.0, k_on >= 0 ? 1.0 : 0.0);
        for (int k = 0; k < L.K; ++k) lp.setColBounds(L.b(s, k), k == k_on ? 1.0 : 0.0, k == k_on ? 1.0 : 0.0);
      }
      for (const auto& [layer, col] : layer_col) {
        bool used = false;
        for (int s = 0; s < L.N; ++s)
          used = used || (placement.option[static_cast<std::size_t>(s)] >= 0 &&
                          geometry::layer_of(sites[static_cast<std::size_t>(s)]) == layer);
        lp.setColBounds(col, used ? 1.0 : 0.0, used ? 1.0 : 0.0);
      }
      lp.initialSolve();
      // Structural constraint at the start's binaries: decided exactly by ‖ŵ*‖ (exact_w).
      double start_deflection_excess = 0.0;
      if (L.st) {  // from the placement itself (the LP may be infeasible for it: box |ŵ| ≤ 1)
        std::vector<std::optional<ModuleSpec>> at_sites(static_cast<std::size_t>(L.N));
        for (int s = 0; s < L.N; ++s)
          if (const int k_on = placement.option[static_cast<std::size_t>(s)]; k_on >= 0)
            at_sites[static_cast<std::size_t>(s)] = ModuleSpec{sites[static_cast<std::size_t>(s)], opts[static_cast<std::size_t>(k_on)].rotor,
                                                              opts[static_cast<std::size_t>(k_on)].spin};
        const double d = placement_deflection(L.st->ext, at_sites, params);
        start_deflection_excess = std::isfinite(d) ? d / L.st->lambda - 1.0 : kInf;
      }
      ConeCuts at(L, umin, umax, o.cone_violation);
      std::vector<OsiRowCut> kept;
      for (int round = 0; round < kStartCutRounds && lp.isProvenOptimal() && start_deflection_excess <= o.deflection_violation; ++round) {
        if (cone_violation(L, lp.getColSolution(), umin, umax) <= o.cone_violation) break;
        OsiCuts cs;
        at.generate_at(lp.getColSolution(), cs);
        if (cs.sizeRowCuts() == 0) break;
        std::vector<const OsiRowCut*> rows;
        for (int i = 0; i < cs.sizeRowCuts(); ++i) {
          kept.push_back(cs.rowCut(i));
          rows.push_back(cs.rowCutPtr(i));
        }
        lp.applyRowCuts(static_cast<int>(rows.size()), rows.data());
        lp.resolve();
      }
      if (start_deflection_excess > o.deflection_violation) {
        std::ostringstream os;
        os << "start: its hover deflection " << (1.0 + start_deflection_excess) * L.st->lambda
           << " m exceeds max_hover_deflection " << L.st->lambda << " m";
        out.start_message = os.str();
      } else if (!lp.isProvenOptimal()) {
        out.start_message = "start: the model has no point with the start's binaries (" +
                            std::string(lp.isProvenPrimalInfeasible() ? "infeasible" : "LP failed") +
                            "; e.g. a wake row, or force-allocation entries beyond force_big_m)";
      } else if (cone_violation(L, lp.getColSolution(), umin, umax) > o.cone_violation) {
        out.start_message = "start: the cone cuts did not converge at the start";
      } else {
        start_x.assign(lp.getColSolution(), lp.getColSolution() + lp.getNumCols());
        std::vector<const OsiRowCut*> rows;
        for (const auto& c : kept) rows.push_back(&c);
        solver.applyRowCuts(static_cast<int>(rows.size()), rows.data());
        // The start's basis is primal feasible for the relaxation (same rows; its binaries sit
        // at bounds), so the root LP starts from it with the primal simplex.
        std::unique_ptr<CoinWarmStart> basis(lp.getWarmStart());
        solver.setWarmStart(basis.get());
        start_basis = true;
        out.start_used = true;
        out.start_model_value = start_x[static_cast<std::size_t>(L.r)];
        out.start_message = site_note + "start placed with module " + std::to_string(placement.root_module) + " at the root" +
                            (placement.rotation ? ", rotated " + std::to_string(120 * placement.rotation) + " deg" : "") +
                            ": model value " + std::to_string(out.start_model_value);
      }
    }
  }
  out.sites = L.N;
  out.rows = solver.getNumRows();
  out.columns = solver.getNumCols();

  // One branch and bound (outer approximation, Section V.F): the cone tangents come from the cut
  // generator at every node; solver type 4 ("cuts are needed for an integral solution") with
  // mustCallAgain makes Cbc re-solve an integral node with the new cuts (a dummy branch) instead
  // of accepting it, and the event handler rejects any candidate incumbent that still violates a
  // cone (heuristics), after adding its tangent cuts to the global cut pool.
  // The root LP, solved here (Cbc then starts from its optimal basis); with a wall-clock limit.
  // Its value is a valid bound even when Cbc stops inside the root cut loop (where Cbc's own
  // "best possible" is only the incumbent).
  bool root_solved = false;
  double root_bound = kInf, root_seconds = 0.0;
  {
    const auto lp0 = Clock::now();
    solver.getModelPtr()->setMaximumWallSeconds(CoinWallclockTime() + std::max(0.0, o.time_limit - elapsed_s()));
    if (start_basis) {
      solver.setHintParam(OsiDoDualInResolve, false, OsiHintDo);
      solver.resolve();
      solver.setHintParam(OsiDoDualInResolve, true, OsiHintTry);
    } else {
      solver.initialSolve();
    }
    root_seconds = std::chrono::duration<double>(Clock::now() - lp0).count();
    if (solver.isProvenOptimal()) {
      root_solved = true;
      root_bound = -solver.getObjValue();
    }
  }
  // Cbc's budget: the time left minus one root-LP time, which Cbc spends after it stops (its
  // final LP); measured 13 s over a 45 s budget at n = 12 without this reserve.
  const double stop_at = std::max(elapsed_s(), o.time_limit - root_seconds);
  CbcModel model(solver);
  // Cbc checks its time limit between nodes only; a single LP of a large model can run for
  // minutes, so Clp gets the same wall-clock deadline (CoinWallclockTime is absolute).
  if (auto* clp = dynamic_cast<OsiClpSolverInterface*>(model.solver())) {
    clp->getModelPtr()->setMaximumWallSeconds(CoinWallclockTime() + std::max(0.0, stop_at - elapsed_s()));
    if (L.st) clp->getModelPtr()->scaling(kStructuralScaling);
  }
  model.setLogLevel(0);
  model.messageHandler()->setLogLevel(0);
  model.solver()->messageHandler()->setLogLevel(0);
  OsiBabSolver characteristics;
  characteristics.setSolverType(4);
  model.solver()->setAuxiliaryInfo(&characteristics);
  model.passInSolverCharacteristics(&characteristics);
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(stop_at));
  ConeCuts cuts(L, umin, umax, o.cone_violation, o.fractional_cone_violation, deadline);
  cuts.wall_deadline_ = CoinWallclockTime() + std::max(0.0, stop_at - elapsed_s());
  model.addCutGenerator(&cuts, 1, "cone tangents", true, true, true);
  model.cutGenerator(0)->setMustCallAgain(true);
  model.cutGenerator(0)->setWhetherCallAtEnd(true);
  model.cutGenerator(0)->setSwitchOffIfLessThan(0);
  // Bit 4: keep the node's LP solution as the incumbent (re-solving with the integers fixed
  // would drop the node's local cuts and return a point outside the cones).
  model.setSpecialOptions(model.specialOptions() | kKeepNodeSolution);
  model.setNumberStrong(0);
  model.setNumberBeforeTrust(0);
  model.setMaximumCutPassesAtRoot(kRootCutPasses);
  model.setMaximumCutPasses(kNodeCutPasses);
  model.setMaximumSeconds(std::max(0.0, stop_at - elapsed_s()));
  model.setAllowableFractionGap(kCbcRelativeGap);
  model.setAllowableGap(kCbcAbsoluteGap);
  // Deviation: Cbc runs its tree search on one thread whatever `threads` says. Cbc 2.10's threaded
  // mode aborts with the lazy cone cuts of this model (assertion in CbcRowCuts::eraseRowCut,
  // called from CbcModel::moveToModel when the threads' cut pools are merged; reproduced with
  // `dodeca optimize --modules 4 --dof 4 --method mip --threads 2`). `threads` still drives the
  // warm-start search in the CLI.
  Handler handler(L, sites, opts, o, params, progress, t0, &out);
  handler.root_bound_ = root_bound;
  handler.stop_at_ = stop_at;
  model.passInEventHandler(&handler);
  if (!start_x.empty()) {
    model.setBestSolution(start_x.data(), static_cast<int>(start_x.size()), -start_x[static_cast<std::size_t>(L.r)]);
    const auto m = decode(L, sites, opts, start_x.data());
    const Score s = score(m, params, o.objective, o.constraints, o.score);
    if (s.feasible) {
      out.found = true;
      out.best = m;
      out.score = s;
      out.model_value = start_x[static_cast<std::size_t>(L.r)];
    }
  }
  // Cbc runs its root processing even with no time left; skip it then (the start and the root
  // LP bound are reported).
  // Each LP of the root cut loop costs about as much as the root LP; Cbc cannot stop inside one.
  const bool ran = !o.cancel.requested() &&
                   stop_at - elapsed_s() > std::max(kMinBranchAndBoundSeconds, kRootLpRepeats * root_seconds);
  if (ran) model.branchAndBound();
  const auto* handler_used = dynamic_cast<const Handler*>(model.getEventHandler());
  if (handler_used) out.rejected = handler_used->rejected_;
  out.nodes = model.getNodeCount();
  const auto* gen = dynamic_cast<const ConeCuts*>(model.cutGenerator(0)->generator());
  out.cuts_added = (gen ? gen->added() : cuts.added()) + (handler_used ? handler_used->global_cuts_ : 0);
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  const bool timed_out = (handler_used && handler_used->timed_out_) || elapsed >= stop_at;
  const bool proven_run = ran && model.isProvenOptimal() && !timed_out;
  const bool infeasible_run = ran && model.isProvenInfeasible() && !timed_out;
  const bool limit_run = !proven_run && !infeasible_run;
  // A valid bound: Cbc's once it has processed the root (nodes > 0 or finished), and the root LP.
  double bound = kInf;
  bool has_bound = false;
  if (ran && (proven_run || model.getNodeCount() > 0)) {
    const double b = -model.getBestPossibleObjValue();
    if (std::isfinite(b) && std::abs(b) < kInf) {
      bound = b;
      has_bound = true;
    }
  }
  if (root_solved) {
    bound = has_bound ? std::min(bound, root_bound) : root_bound;
    has_bound = true;
  }
  std::vector<double> best_x;
  if (model.bestSolution()) best_x.assign(model.bestSolution(), model.bestSolution() + model.getNumCols());
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const double* best = best_x.empty() ? nullptr : best_x.data();
  if (best) {
    const auto m = decode(L, sites, opts, best);
    const Score s = score(m, params, o.objective, o.constraints, o.score);
    // Cbc's final incumbent is reported (its model value is the one the bound refers to) unless
    // an earlier incumbent scored better outside the model.
    if (s.feasible && (!out.found || s.merit >= out.score.merit - kOptimalAgreement * std::abs(out.score.merit))) {
      out.found = true;
      out.best = m;
      out.score = s;
      out.model_value = best[L.r];
    }
    out.cone_violation = cone_violation(L, best, umin, umax);
  }
  const bool proven = proven_run;
  // Structural constraint outside the model: ‖K⁺c‖ of the reported configuration by the
  // structure library (its own frame) against the model's (J_V, k_D); compared as norms.
  bool deflection_ok = true;
  std::string deflection_note;
  if (L.st && out.found) {
    std::map<LatticePoint, int> site_index;
    for (int s2 = 0; s2 < L.N; ++s2) site_index[sites[static_cast<std::size_t>(s2)]] = s2;
    std::vector<std::optional<ModuleSpec>> placement(static_cast<std::size_t>(L.N));
    for (const auto& x : out.best) placement[static_cast<std::size_t>(site_index.at(x.lattice))] = x;
    out.has_hover_deflection = true;
    out.model_hover_deflection = placement_deflection(L.st->ext, placement, params);
    out.hover_deflection = uniform_hover_deflection(out.best, params);
    const double lam = L.st->lambda;
    if (!std::isfinite(out.hover_deflection) || !std::isfinite(out.model_hover_deflection)) {
      deflection_ok = false;
      deflection_note = "; the hover deflection could not be computed (mechanism)";
    } else if (out.hover_deflection > lam * (1.0 + o.deflection_violation + kDeflectionAgreement)) {
      deflection_ok = false;
      deflection_note = "; its hover deflection recomputed by the structure library exceeds max_hover_deflection";
    } else if (std::abs(out.hover_deflection - out.model_hover_deflection) > kDeflectionAgreement * out.hover_deflection) {
      deflection_ok = false;
      deflection_note = "; the model's hover deflection and the structure library's disagree";
    }
  }
  if (infeasible_run || (proven && !best)) {
    out.status = SolveStatus::kInfeasible;
    out.message = "the model is infeasible: no configuration satisfies the constraints";
    out.bound = 0.0;
    return out;
  }
  const bool interrupted = o.cancel.requested();
  if (!out.found) {
    if (interrupted) {
      out.status = SolveStatus::kInterrupted;
      out.message = "interrupted before any configuration was found";
      out.has_bound = has_bound;
      out.bound = has_bound ? bound : 0.0;
      return out;
    }
    out.status = limit_run ? SolveStatus::kLimit : SolveStatus::kFailure;
    out.message = limit_run ? "time limit reached before any configuration was found"
                                                : "Cbc stopped without a configuration";
    out.has_bound = has_bound;
    out.bound = has_bound ? bound : 0.0;
    return out;
  }
  out.has_bound = has_bound || proven;
  out.bound = proven ? std::max(has_bound ? bound : 0.0, out.model_value) : (has_bound ? bound : 0.0);
  if (out.has_bound) {
    out.bound = std::max(out.bound, out.score.value);
    out.gap = out.score.value > 0.0 ? (out.bound - out.score.value) / out.score.value : 0.0;
  }
  if (proven && deflection_ok && out.gap <= o.score.minimax_tolerance + kOptimalAgreement) {
    out.status = SolveStatus::kOptimal;
    out.message = "optimal (Cbc proved the outer approximation's optimum; the exact value agrees)";
  } else if (proven) {
    out.status = SolveStatus::kFeasible;
    out.message = "Cbc finished; the exact value of its incumbent is below the model bound by the gap";
  } else if (interrupted) {
    out.status = SolveStatus::kInterrupted;
    out.message = "interrupted: best configuration found so far, gap to the bound reported";
  } else {
    out.status = SolveStatus::kLimit;
    out.message = "time limit reached: best configuration found, gap to the bound reported";
  }
  out.message += deflection_note;
  return out;
}

std::optional<std::vector<ModuleSpec>> symmetric_start(const MipOptions& o, const ModuleParams& params,
                                                       double seconds, unsigned long long seed, std::string* note) {
  auto say = [&](const std::string& m) {
    if (note) *note = m;
  };
  const int n = o.modules;
  if (n % kOrbitSize != 0) {
    say("no symmetric start: n = " + std::to_string(n) + " is not a multiple of 6");
    return std::nullopt;
  }
  // The point group C3v of the lattice about z: the 6 permutations of the cubic coordinates
  // (cyclic ones: rotations about z = [111]; transpositions: mirror planes containing z).
  const std::array<std::array<int, 3>, kOrbitSize> perms{
      {{0, 1, 2}, {2, 0, 1}, {1, 2, 0}, {1, 0, 2}, {0, 2, 1}, {2, 1, 0}}};
  const std::array<bool, kOrbitSize> mirror{false, false, false, true, true, true};
  const auto& H = geometry::rotor_directions();
  const std::vector<int>& allowed = o.constraints.allowed_rotors.empty() ? upward_rotors() : o.constraints.allowed_rotors;
  // Body-frame matrix of each permutation, from its action on three independent lattice points.
  std::array<Matrix3, kOrbitSize> G;
  const std::array<LatticePoint, 3> basis{{{1, 1, 0}, {1, 0, 1}, {0, 1, 1}}};
  Matrix3 A;
  for (int i = 0; i < 3; ++i) A.col(i) = geometry::lattice_to_body(basis[static_cast<std::size_t>(i)]);
  for (std::size_t g = 0; g < perms.size(); ++g) {
    Matrix3 B;
    for (int i = 0; i < 3; ++i) {
      const auto& q = basis[static_cast<std::size_t>(i)];
      B.col(i) = geometry::lattice_to_body({q[static_cast<std::size_t>(perms[g][0])], q[static_cast<std::size_t>(perms[g][1])],
                                            q[static_cast<std::size_t>(perms[g][2])]});
    }
    G[g] = B * A.inverse();
  }
  // Rotors whose 6 images are allowed directions of H (exactly, up to kOrbitAngleDeg).
  std::vector<std::array<int, kOrbitSize>> rotor_orbits;
  for (int r : allowed) {
    std::array<int, kOrbitSize> img{};
    bool ok = true;
    for (std::size_t g = 0; g < G.size() && ok; ++g) {
      double angle = 0.0;
      img[g] = geometry::nearest_direction(G[g] * H[static_cast<std::size_t>(r)].eta, &angle);
      ok = angle <= kOrbitAngleDeg && std::find(allowed.begin(), allowed.end(), img[g]) != allowed.end();
    }
    if (ok) rotor_orbits.push_back(img);
  }
  // Site orbits of size 6 (distinct coordinates; a module on a mirror plane would have to equal
  // its mirror image, whose spin is flipped) near the axis.
  std::vector<LatticePoint> reps;
  for (int i = -kOrbitBox; i <= kOrbitBox; ++i)
    for (int j = i + 1; j <= kOrbitBox; ++j)
      for (int k = j + 1; k <= kOrbitBox; ++k) {
        const LatticePoint q{i, j, k};
        if (!geometry::is_lattice_point(q)) continue;
        if (o.constraints.max_layers > 0 && std::abs(geometry::layer_of(q)) >= o.constraints.max_layers) continue;
        reps.push_back(q);
      }
  if (rotor_orbits.empty() || static_cast<int>(reps.size()) < n / kOrbitSize) {
    say("no symmetric start: no rotor or site orbit of the point group C3v fits the constraints");
    return std::nullopt;
  }
  // Only configurations inside the model's site set (for some root) are kept, so that the start
  // does not enlarge the model.
  std::vector<LatticePoint> fit_sites = o.sites ? *o.sites : graph_sites(o.graph_radius >= 0 ? o.graph_radius : n / 2);
  // Random sampling (seeded) of orbit choices, each scored exactly; the best valid one is kept.
  Constraints k = o.constraints;
  k.hover = HoverMode::kUniform;
  std::mt19937_64 rng(seed);
  const auto t0 = Clock::now();
  std::optional<std::vector<ModuleSpec>> best;
  double best_merit = -kInf;
  long long tried = 0, valid = 0;
  while (std::chrono::duration<double>(Clock::now() - t0).count() < seconds && !o.cancel.requested()) {
    ++tried;
    std::vector<ModuleSpec> m;
    std::set<LatticePoint> used;
    bool ok = true;
    for (int orbit = 0; orbit < n / kOrbitSize && ok; ++orbit) {
      const LatticePoint q = reps[rng() % reps.size()];
      const auto& ro = rotor_orbits[rng() % rotor_orbits.size()];
      const Spin spin = rng() % 2 == 0 ? Spin::kCW : Spin::kCCW;
      for (std::size_t g = 0; g < perms.size() && ok; ++g) {
        const LatticePoint p{q[static_cast<std::size_t>(perms[g][0])], q[static_cast<std::size_t>(perms[g][1])],
                             q[static_cast<std::size_t>(perms[g][2])]};
        ok = used.insert(p).second;
        const Spin sg = mirror[g] ? (spin == Spin::kCW ? Spin::kCCW : Spin::kCW) : spin;
        m.push_back({p, ro[g], sg});
      }
    }
    if (!ok || (o.start_must_fit && !start_fits(m, fit_sites))) continue;
    const Score sc = score(m, params, o.objective, k, o.score);
    if (!sc.feasible) continue;
    ++valid;
    if (sc.merit > best_merit) {
      best_merit = sc.merit;
      best = m;
    }
  }
  if (!best) {
    say("no symmetric start: none of " + std::to_string(tried) +
        " sampled C3v configurations is valid and inside the site set");
    return std::nullopt;
  }
  std::ostringstream msg;
  msg << "symmetric start: best of " << valid << " valid C3v configurations (" << tried << " sampled), value "
      << (is_maximised(o.objective) ? best_merit : -best_merit);
  say(msg.str());
  return best;
}

}  // namespace dodeca::optimize
