#include "dodeca/optimize/certify.hpp"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <set>
#include <thread>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/enumerate.hpp"
#include "all_animals_bound.hpp"
#include "allocation_bound.hpp"
#include "dodeca/tolerances.hpp"
#include "small_lp.hpp"

namespace dodeca::optimize {

namespace {

using Clock = std::chrono::steady_clock;
using Vector6 = Eigen::Matrix<double, 6, 1>;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// The first pass keeps every animal's points and bound, and up to this many modules its root
/// directions too (≈ 0.6 KB more: 0.11 GB for the 198 000 orbits of 7 modules, but 1.3 GB for the
/// 2.3 million of 8, which rebuild them when explored).
constexpr int kKeepRootDirectionsUpTo = 7;
/// Modules accepted: above kCertifyEnumeratedModules the bound needs no animal.
constexpr int kMaxModules = 1000;
/// Relative slack on the gap test of a finished run (rounding of the bound and value).
constexpr double kGapSlack = 1e-9;
constexpr int kMaxThreads = 256;
/// Nodes between two looks at the clock and the cancel flag.
constexpr long long kCheckEvery = 256;
constexpr double kProgressInterval = 1.0;  // seconds between progress reports
/// A complete 6 × 6 candidate is screened by its closed-form value only when M_tt is this well
/// conditioned (reciprocal condition number of its LU); otherwise `score` decides (by SVD).
constexpr double kQuickLeafRcond = 1e-8;
/// A candidate replaces the incumbent only when it is better by more than this (relative): scores
/// are certified to 1e-10, and a rotated copy of the incumbent differs from it by rounding only.
constexpr double kImprovement = 1e-9;
/// The screened value must fall this far (relative) below the incumbent to be dropped unscored.
constexpr double kQuickLeafMargin = 1e-6;
/// Pivots of one dense mixture-LP solve before Clp takes over.
constexpr int kMixedLpIterations = 5000;

/// One rotor-and-spin choice of a module at its fixed position: its column of M_tt.
struct Choice {
  int rotor = 0;
  Spin spin = Spin::kCW;
  Vector6 column;
};

/// An animal with the choices left to each module after the wake exclusion.
struct Animal {
  std::vector<LatticePoint> points;
  std::vector<std::vector<Choice>> choices;  // per module (emptied after the first pass)
  std::vector<Vector6> root_dirs;            // the root's LP directions
  std::vector<detail::AllocationRow> root_rows;  // and its allocation row (none if not used)
  double root_bound = -kInf;
  bool infeasible = false;                   // some module has no choice, or too many layers
};

/// Coordinates of the objective's subspace S in the wrench (force 0..2, torque 3..5).
int subspace_offset(Objective o) { return o == Objective::kThrust ? 0 : 3; }

/// ‖S d‖: the norm of d's subspace part.
double subspace_norm(const Vector6& d, int off) { return d.segment<3>(off).norm(); }

/// k points spread evenly over the unit sphere (Fibonacci lattice).
std::vector<Vector3> sphere_points(int k) {
  std::vector<Vector3> pts;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < k; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / k, rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    pts.emplace_back(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
  }
  return pts;
}

/// A module's state in a node: every choice open (kOpen), its rotor fixed with the spin open
/// (group(g): choices 2g and 2g+1, the two spins of rotor g, as make_animal lists them), or one
/// choice c ≥ 0 fixed. Rotors are fixed before spins: the drag torque k_to is small next to the
/// thrust's moment, so a node with open spins bounds almost as tightly as a complete candidate.
constexpr int kOpen = -1;
constexpr int group(int g) { return -2 - g; }
constexpr bool is_group(int state) { return state <= -2; }
constexpr int group_of(int state) { return -2 - state; }

/// Whether choice c of a module is allowed by its state.
bool active(int state, int c) {
  if (state == kOpen) return true;
  if (is_group(state)) return c / 2 == group_of(state);
  return c == state;
}

/// The bound problem of one node: each module's state.
struct NodeView {
  const Animal* animal = nullptr;
  std::vector<int> fixed;  // per module: kOpen, group(g) or a choice index
};

/// One module's term of h_A(d): max over its input range of u⟨d, m⟩.
double term(const Vector6& d, const Vector6& m, double umin, double umax) {
  const double a = d.dot(m);
  return std::max(umin * a, umax * a);
}

/// The LP of the file comment for directions w of one node, solved in its dual form: max r subject
/// to Σ_{i,c,u} λ_icu u m_ic − r (w in S) = t^h, Σ_{c,u} λ_icu = 1 for every module i, λ ≥ 0 (u = u_min,
/// u_max; c over module i's active choices): the largest r with t^h + r w attainable when each open
/// module may split its input over its choices. Its 6 + n rows (against 2 Σ|choices| + 1 in the form
/// min_d Σ s_i − ⟨d, t^h⟩, s_i ≥ u⟨d, m_ic⟩, ⟨d_S, w⟩ = 1) keep the simplex bases small. The minimiser d
/// of the file comment is the dual of the wrench rows. Built once per node; each direction rewrites
/// the three coefficients of column r and re-solves from the previous direction's basis. Every d it
/// returns is only used through the terms evaluated from it, so the bound holds whatever Clp's accuracy.
class DirectionLp {
 public:
  DirectionLp(const NodeView& v, int off, const Wrench& t_h, const ModuleParams& params)
      : v_(v), off_(off), t_h_(t_h), params_(params) {
    load_dense();
  }

  /// The minimiser d for w, scaled to ‖S d‖ = 1, or nothing when the LP does not end optimal: an
  /// infeasible LP whose Farkas ray shows t^h unattainable (no hover, whatever the open choices) sets
  /// `unattainable`. The dense simplex (small_lp.hpp) solves it first; Clp, warm from its previous
  /// direction and else from a fresh model, only when that fails or its ray does not verify.
  std::optional<Vector6> solve(const Vector3& w, bool& unattainable) {
    for (int k = 0; k < 3; ++k) {
      A_(off_ + k, 0) = -w(k);
      A_(off_ + k, 1) = w(k);
    }
    const detail::SmallLpResult r = detail::solve_small_lp(A_, b_, c_, kSmallLpIterations);
    if (r.status == detail::SmallLpResult::Status::kOptimal) {
      if (auto d = normalised(r.y.head<6>(), w)) return d;
    } else if (r.status == detail::SmallLpResult::Status::kInfeasible && proves_unattainable(r.y.head<6>())) {
      unattainable = true;
      return std::nullopt;
    }
    if (!loaded_) {
      load(lp_);
      loaded_ = true;
    }
    set_w(lp_, w);
    lp_.dual();
    if (lp_.status() != 0) {
      ClpSimplex cold;
      load(cold);
      set_w(cold, w);
      cold.dual();
      return read(cold, w, unattainable);
    }
    return read(lp_, w, unattainable);
  }

 private:
  /// Pivots of one dense solve before Clp takes over (a solve takes a few dozen).
  static constexpr int kSmallLpIterations = 2000;

  /// The dense form of the LP: columns r⁺, r⁻ (r = r⁺ − r⁻ is free), then every λ_icu.
  void load_dense() {
    const int n = static_cast<int>(v_.animal->choices.size());
    int cols = 2;
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < static_cast<int>(v_.animal->choices[static_cast<std::size_t>(i)].size()); ++c)
        cols += active(v_.fixed[static_cast<std::size_t>(i)], c) ? 2 : 0;
    A_ = Eigen::MatrixXd::Zero(6 + n, cols);
    b_ = Eigen::VectorXd::Ones(6 + n);
    b_.head<6>() = t_h_;
    c_ = Eigen::VectorXd::Zero(cols);
    c_(0) = -1.0;  // max r
    c_(1) = 1.0;
    int j = 2;
    for (int i = 0; i < n; ++i) {
      const auto& ch = v_.animal->choices[static_cast<std::size_t>(i)];
      for (int c = 0; c < static_cast<int>(ch.size()); ++c) {
        if (!active(v_.fixed[static_cast<std::size_t>(i)], c)) continue;
        for (double u : {params_.u_min, params_.u_max}) {
          A_.col(j).head<6>() = u * ch[static_cast<std::size_t>(c)].column;
          A_(6 + i, j++) = 1.0;
        }
      }
    }
  }

  /// d = ± the wrench rows' duals (the sign is the solver's convention): the one with ⟨d_S, w⟩ > 0,
  /// scaled to ‖S d‖ = 1; nothing when its bound is not finite.
  [[nodiscard]] std::optional<Vector6> normalised(Vector6 d, const Vector3& w) const {
    if (d.segment<3>(off_).dot(w) < 0.0) d = -d;
    if (!std::isfinite(ratio(d))) return std::nullopt;
    return d / subspace_norm(d, off_);
  }

  /// Whether the ray y or −y shows h_A(d) < ⟨d, t^h⟩, evaluated here: then t^h is unattainable.
  [[nodiscard]] bool proves_unattainable(const Vector6& y) const {
    for (const Vector6& d : {Vector6(y), Vector6(-y)}) {
      if (!d.allFinite()) continue;
      double g = -d.dot(t_h_), scale = std::abs(d.dot(t_h_));
      for (std::size_t i = 0; i < v_.animal->choices.size(); ++i) {
        const double m = most(i, d);
        g += m;
        scale += std::abs(m);
      }
      if (g < -kBoundRounding * std::max(scale, 1.0)) return true;
    }
    return false;
  }

  void set_w(ClpSimplex& lp, const Vector3& w) const {
    for (int k = 0; k < 3; ++k) lp.modifyCoefficient(off_ + k, 0, -w(k), true);
  }

  void load(ClpSimplex& lp) const {
    const int n = static_cast<int>(v_.animal->choices.size());
    const int num_rows = 6 + n;
    CoinPackedMatrix cols(true, 0, 0);
    cols.setDimensions(num_rows, 0);
    std::vector<double> clo, chi, cost;
    {  // column r: coefficients rewritten per direction (kept even when zero)
      std::array<int, 3> ri{off_, off_ + 1, off_ + 2};
      std::array<double, 3> rv{-1.0, -1.0, -1.0};
      cols.appendCol(3, ri.data(), rv.data());
      clo.push_back(-COIN_DBL_MAX);
      chi.push_back(COIN_DBL_MAX);
      cost.push_back(-1.0);  // Clp minimises
    }
    std::array<int, 7> idx{};
    std::array<double, 7> val{};
    for (int i = 0; i < n; ++i) {
      const auto& ch = v_.animal->choices[static_cast<std::size_t>(i)];
      const int f = v_.fixed[static_cast<std::size_t>(i)];
      for (int c = 0; c < static_cast<int>(ch.size()); ++c) {
        if (!active(f, c)) continue;
        for (double u : {params_.u_min, params_.u_max}) {
          for (int k = 0; k < 6; ++k) {
            idx[static_cast<std::size_t>(k)] = k;
            val[static_cast<std::size_t>(k)] = u * ch[static_cast<std::size_t>(c)].column(k);
          }
          idx[6] = 6 + i;
          val[6] = 1.0;
          cols.appendCol(7, idx.data(), val.data());
          clo.push_back(0.0);
          chi.push_back(COIN_DBL_MAX);
          cost.push_back(0.0);
        }
      }
    }
    std::vector<double> rlo(static_cast<std::size_t>(num_rows), 1.0);
    for (int k = 0; k < 6; ++k) rlo[static_cast<std::size_t>(k)] = t_h_(k);
    const std::vector<double> rhi = rlo;
    lp.setLogLevel(0);
    lp.loadProblem(cols, clo.data(), chi.data(), cost.data(), rlo.data(), rhi.data());
    lp.setPrimalTolerance(tol::kLpFeasibility);
    lp.scaling(0);  // the matrix changes between solves: no scale factors to go stale
  }

  /// The bound G(d)/‖S d‖ of direction d (+∞ when ‖S d‖ = 0), as the table will evaluate it.
 public:
  [[nodiscard]] double ratio(const Vector6& d) const {
    const double s = subspace_norm(d, off_);
    if (!(s > 0.0) || !d.allFinite()) return kInf;
    double g = -d.dot(t_h_);
    for (std::size_t i = 0; i < v_.animal->choices.size(); ++i) g += most(i, d);
    return g / s;
  }


 private:
  /// Module i's largest term over its active choices.
  [[nodiscard]] double most(std::size_t i, const Vector6& d) const {
    const auto& ch = v_.animal->choices[i];
    double m = -kInf;
    for (std::size_t c = 0; c < ch.size(); ++c)
      if (active(v_.fixed[i], static_cast<int>(c))) m = std::max(m, term(d, ch[c].column, params_.u_min, params_.u_max));
    return m;
  }

  std::optional<Vector6> read(ClpSimplex& lp, const Vector3& w, bool& unattainable) const {
    if (lp.status() == 1) {
      // Infeasible: Clp's verdict is only taken once its Farkas ray, evaluated here, shows it.
      if (double* ray = lp.infeasibilityRay()) {
        const Vector6 y = Eigen::Map<const Vector6>(ray);
        delete[] ray;
        unattainable = proves_unattainable(y);
      }
      return std::nullopt;
    }
    if (lp.status() != 0) return std::nullopt;
    return normalised(Eigen::Map<const Vector6>(lp.dualRowSolution()), w);
  }

  const NodeView& v_;
  int off_;
  const Wrench& t_h_;
  const ModuleParams& params_;
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_, c_;
  ClpSimplex lp_;
  bool loaded_ = false;
};

/// The bound table of one animal: per row k — a direction d (‖S d‖ = 1), then an allocation row
/// (allocation_bound.hpp) — the constant (−⟨d, t^h⟩, or ⟨ν, t^h⟩ with its slack), every choice's
/// term and every module's largest term. Every row bounds every node by constant + Σ_i its terms.
struct Table {
  std::vector<Vector6> dirs;
  std::vector<detail::AllocationRow> rows;
  std::vector<double> constant;                        // [k]
  std::vector<std::vector<std::vector<double>>> term;  // [i][c][k]
  std::vector<std::vector<std::vector<double>>> pair;  // [i][g][k]: the larger of rotor g's two spins
  std::vector<std::vector<double>> most;               // [i][k]

  void build(const Animal& a, const detail::AllocationBoxes& box) {
    const std::size_t nd = dirs.size(), nk = nd + rows.size(), n = a.choices.size();
    constant.assign(nk, 0.0);
    for (std::size_t k = 0; k < nd; ++k) constant[k] = -dirs[k].dot(box.t_h);
    for (std::size_t k = nd; k < nk; ++k) constant[k] = detail::allocation_constant(rows[k - nd], box);
    term.assign(n, {});
    pair.assign(n, {});
    most.assign(n, std::vector<double>(nk, -kInf));
    for (std::size_t i = 0; i < n; ++i) {
      term[i].assign(a.choices[i].size(), std::vector<double>(nk));
      for (std::size_t c = 0; c < a.choices[i].size(); ++c)
        for (std::size_t k = 0; k < nk; ++k) {
          const Vector6& m = a.choices[i][c].column;
          const double t = k < nd ? optimize::term(dirs[k], m, box.u_min, box.u_max)
                                  : detail::allocation_term(rows[k - nd], m, box);
          term[i][c][k] = t;
          most[i][k] = std::max(most[i][k], t);
        }
      pair[i].assign(a.choices[i].size() / 2, std::vector<double>(nk));
      for (std::size_t g = 0; g < pair[i].size(); ++g)
        for (std::size_t k = 0; k < nk; ++k) pair[i][g][k] = std::max(term[i][2 * g][k], term[i][2 * g + 1][k]);
    }
  }
  /// The terms of module i in `state`.
  [[nodiscard]] const std::vector<double>& terms(std::size_t i, int state) const {
    if (state == kOpen) return most[i];
    if (is_group(state)) return pair[i][static_cast<std::size_t>(group_of(state))];
    return term[i][static_cast<std::size_t>(state)];
  }
  /// Sums of the node whose modules are in the states `fixed`.
  [[nodiscard]] std::vector<double> sums(const std::vector<int>& fixed) const {
    std::vector<double> s = constant;
    for (std::size_t i = 0; i < fixed.size(); ++i) {
      const auto& t = terms(i, fixed[i]);
      for (std::size_t k = 0; k < s.size(); ++k) s[k] += t[k];
    }
    return s;
  }
};

/// The bound from a node's sums, inflated against rounding; +∞ without directions.
double bound_of(const std::vector<double>& s) {
  if (s.empty()) return kInf;
  const double b = *std::min_element(s.begin(), s.end());
  return b + kBoundRounding * std::max(std::abs(b), 1.0);
}

using MixVars = std::vector<std::pair<std::size_t, std::size_t>>;  // (module, choice) of the open choices

/// The mixture LP of `mixed_bound` in equality form for the dense simplex: columns r⁺, r⁻, the
/// choice weights y_v and one slack per direction row; λ_k = |dual of row k|. Nothing if it fails.
std::optional<std::vector<double>> mixed_weights_dense(const Table& t, const MixVars& var, std::size_t n) {
  const std::size_t nd = t.constant.size(), nv = var.size();
  const auto m = static_cast<Eigen::Index>(nd + n), N = static_cast<Eigen::Index>(2 + nv + nd);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, N);
  Eigen::VectorXd b(m), c = Eigen::VectorXd::Zero(N);
  c(0) = -1.0;  // max r
  c(1) = 1.0;
  for (std::size_t k = 0; k < nd; ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    A(r, 0) = 1.0;
    A(r, 1) = -1.0;
    for (std::size_t v = 0; v < nv; ++v) A(r, static_cast<Eigen::Index>(2 + v)) = -t.term[var[v].first][var[v].second][k];
    A(r, static_cast<Eigen::Index>(2 + nv + k)) = 1.0;
    b(r) = t.constant[k];
  }
  for (std::size_t v = 0; v < nv; ++v) A(static_cast<Eigen::Index>(nd + var[v].first), static_cast<Eigen::Index>(2 + v)) = 1.0;
  b.tail(static_cast<Eigen::Index>(n)).setOnes();
  const detail::SmallLpResult res = detail::solve_small_lp(A, b, c, kMixedLpIterations);
  if (res.status != detail::SmallLpResult::Status::kOptimal) return std::nullopt;
  std::vector<double> lambda(nd);
  for (std::size_t k = 0; k < nd; ++k) lambda[k] = std::abs(res.y(static_cast<Eigen::Index>(k)));
  return lambda;
}

/// The same LP by Clp (bounds 0 ≤ y ≤ 1, r free, inequality rows). Nothing if Clp fails.
std::optional<std::vector<double>> mixed_weights_clp(const Table& t, const MixVars& var, std::size_t n) {
  const std::size_t nd = t.constant.size();
  const int cols = 1 + static_cast<int>(var.size());
  CoinPackedMatrix rows(false, 0, 0);
  rows.setDimensions(0, cols);
  // Reserved: without it every appended row re-allocates and copies the whole matrix.
  rows.reserve(static_cast<int>(nd + n), static_cast<CoinBigIndex>(nd * static_cast<std::size_t>(cols) + var.size()));
  std::vector<double> rlo, rhi;
  std::vector<int> idx;
  std::vector<double> val;
  for (std::size_t k = 0; k < nd; ++k) {
    idx.assign(1, 0);
    val.assign(1, 1.0);
    for (std::size_t v = 0; v < var.size(); ++v) {
      idx.push_back(1 + static_cast<int>(v));
      val.push_back(-t.term[var[v].first][var[v].second][k]);
    }
    rows.appendRow(static_cast<int>(idx.size()), idx.data(), val.data());
    rlo.push_back(-COIN_DBL_MAX);
    rhi.push_back(t.constant[k]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    idx.clear();
    val.clear();
    for (std::size_t v = 0; v < var.size(); ++v)
      if (var[v].first == i) {
        idx.push_back(1 + static_cast<int>(v));
        val.push_back(1.0);
      }
    rows.appendRow(static_cast<int>(idx.size()), idx.data(), val.data());
    rlo.push_back(1.0);
    rhi.push_back(1.0);
  }
  std::vector<double> clo(static_cast<std::size_t>(cols), 0.0), chi(static_cast<std::size_t>(cols), 1.0),
      cost(static_cast<std::size_t>(cols), 0.0);
  clo[0] = -COIN_DBL_MAX;
  chi[0] = COIN_DBL_MAX;
  cost[0] = -1.0;  // Clp minimises
  ClpSimplex lp;
  lp.setLogLevel(0);
  lp.loadProblem(rows, clo.data(), chi.data(), cost.data(), rlo.data(), rhi.data());
  lp.setPrimalTolerance(tol::kLpFeasibility);
  lp.dual();
  if (lp.status() != 0) return std::nullopt;
  // λ from the direction rows' duals (their sign is Clp's convention; only |·| matters).
  std::vector<double> lambda(nd);
  for (std::size_t k = 0; k < nd; ++k) lambda[k] = std::abs(lp.dualRowSolution()[k]);
  return lambda;
}

/// The bound of a node with the modules' choices mixed, one mixture for all directions. For
/// weights λ ≥ 0 with Σ λ_k = 1 over the table's directions, every completion y (one choice per
/// module) has min_k sum_k(y) ≤ Σ_k λ_k sum_k(y) ≤ Σ_k λ_k constant_k + Σ_i max_c Σ_k λ_k term_ikc,
/// a sum of one maximum per module again, and no larger than the plain bound min_k max_y sum_k(y)
/// for the best λ. The best λ are the duals of the LP "max r subject to r ≤ constant_k +
/// Σ_i Σ_c y_ic term_ikc for every k, Σ_c y_ic = 1, y ≥ 0" (Clp); the bound is then evaluated
/// from those λ directly, so that it holds whatever Clp's accuracy. +∞ if Clp fails.
double mixed_bound(const Animal& a, const Table& t, const std::vector<int>& fixed) {
  const std::size_t n = a.choices.size(), nd = t.constant.size();
  if (nd == 0) return kInf;
  MixVars var;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < a.choices[i].size(); ++c)
      if (active(fixed[i], static_cast<int>(c))) var.emplace_back(i, c);
  std::optional<std::vector<double>> weights = mixed_weights_dense(t, var, n);
  if (!weights) weights = mixed_weights_clp(t, var, n);
  if (!weights) return kInf;
  const std::vector<double>& lambda = *weights;
  double total = 0.0;
  for (double l : lambda) total += l;
  if (!(total > 0.0) || !std::isfinite(total)) return kInf;
  double b = 0.0;
  for (std::size_t k = 0; k < nd; ++k) b += lambda[k] / total * t.constant[k];
  for (std::size_t i = 0; i < n; ++i) {
    double best = -kInf;
    for (std::size_t c = 0; c < a.choices[i].size(); ++c) {
      if (!active(fixed[i], static_cast<int>(c))) continue;
      double m = 0.0;
      for (std::size_t k = 0; k < nd; ++k) m += lambda[k] / total * t.term[i][c][k];
      best = std::max(best, m);
    }
    b += best;
  }
  return b + kBoundRounding * std::max(std::abs(b), 1.0);
}

/// Adds the LP directions of a node to `table` (not rebuilt). Returns false if the node is proven
/// unattainable (no hover even with every open module's input split over its choices), or, with
/// `cut` given, as soon as one direction alone bounds the node at or below `cut` (its bound, inflated
/// like `bound_of`, in `cut_bound`): the remaining directions' LPs are then not needed.
bool add_lp_directions(const NodeView& v, const std::vector<Vector3>& ws, int off, const Wrench& t_h,
                       const ModuleParams& params, Table& table, long long& solves, double cut = -kInf,
                       double* cut_bound = nullptr) {
  DirectionLp lp(v, off, t_h, params);
  for (const auto& w : ws) {
    bool unattainable = false;
    ++solves;
    if (auto d = lp.solve(w, unattainable)) {
      table.dirs.push_back(*d);
      const double r = lp.ratio(*d);
      const double b = r + kBoundRounding * std::max(std::abs(r), 1.0);
      if (cut_bound && b <= cut) {
        *cut_bound = b;
        return false;
      }
    }
    if (unattainable) return false;
  }
  return true;
}

/// The columns of each module's choices that the states `fixed` leave active.
std::vector<std::vector<Vector6>> active_columns(const Animal& a, const std::vector<int>& fixed) {
  std::vector<std::vector<Vector6>> cols(a.choices.size());
  for (std::size_t i = 0; i < cols.size(); ++i)
    for (std::size_t c = 0; c < a.choices[i].size(); ++c)
      if (active(fixed[i], static_cast<int>(c))) cols[i].push_back(a.choices[i][c].column);
  return cols;
}

/// Adds to `table` (not rebuilt) the allocation row of a node from the fixed start of
/// `best_allocation_row` (the same row for the same node on every thread and rank). Returns its
/// bound, inflated like `bound_of`; +∞ when the optimiser gave none or a module has no choice.
double add_allocation_row(const NodeView& v, const detail::AllocationBoxes& box, Table& table, double cut) {
  const std::vector<std::vector<Vector6>> cols = active_columns(*v.animal, v.fixed);
  for (const auto& c : cols)
    if (c.empty()) return kInf;
  const auto r = detail::best_allocation_row(cols, box, nullptr, cut);
  if (!r) return kInf;
  table.rows.push_back(r->row);
  return r->bound + kBoundRounding * std::max(std::abs(r->bound), 1.0);
}

/// The points' positions about their centre of mass (metres): the torque arms of M_tt.
std::vector<Vector3> centred_positions(const std::vector<LatticePoint>& pts, const ModuleParams& params) {
  Vector3 c = Vector3::Zero();
  for (const auto& p : pts) c += geometry::lattice_to_body(p);
  c /= static_cast<double>(pts.size());
  std::vector<Vector3> pos;
  for (const auto& p : pts) pos.push_back((geometry::lattice_to_body(p) - c) * params.inradius_m);
  return pos;
}

/// Rotor r with spin s at the centred position `pos` (m), with its column of M_tt.
Choice make_choice(int r, Spin s, const Vector3& pos, const ModuleParams& params) {
  return Choice{r, s, actuation_column(r, s, pos, params)};
}

/// The animal with each module's choices that keep every other module out of its wake.
Animal make_animal(std::vector<LatticePoint> pts, const std::vector<int>& allowed, const Constraints& k,
                   const ModuleParams& params) {
  Animal a;
  a.points = std::move(pts);
  const std::size_t n = a.points.size();
  if (k.max_layers > 0) {
    std::set<int> layers;
    for (const auto& p : a.points) layers.insert(geometry::layer_of(p));
    if (static_cast<int>(layers.size()) > k.max_layers) a.infeasible = true;
  }
  const auto& H = geometry::rotor_directions();
  const std::vector<Vector3> pos = centred_positions(a.points, params);
  std::vector<Vector3> raw(n);
  for (std::size_t i = 0; i < n; ++i) raw[i] = geometry::lattice_to_body(a.points[i]) * params.inradius_m;
  a.choices.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int r : allowed) {
      const Vector3& eta = H[static_cast<std::size_t>(r)].eta;
      bool blows_on_neighbour = false;
      for (std::size_t j = 0; j < n && k.wake && !blows_on_neighbour; ++j)
        blows_on_neighbour = j != i && in_wake(raw[j], raw[i], eta, k.wake_disc_radius_m);
      if (blows_on_neighbour) continue;
      for (Spin s : {Spin::kCW, Spin::kCCW}) a.choices[i].push_back(make_choice(r, s, pos[i], params));
    }
    if (a.choices[i].empty()) a.infeasible = true;
  }
  return a;
}

/// Counters and bounds of one worker thread, summed after the run.
struct WorkerState {
  long long nodes = 0, leaves = 0, quick_leaves = 0, lp_solves = 0, animals_pruned = 0, animals_explored = 0;
  long long row_solves = 0;     // allocation rows optimised
  long long row_pruned = 0;     // spin nodes and leaves cut off by their allocation row
  double pruned_bound = -kInf;  // largest bound of a node cut off
  double leaf_upper = -kInf;    // largest certified upper value of a scored feasible candidate
  // Per-depth scratch of `descend` (child sums and their order), reused across nodes.
  std::vector<std::vector<std::vector<double>>> child;
  std::vector<std::vector<std::pair<double, std::size_t>>> kids;
  std::vector<std::vector<int>> states;
};

class BranchAndBound {
 public:
  BranchAndBound(const CertifyOptions& o, const ModuleParams& p, const ProgressCallback& cb)
      : o_(o), params_(p), progress_(cb), off_(subspace_offset(o.objective)), ws_(sphere_points(o.directions)),
        screen_ws_(sphere_points(std::min(o.screen_directions, o.directions))) {
    if (o.peers && o.peers->size() > 1) {
      peers_ = o.peers.get();
      rank_ = static_cast<std::size_t>(peers_->rank());
      size_ = static_cast<std::size_t>(peers_->size());
      latest_.resize(size_);
    }
    t_h_ = Wrench::Zero();
    t_h_(kFz) = o.modules * p.mass_kg * kGravity;
    box_.subspace_offset = off_;
    box_.t_h = t_h_;
    box_.u_min = p.u_min;
    box_.u_max = p.u_max;
    // The rows bound Program III.3 through M_tt C = I: only when the rank must be 6.
    use_rows_ = o.allocation_rows && o.constraints.dof == 6;
    start_ = Clock::now();
    last_report_ = start_;
  }

  CertifyResult run() {
    allowed_ = o_.constraints.allowed_rotors.empty() ? upward_rotors() : o_.constraints.allowed_rotors;
    res_.rotation_reduced = rotation_reduction_exact(o_.constraints, allowed_);
    const int threads = std::max(1, o_.threads);
    std::vector<WorkerState> w(static_cast<std::size_t>(threads));
    if (o_.start) offer(*o_.start, true, w[0]);
    if (o_.modules > kCertifyEnumeratedModules) return beyond_enumeration(w);
    auto pts = lattice_animals(o_.modules, res_.rotation_reduced);
    animals_.resize(pts.size());
    // Pass 1: every animal's choices and root bound (few directions), to order them; over ranks,
    // this rank's share of the enumeration order (the same list on every rank), then every bound.
    std::vector<std::size_t> share;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      if (k % size_ == rank_)
        share.push_back(k);
      else
        animals_[k].points = std::move(pts[k]);
    }
    first_pass_total_ = share.size();
    parallel(threads, [&](std::size_t t) {
      for (std::size_t j = t; j < share.size() && !stop_now(); j += static_cast<std::size_t>(threads)) {
        screen(std::move(pts[share[j]]), animals_[share[j]], w[t]);
        ++first_pass_done_;
      }
    });
    res_.animals = static_cast<long long>(animals_.size());
    if (peers_) share_screening(share);
    res_.first_pass_seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    screened_ = !stopped_.load();
    // Stable: ties keep the enumeration order, so that every rank sorts to the same list.
    std::stable_sort(animals_.begin(), animals_.end(),
                     [](const Animal& x, const Animal& y) { return x.root_bound > y.root_bound; });
    done_ = std::vector<std::atomic<bool>>(animals_.size());
    // Pass 2's share: every size_-th animal of the sorted list, so that each rank has its part of
    // the best root bounds (which take most of the work).
    for (std::size_t k = rank_; k < animals_.size(); k += size_) mine_.push_back(k);
    for (std::size_t r = 0; r < latest_.size(); ++r) first_open_.push_back(r < animals_.size() ? animals_[r].root_bound : -kInf);
    if (o_.resume && screened_) resume(*o_.resume, w[0]);
    exploring_ = screened_;
    if (!o_.checkpoint.empty() && screened_) save_now();  // at once: a path that cannot be written fails now
    // Pass 2: best root bound first, so the incumbent rises early and the last animals are cut off
    // by their first-pass bound alone.
    parallel(threads, [&](std::size_t t) {
      while (!stopped_.load()) {
        const std::size_t j = next_.fetch_add(1);
        if (j >= mine_.size()) break;
        const std::size_t k = mine_[j];
        if (done_[k].load()) continue;  // finished by the run the checkpoint came from
        const Animal& a = animals_[k];
        if (a.infeasible) {
          ++w[t].animals_pruned;
        } else if (a.root_bound <= threshold()) {  // cut off by the first pass's bound
          ++w[t].animals_pruned;
          w[t].pruned_bound = std::max(w[t].pruned_bound, a.root_bound);
        } else {
          ++w[t].animals_explored;
          explore(a, w[t]);
        }
        if (!stopped_.load()) {
          // The bound of what this worker cut off, before the animal counts as done: a checkpoint
          // that lists the animal then also holds its bound.
          raise(done_bound_, std::max(w[t].pruned_bound, w[t].leaf_upper));
          done_[k].store(true);
          ++finished_;
        }
      }
    });
    return finish(w);
  }

 private:
  /// max into an atomic.
  static void raise(std::atomic<double>& a, double v) {
    double cur = a.load();
    while (v > cur && !a.compare_exchange_weak(cur, v)) {
    }
  }

  /// After pass 1 over ranks: every animal's root bound and infeasible flag from the rank that
  /// bounded it (elementwise maxima, every other rank contributing −∞), and whether any rank
  /// stopped before bounding its share (then no rank explores: the bound is the all-animals one).
  void share_screening(const std::vector<std::size_t>& share) {
    const std::size_t n = animals_.size();
    std::vector<double> v(2 * n + 2, -kInf);
    for (std::size_t k : share) {
      v[k] = animals_[k].root_bound;
      v[n + k] = animals_[k].infeasible ? 1.0 : 0.0;
    }
    v[2 * n] = stopped_.load() ? 1.0 : 0.0;
    v[2 * n + 1] = interrupted_.load() ? 1.0 : 0.0;
    {
      const std::lock_guard<std::mutex> lock(peers_mutex_);
      peers_->max_all(v);
    }
    for (std::size_t k = 0; k < n; ++k)
      if (k % size_ != rank_) {
        animals_[k].root_bound = v[k];
        animals_[k].infeasible = v[n + k] > 0.0;
      }
    if (v[2 * n] > 0.0) stopped_ = true;
    if (v[2 * n + 1] > 0.0) interrupted_ = true;
  }

  /// Tells the other ranks this rank's incumbent value and progress (open: its open bound).
  void post_news(double open) {
    const std::lock_guard<std::mutex> lock(peers_mutex_);
    last_open_ = open;
    peers_->post({incumbent_.load(), open, static_cast<long long>(finished_.load()), nodes_.load()});
  }

  /// Takes the other ranks' news, when no other thread is at it: their incumbent values raise the
  /// pruning threshold (each was scored by the rank that sent it, which holds the candidate).
  void poll_news() {
    const std::unique_lock<std::mutex> lock(peers_mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;
    peers_->poll(latest_);
    for (std::size_t r = 0; r < latest_.size(); ++r)
      if (r != rank_) raise(incumbent_, latest_[r].incumbent);
  }

  /// The end over ranks: the bound is the maximum of the ranks' (each covers its own animals), the
  /// counters are summed, the best candidate comes from the rank with the best value (re-scored
  /// here: `score` is deterministic), and a stop on any rank is a stop of the run.
  void combine(double& bound, long long explored) {
    {
      const std::lock_guard<std::mutex> lock(peers_mutex_);
      peers_->end_news(latest_);
    }
    std::vector<double> flags{bound, stopped_.load() ? 1.0 : 0.0, interrupted_.load() ? 1.0 : 0.0};
    peers_->max_all(flags);
    bound = flags[0];
    if (flags[1] > 0.0) stopped_ = true;
    if (flags[2] > 0.0) interrupted_ = true;
    constexpr std::size_t kCounters = 8;
    std::vector<long long> sums(kCounters + 2 * size_, 0);
    sums[0] = res_.nodes, sums[1] = res_.leaves, sums[2] = res_.quick_leaves, sums[3] = res_.lp_solves;
    sums[4] = res_.animals_pruned, sums[5] = static_cast<long long>(finished_.load());
    sums[6] = res_.allocation_rows, sums[7] = res_.allocation_row_cuts;
    sums[kCounters + rank_] = res_.nodes;
    sums[kCounters + size_ + rank_] = explored;
    peers_->sum_all(sums);
    res_.nodes = sums[0], res_.leaves = sums[1], res_.quick_leaves = sums[2], res_.lp_solves = sums[3];
    res_.animals_pruned = sums[4];
    finished_all_ = sums[5];
    res_.allocation_rows = sums[6], res_.allocation_row_cuts = sums[7];
    res_.nodes_per_rank.assign(sums.begin() + kCounters, sums.begin() + static_cast<std::ptrdiff_t>(kCounters + size_));
    res_.animals_explored_per_rank.assign(sums.begin() + static_cast<std::ptrdiff_t>(kCounters + size_), sums.end());
    const auto [best, owner] = peers_->max_loc(res_.found ? res_.score.value : -kInf);
    if (best == -kInf) return;  // no rank found a candidate
    std::vector<ModuleSpec> m = res_.best;
    double time_to_best = res_.time_to_best;
    peers_->broadcast(m, time_to_best, owner);
    if (static_cast<std::size_t>(owner) == rank_) return;
    res_.best = m;
    res_.score = score(m, params_, o_.objective, o_.constraints, o_.score);
    res_.found = true;
    res_.time_to_best = time_to_best;
    incumbent_.store(res_.score.value);
  }

  /// Marks the checkpoint's finished animals done, takes its incumbent and its bound.
  void resume(const CertifyCheckpoint& c, WorkerState& w) {
    std::set<std::vector<LatticePoint>> finished(c.done.begin(), c.done.end());
    for (std::size_t k = 0; k < animals_.size(); ++k)
      if (finished.count(animals_[k].points)) {
        done_[k].store(true);
        ++finished_;
      }
    res_.animals_resumed = static_cast<long long>(finished_.load());
    if (res_.animals_resumed != static_cast<long long>(finished.size()))
      throw InputError("--resume: the checkpoint lists " + std::to_string(finished.size()) +
                       " finished animals, of which " + std::to_string(res_.animals_resumed) +
                       " are animals of this certification");
    if (!c.best.empty()) offer(c.best, false, w);
    w.pruned_bound = std::max(w.pruned_bound, c.done_bound);
    raise(done_bound_, c.done_bound);
    res_.seconds_before = c.seconds;
    nodes_before_ = c.nodes;
  }

  /// The state as a checkpoint: every animal marked done (its bound is in done_bound_ already).
  CertifyCheckpoint checkpoint_now() {
    CertifyCheckpoint c;
    c.fingerprint = certify_fingerprint(o_, params_);
    c.done_bound = done_bound_.load();
    for (std::size_t k = 0; k < animals_.size(); ++k)
      if (done_[k].load()) c.done.push_back(animals_[k].points);
    {
      const std::lock_guard<std::mutex> lock(best_mutex_);
      if (res_.found) c.best = res_.best;
    }
    c.seconds = res_.seconds_before + std::chrono::duration<double>(Clock::now() - start_).count();
    c.nodes = nodes_before_ + nodes_.load();
    return c;
  }

  /// Writes the checkpoint when it is due (every checkpoint_interval of the second pass).
  void checkpoint_if_due(Clock::time_point now) {
    if (o_.checkpoint.empty() || !exploring_.load()) return;
    if (std::chrono::duration<double>(now - last_checkpoint_).count() < o_.checkpoint_interval) return;
    save_now();
  }

  void save_now() {
    save_checkpoint(checkpoint_now(), o_.checkpoint);
    last_checkpoint_ = Clock::now();
    res_.checkpoint_written = true;
  }

  /// Runs f(0..threads−1) on as many threads; the first exception of any stops the others and is
  /// rethrown here (an exception leaving a std::thread would end the process).
  template <class F>
  void parallel(int threads, F&& f) {
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto guarded = [&](std::size_t t) {
      try {
        f(t);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        stopped_ = true;
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(guarded, static_cast<std::size_t>(t));
    guarded(0);
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
  }

  /// Bounds an animal with the screen directions and keeps only what ordering and exploring need:
  /// its choices go whatever the outcome (kept for every animal, infeasible ones included, they
  /// would dominate the memory: about 10 KB each at 8 modules); explore rebuilds them.
  void screen(std::vector<LatticePoint> pts, Animal& a, WorkerState& w) {
    a = make_animal(std::move(pts), allowed_, o_.constraints, params_);
    if (!a.infeasible) bound_root(a, w);
    std::vector<std::vector<Choice>>().swap(a.choices);
  }

  void bound_root(Animal& a, WorkerState& w) {
    Table t;
    const NodeView root{&a, std::vector<int>(a.points.size(), kOpen)};
    if (!add_lp_directions(root, screen_ws_, off_, t_h_, params_, t, w.lp_solves)) {
      a.infeasible = true;
      return;
    }
    t.build(a, box_);
    a.root_bound = bound_of(t.sums(root.fixed));
    if (use_rows_ && a.root_bound > threshold()) {
      ++w.row_solves;
      a.root_bound = std::min(a.root_bound, add_allocation_row(root, box_, t, threshold()));
    }
    if (static_cast<int>(a.points.size()) <= kKeepRootDirectionsUpTo) {
      a.root_dirs = t.dirs;
      a.root_rows = t.rows;
    }
  }

  /// Prune a node whose bound does not exceed this.
  [[nodiscard]] double threshold() const {
    const double v = incumbent_.load();
    return v == -kInf ? 0.0 : v * (1.0 + o_.relative_gap);
  }

  bool stop_now() {
    if (stopped_.load()) return true;
    if (o_.cancel.requested()) {
      interrupted_ = true;
      stopped_ = true;
    } else if (std::chrono::duration<double>(Clock::now() - start_).count() >= o_.time_limit) {
      stopped_ = true;
    }
    if (peers_) poll_news();
    report(false, -kInf);
    return stopped_.load();
  }

  /// Computes the progress at most once per interval (always when forced): the bound history's next
  /// point, and the progress callback's report.
  void report(bool force, double final_bound) {
    const std::unique_lock<std::mutex> lock(report_mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;
    const auto now = Clock::now();
    if (!force && std::chrono::duration<double>(now - last_report_).count() < kProgressInterval) return;
    last_report_ = now;
    if (!force) checkpoint_if_due(now);
    Progress p;
    p.phase = "certify";
    p.seconds = std::chrono::duration<double>(now - start_).count();
    {
      const std::lock_guard<std::mutex> best(best_mutex_);
      p.has_incumbent = res_.found;
      p.incumbent = res_.score.value;
    }
    // Sorted by root bound: the first animal (of this rank's share) not finished bounds every one
    // not finished.
    double open = final_bound;
    if (!force && !exploring_.load()) {
      open = all_animals_bound();  // the first pass: no animal is bounded yet
    } else if (!force) {
      const std::size_t k = std::min(next_.load(), mine_.size());
      for (std::size_t j = 0; j < k && !done_.empty(); ++j)
        if (!done_[mine_[j]].load()) {
          open = animals_[mine_[j]].root_bound;
          break;
        }
      if (open == -kInf && k < mine_.size() && !done_.empty()) open = animals_[mine_[k]].root_bound;
    }
    p.nodes = nodes_.load();
    long long finished = static_cast<long long>(finished_.load());
    if (peers_ && force) {  // the end: the sums over the ranks
      p.nodes = res_.nodes;
      finished = finished_all_;
    }
    if (peers_ && !force && exploring_.load()) {
      post_news(open);
      // The other ranks' shares: each one's last open bound (no larger than the root bound of its
      // first animal), nodes and finished animals; an incumbent value some rank has scored.
      const double incumbent = incumbent_.load();
      if (incumbent > -kInf && (!p.has_incumbent || incumbent > p.incumbent)) {
        p.has_incumbent = true;
        p.incumbent = incumbent;
      }
      const std::lock_guard<std::mutex> lock(peers_mutex_);
      for (std::size_t r = 0; r < latest_.size(); ++r)
        if (r != rank_) {
          open = std::max(open, std::min(latest_[r].open_bound, first_open_[r]));
          p.nodes += latest_[r].nodes;
          finished += latest_[r].finished;
        }
    }
    p.has_bound = std::isfinite(open);
    p.bound = std::max(open, p.has_incumbent ? p.incumbent : 0.0);
    p.gap = p.has_incumbent && p.has_bound && p.bound > 0.0 ? (p.bound - p.incumbent) / p.bound : 0.0;
    p.fraction_done = animals_.empty() ? 0.0 : static_cast<double>(finished) / static_cast<double>(animals_.size());
    if (!exploring_.load() && !force && first_pass_total_ > 0)  // minutes at 8 modules: say how far it is
      p.first_pass_done = static_cast<double>(first_pass_done_.load()) / static_cast<double>(first_pass_total_);
    auto& h = res_.bound_history;
    if (force || h.empty() || h.back().has_incumbent != p.has_incumbent || h.back().has_bound != p.has_bound ||
        h.back().incumbent != p.incumbent || h.back().bound != p.bound)
      h.push_back({p.seconds, p.incumbent, p.bound, p.fraction_done, p.has_incumbent, p.has_bound});
    if (progress_) progress_(p);
  }

  /// Scores a complete candidate and keeps it if it is the best.
  void offer(const std::vector<ModuleSpec>& m, bool is_start, WorkerState& w) {
    ++w.leaves;
    const Score s = score(m, params_, o_.objective, o_.constraints, o_.score);
    if (!s.feasible) return;
    w.leaf_upper = std::max(w.leaf_upper, std::max(s.upper, s.value));
    bool news = false;
    {
      const std::lock_guard<std::mutex> lock(best_mutex_);
      if (!res_.found || s.value > res_.score.value * (1.0 + kImprovement)) {
        res_.found = true;
        res_.best = m;
        res_.score = s;
        res_.time_to_best = std::chrono::duration<double>(Clock::now() - start_).count();
        if (is_start) res_.start_used = true;
        news = s.value > incumbent_.load();
        raise(incumbent_, s.value);  // another rank's value may be higher already
      }
    }
    if (news && peers_) post_news(last_open_.load());
  }

  void explore(const Animal& screened, WorkerState& w) {
    const Animal a = [&] {
      Animal full = make_animal(screened.points, allowed_, o_.constraints, params_);
      full.root_dirs = screened.root_dirs;
      full.root_rows = screened.root_rows;
      return full;
    }();
    Table t;
    t.dirs = a.root_dirs;
    t.rows = a.root_rows;
    const bool rebuilt = t.dirs.empty();  // not kept by the first pass (more than kKeepRootDirectionsUpTo)
    const NodeView root{&a, std::vector<int>(a.points.size(), kOpen)};
    if (rebuilt && !add_lp_directions(root, screen_ws_, off_, t_h_, params_, t, w.lp_solves)) {
      ++w.animals_pruned;  // not kept by the first pass, which found them (it found hover attainable)
      return;
    }
    double cut_bound = kInf;
    if (screen_ws_.size() < ws_.size() &&
        !add_lp_directions(root, ws_, off_, t_h_, params_, t, w.lp_solves, threshold(), &cut_bound)) {
      // The full direction set proves that no completion hovers, or one direction cuts the animal off.
      if (std::isfinite(cut_bound)) w.pruned_bound = std::max(w.pruned_bound, cut_bound);
      ++w.animals_pruned;
      return;
    }
    if (rebuilt && use_rows_) {
      ++w.row_solves;
      (void)add_allocation_row(root, box_, t, -kInf);
    }
    t.build(a, box_);
    const std::vector<double> sums = t.sums(root.fixed);
    double b = bound_of(sums);
    if (b > threshold() && o_.mix_depth > 0) {
      ++w.lp_solves;
      b = std::min(b, mixed_bound(a, t, root.fixed));
    }
    if (b <= threshold()) {  // the animal's full direction set cuts it off at once
      w.pruned_bound = std::max(w.pruned_bound, b);
      ++w.animals_pruned;
      return;
    }
    // Branch on the modules farthest from the centre first: their choices move the torque most.
    const std::size_t n = a.points.size();
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    const std::vector<Vector3> pos = centred_positions(a.points, params_);
    std::stable_sort(order.begin(), order.end(),
                     [&](int x, int y) { return pos[static_cast<std::size_t>(x)].norm() > pos[static_cast<std::size_t>(y)].norm(); });
    w.child.resize(2 * n);
    w.kids.resize(2 * n);
    w.states.resize(2 * n);
    std::vector<int> fixed = root.fixed;
    descend(a, t, fixed, sums, order, 0, w);
  }

  /// Depth k < n fixes the rotor of module order[k]; depth n + k its spin; depth 2n is a leaf.
  void descend(const Animal& a, const Table& t, std::vector<int>& fixed, const std::vector<double>& sums,
               const std::vector<int>& order, std::size_t depth, WorkerState& w,
               const detail::AllocationRow* row = nullptr) {
    const std::size_t n = order.size();
    if (depth == 2 * n) {
      leaf(a, fixed, w, row);
      return;
    }
    // Every rotor fixed, the spins open: above rank the table's rows, made for the whole animal,
    // are loose here; the node's own allocation row (from the animal's) bounds its 2ⁿ leaves
    // nearly as their scores would, for the price of a few of them.
    detail::AllocationRow local;
    if (depth == n && use_rows_ && static_cast<int>(n) >= o_.spin_node_rows_from) {
      ++w.row_solves;
      const auto r = spin_node_row(a, fixed, t.rows.empty() ? nullptr : &t.rows[0], threshold());
      if (r) {
        const double b = r->bound + kBoundRounding * std::max(std::abs(r->bound), 1.0);
        if (b <= threshold()) {
          w.pruned_bound = std::max(w.pruned_bound, b);
          ++w.row_pruned;
          return;
        }
        local = r->row;
        row = &local;
      }
    }
    const bool rotor_level = depth < n;
    const auto i = static_cast<std::size_t>(order[rotor_level ? depth : depth - n]);
    const int before = fixed[i];
    std::vector<int>& states = w.states[depth];
    states.clear();
    if (rotor_level) {
      for (int g = 0; g < static_cast<int>(a.choices[i].size() / 2); ++g) states.push_back(group(g));
    } else {
      states = {2 * group_of(before), 2 * group_of(before) + 1};
    }
    const std::vector<double>& out = t.terms(i, before);
    const std::size_t nd = sums.size();
    auto& child = w.child[depth];
    auto& kids = w.kids[depth];
    child.resize(states.size());
    kids.resize(states.size());
    for (std::size_t c = 0; c < states.size(); ++c) {
      const std::vector<double>& in = t.terms(i, states[c]);
      child[c].resize(nd);
      for (std::size_t k = 0; k < nd; ++k) child[c][k] = sums[k] - out[k] + in[k];
      kids[c] = {bound_of(child[c]), c};
    }
    w.nodes += static_cast<long long>(states.size());
    if ((nodes_.fetch_add(static_cast<long long>(states.size())) & (kCheckEvery - 1)) < static_cast<long long>(states.size()) &&
        stop_now())
      return;
    std::sort(kids.begin(), kids.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    for (std::size_t k = 0; k < kids.size() && !stopped_.load(); ++k) {
      const auto [b, c] = kids[k];
      double cut = b;
      if (cut > threshold() && rotor_level && static_cast<int>(depth) + 1 <= o_.mix_depth) {
        fixed[i] = states[c];
        ++w.lp_solves;
        cut = std::min(cut, mixed_bound(a, t, fixed));
      }
      if (cut <= threshold()) {
        if (std::isfinite(cut)) w.pruned_bound = std::max(w.pruned_bound, cut);
        continue;
      }
      fixed[i] = states[c];
      descend(a, t, fixed, child[c], order, depth + 1, w, row);
    }
    fixed[i] = before;
  }

  /// A complete candidate: when n = rank = 6 its value is closed form (C = M_tt⁻¹), and one that
  /// clearly cannot beat the incumbent is dropped without the full `score`.
  void leaf(const Animal& a, const std::vector<int>& fixed, WorkerState& w, const detail::AllocationRow* row) {
    const std::size_t n = a.points.size();
    const double cut = threshold();
    if (row) {  // the spin node's row at this candidate: a proof, no full score needed below it
      double b = detail::allocation_constant(*row, box_);
      for (std::size_t i = 0; i < n; ++i)
        b += detail::allocation_term(*row, a.choices[i][static_cast<std::size_t>(fixed[i])].column, box_);
      b += kBoundRounding * std::max(std::abs(b), 1.0);
      if (b <= cut) {
        w.pruned_bound = std::max(w.pruned_bound, b);
        ++w.row_pruned;
        return;
      }
    }
    if (n == 6 && o_.constraints.dof == 6 && cut > 0.0 && o_.constraints.min_authority.empty()) {
      Eigen::Matrix<double, 6, 6> M;
      for (std::size_t i = 0; i < n; ++i)
        M.col(static_cast<Eigen::Index>(i)) = a.choices[i][static_cast<std::size_t>(fixed[i])].column;
      const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(M);
      if (lu.rcond() > kQuickLeafRcond) {
        const Eigen::Matrix<double, 6, 6> C = lu.inverse();
        const Vector6 uh = C * t_h_;
        double r = kInf;
        for (Eigen::Index i = 0; i < 6; ++i) {
          const double margin = std::min(uh(i) - params_.u_min, params_.u_max - uh(i));
          r = std::min(r, margin / C.row(i).segment<3>(off_).norm());
        }
        ++w.quick_leaves;
        if (r < cut * (1.0 - kQuickLeafMargin)) {  // hover outside the box gives r < 0
          w.pruned_bound = std::max(w.pruned_bound, r * (1.0 + kQuickLeafMargin));
          return;
        }
      }
    }
    std::vector<ModuleSpec> m(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Choice& c = a.choices[i][static_cast<std::size_t>(fixed[i])];
      m[i].lattice = a.points[i];
      m[i].rotor = c.rotor;
      m[i].spin = c.spin;
    }
    offer(m, false, w);
  }

  /// The allocation row of a node whose modules have their rotors fixed, from `start`.
  [[nodiscard]] std::optional<detail::AllocationRowResult> spin_node_row(const Animal& a, const std::vector<int>& fixed,
                                                                         const detail::AllocationRow* start,
                                                                         double cut) const {
    return detail::best_allocation_row(active_columns(a, fixed), box_, start, cut,
                                       detail::kAllocationNodeRowEvaluations);
  }

  /// The bound of every animal not bounded otherwise (the smaller of the directions' and, at 6 DOF,
  /// the rows' all-animals bounds), computed on first use: about 40 ms that a run whose first
  /// pass bounds every animal never needs.
  double all_animals_bound() {
    std::call_once(all_animals_once_, [this] {
      all_animals_bound_ = detail::all_animals_bound(o_.modules, o_.objective, params_, allowed_);
      if (use_rows_)
        all_animals_bound_ =
            std::min(all_animals_bound_, detail::all_animals_rows_bound(o_.modules, o_.objective, params_, allowed_));
    });
    return all_animals_bound_;
  }

  /// More modules than the animals that can be held: the start (if any) is the incumbent and the
  /// bound is the all-animals bound, proven without enumerating an animal.
  CertifyResult beyond_enumeration(const std::vector<WorkerState>& ws) {
    res_.seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    for (const auto& w : ws) res_.leaves += w.leaves;
    res_.bound_over_all_animals = true;
    double bound = all_animals_bound();
    res_.ranks = static_cast<int>(size_);
    res_.nodes_per_rank = {0};
    res_.animals_explored_per_rank = {0};
    if (peers_) combine(bound, 0);  // the best start over the ranks
    res_.bound = res_.found ? std::max(bound, res_.score.value) : bound;
    if (res_.found) res_.gap = res_.bound > 0.0 ? (res_.bound - res_.score.value) / res_.bound : 0.0;
    if (all_animals_bound() < 0.0) {
      res_.status = SolveStatus::kInfeasible;
      res_.message = "no candidate of " + std::to_string(o_.modules) + " modules can hover (the all-animals bound is negative)";
    } else {
      res_.status = SolveStatus::kLimit;
      res_.message = std::to_string(o_.modules) + " modules: more animals than the branch and bound enumerates (up to " +
                     std::to_string(kCertifyEnumeratedModules) + " modules); the bound is the all-animals bound";
    }
    report(true, res_.bound);
    return res_;
  }

  CertifyResult finish(const std::vector<WorkerState>& ws) {
    res_.seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    double bound = -kInf;
    long long explored = 0;
    for (const auto& w : ws) {
      res_.nodes += w.nodes;
      res_.leaves += w.leaves;
      res_.quick_leaves += w.quick_leaves;
      res_.lp_solves += w.lp_solves;
      res_.allocation_rows += w.row_solves;
      res_.allocation_row_cuts += w.row_pruned;
      res_.animals_pruned += w.animals_pruned;
      explored += w.animals_explored;
      bound = std::max({bound, w.pruned_bound, w.leaf_upper});
    }
    // This rank's share of pass 2 (every animal alone): the other ranks bound theirs.
    for (std::size_t k : mine_) {
      const Animal& a = animals_[k];
      if (a.infeasible) continue;
      const bool finished = k < done_.size() && done_[k].load();
      if (!finished) bound = std::max(bound, a.root_bound);  // stopped while open: its root bound holds
    }
    // Stopped in the first pass: the animals it did not reach are bounded by the all-animals bound.
    if (!screened_) bound = std::max(bound, all_animals_bound());
    res_.bound_over_all_animals = !screened_;
    if (!o_.checkpoint.empty() && screened_) save_now();
    res_.ranks = static_cast<int>(size_);
    res_.nodes_per_rank = {res_.nodes};
    res_.animals_explored_per_rank = {explored};
    if (peers_) combine(bound, explored);
    const bool stopped = stopped_.load();
    if (res_.found) bound = std::max(bound, res_.score.value);
    res_.bound = bound;
    if (res_.found) res_.gap = bound > 0.0 ? (bound - res_.score.value) / bound : 0.0;
    if (interrupted_.load()) {
      res_.status = SolveStatus::kInterrupted;
      res_.message = "interrupted";
    } else if (stopped) {
      res_.status = SolveStatus::kLimit;
      res_.message = screened_ ? "time limit reached"
                               : "time limit reached while the first pass bounded the " + std::to_string(animals_.size()) +
                                     " animals: the bound is the all-animals bound";
    } else if (!res_.found) {
      res_.status = SolveStatus::kInfeasible;
      res_.message = "no candidate of " + std::to_string(o_.modules) + " modules satisfies the constraints";
    } else if (res_.gap > o_.relative_gap * (1.0 + kGapSlack)) {
      // Only a resumed checkpoint can leave a bound above the pruning threshold (one edited, or
      // saved without its incumbent): the run is complete, the proof is not.
      res_.status = SolveStatus::kFeasible;
      res_.message = "every animal is done, but the resumed checkpoint's bound exceeds the incumbent by more than the gap";
    } else {
      res_.status = SolveStatus::kOptimal;
      res_.message = "optimal: no candidate exceeds the bound";
    }
    report(true, bound);
    return res_;
  }

  const CertifyOptions& o_;
  const ModuleParams& params_;
  const ProgressCallback& progress_;
  int off_;
  std::vector<Vector3> ws_, screen_ws_;
  Wrench t_h_;
  detail::AllocationBoxes box_;
  bool use_rows_ = false;
  Clock::time_point start_, last_report_;
  CertifyResult res_;
  std::vector<int> allowed_;  // the rotor directions allowed
  std::vector<Animal> animals_;
  std::vector<std::atomic<bool>> done_;
  std::atomic<std::size_t> next_{0}, finished_{0};
  std::atomic<std::size_t> first_pass_done_{0};  // animals of this rank's share the first pass bounded
  std::size_t first_pass_total_ = 0;
  std::atomic<long long> nodes_{0};
  std::atomic<double> incumbent_{-kInf};
  std::atomic<double> done_bound_{-kInf};  // bound of the finished animals (checkpoints)
  std::once_flag all_animals_once_;
  double all_animals_bound_ = kInf;  // set by all_animals_bound()
  std::atomic<bool> stopped_{false}, interrupted_{false};
  std::atomic<bool> exploring_{false};     // in the second pass: a checkpoint can be written
  Clock::time_point last_checkpoint_ = Clock::now();
  long long nodes_before_ = 0;  // nodes of the runs a checkpoint resumes
  bool screened_ = false;  // the first pass bounded every animal
  std::mutex best_mutex_, report_mutex_;
  // Ranks sharing the run (certify_peers.hpp); null alone. Every call to it under peers_mutex_.
  CertifyPeers* peers_ = nullptr;
  std::size_t rank_ = 0, size_ = 1;
  std::mutex peers_mutex_;
  std::vector<CertifyNews> latest_;   // the last news of every rank
  std::atomic<double> last_open_{kInf};  // the open bound this rank last posted
  long long finished_all_ = 0;           // animals finished by every rank (at the end)
  std::vector<double> first_open_;    // per rank: the root bound of its share's first animal
  std::vector<std::size_t> mine_;     // pass 2: this rank's animals (sorted indices), in order
};

}  // namespace

std::string CertifyOptions::validate() const {
  if (modules < 1 || modules > kMaxModules)
    return "modules: expected 1.." + std::to_string(kMaxModules) + ", got " + std::to_string(modules);
  if (objective != Objective::kTorque && objective != Objective::kThrust)
    return std::string("objective: the certified branch and bound bounds the torque or thrust ball, got ") +
           to_string(objective);
  if (!(relative_gap >= 0.0) || !std::isfinite(relative_gap)) return "relative_gap: must be finite and >= 0";
  if (!(time_limit > 0.0)) return "time_limit: must be > 0 seconds";
  if (directions < 4) return "directions: expected >= 4, got " + std::to_string(directions);
  if (screen_directions < 4) return "screen_directions: expected >= 4, got " + std::to_string(screen_directions);
  if (mix_depth < 0) return "mix_depth: must be >= 0";
  if (spin_node_rows_from < 1) return "spin_node_rows_from: expected >= 1, got " + std::to_string(spin_node_rows_from);
  if (!(checkpoint_interval > 0.0) || !std::isfinite(checkpoint_interval))
    return "checkpoint_interval: must be > 0 seconds";
  if (threads < 1 || threads > kMaxThreads) return "threads: expected 1.." + std::to_string(kMaxThreads) + ", got " + std::to_string(threads);
  if (peers && peers->size() > 1 && (!checkpoint.empty() || resume))
    return std::string(checkpoint.empty() ? "resume" : "checkpoint") + ": not supported over more than one rank";
  if (peers && (peers->size() < 1 || peers->rank() < 0 || peers->rank() >= peers->size()))
    return "peers: rank " + std::to_string(peers->rank()) + " of " + std::to_string(peers->size());
  if (start && static_cast<int>(start->size()) != modules) return "start: must have `modules` modules";
  if (std::string w = constraints.validate(); !w.empty()) return w;
  return score.validate();
}

CertifyResult certify(const CertifyOptions& options, const ModuleParams& params, const ProgressCallback& progress) {
  if (std::string why = options.validate(); !why.empty()) throw InputError(why);
  if (std::string why = params.validate(); !why.empty()) throw InputError(why);
  if (options.resume && options.resume->fingerprint != certify_fingerprint(options, params))
    throw InputError("--resume: the checkpoint is of another certification (it proves \"" +
                     options.resume->fingerprint + "\"; this run is \"" + certify_fingerprint(options, params) + "\")");
  BranchAndBound bb(options, params, progress);
  return bb.run();
}

double candidate_bound(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
                       int directions) {
  if (objective != Objective::kTorque && objective != Objective::kThrust)
    throw InputError(std::string("candidate_bound: objective must be torque or thrust, got ") + to_string(objective));
  if (directions < 1) throw InputError("candidate_bound: directions must be >= 1");
  Animal a;
  for (const auto& m : modules) {
    if (m.rotor < 0 || m.rotor >= geometry::kNumDirections)
      throw InputError("candidate_bound: rotor index " + std::to_string(m.rotor) + " is not in 0..19");
    a.points.push_back(m.lattice);
  }
  const std::vector<Vector3> pos = centred_positions(a.points, params);
  for (std::size_t i = 0; i < modules.size(); ++i)
    a.choices.push_back({make_choice(modules[i].rotor, modules[i].spin, pos[i], params)});
  Wrench t_h = Wrench::Zero();
  t_h(kFz) = static_cast<double>(modules.size()) * params.mass_kg * kGravity;
  Table t;
  long long solves = 0;
  const NodeView v{&a, std::vector<int>(modules.size(), 0)};
  if (!add_lp_directions(v, sphere_points(directions), subspace_offset(objective), t_h, params, t, solves)) return -kInf;
  t.build(a, {subspace_offset(objective), t_h, params.u_min, params.u_max});
  return bound_of(t.sums(v.fixed));
}

}  // namespace dodeca::optimize
