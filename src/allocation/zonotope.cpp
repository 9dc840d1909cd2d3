#include "dodeca/allocation/zonotope.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <thread>
#include <vector>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/tolerances.hpp"
#include "dodeca/worker_pool.hpp"

namespace dodeca::allocation {
namespace {

using Clock = std::chrono::steady_clock;
using Vec6 = Eigen::Matrix<double, 6, 1>;

std::uint64_t binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  long double b = 1;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b > 1.8e19L ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(b + 0.5L);
}

/// The merged generators in range coordinates and what every candidate normal is scored with.
/// Vectors are padded to 6 entries (rows ≥ r are zero) so that all work is fixed-size.
struct Setup {
  int r = 0;
  int m = 0;
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> G;  ///< 6 × m, rows ≥ r zero
  Vec6 xc = Vec6::Zero();                                       ///< Kᵀ t^h − c
  Matrix6 K = Matrix6::Zero();                                  ///< columns ≥ r zero
  std::array<Vec6, kNumSubspaces> rows{};  ///< diagonal of each subspace projector (0/1)
  std::array<bool, kNumSubspaces> in_range{};
  double scale = 0.0;  ///< magnitude of the data for the hover-feasibility test
};

Setup make_setup(const PreparedProblem& p) {
  Setup s;
  s.r = p.rank;
  const double half = 0.5 * (p.u_max - p.u_min);
  const Eigen::MatrixXd Gfull = p.K.transpose() * p.M_tt * half;  // r × n generators in range coordinates
  const Eigen::VectorXd c = p.K.transpose() * p.M_tt * Eigen::VectorXd::Constant(p.n(), 0.5 * (p.u_min + p.u_max));
  const Eigen::VectorXd x = p.K.transpose() * p.t_h;
  // Merge parallel generators (sum of |lengths| along a common unit direction).
  const double gscale = Gfull.colwise().norm().maxCoeff();
  std::vector<Eigen::VectorXd> gens;
  for (int i = 0; i < p.n(); ++i) {
    Eigen::VectorXd g = Gfull.col(i);
    if (g.norm() <= tol::kRankRelative * gscale) continue;
    bool merged = false;
    for (auto& h : gens) {
      const double cosang = g.dot(h) / (g.norm() * h.norm());
      if (std::abs(std::abs(cosang) - 1.0) <= tol::kRankRelative) {
        h += (cosang > 0 ? 1.0 : -1.0) * g;
        merged = true;
        break;
      }
    }
    if (!merged) gens.push_back(g);
  }
  // Longest first: the pruned support sums of global_authority reach their threshold sooner.
  // The order of a stable sort, by an index tie-break: std::stable_sort's temporary buffer trips
  // AddressSanitizer's alloc-dealloc check when a linked solver library replaces operator delete.
  std::vector<int> order(gens.size());
  std::vector<double> norms(gens.size());
  for (std::size_t i = 0; i < gens.size(); ++i) {
    order[i] = static_cast<int>(i);
    norms[i] = gens[i].norm();
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    return norms[ua] != norms[ub] ? norms[ua] > norms[ub] : a < b;
  });
  std::vector<Eigen::VectorXd> sorted;
  sorted.reserve(gens.size());
  for (int i : order) sorted.push_back(std::move(gens[static_cast<std::size_t>(i)]));
  gens = std::move(sorted);
  s.m = static_cast<int>(gens.size());
  s.G = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>::Zero(6, s.m);
  for (int i = 0; i < s.m; ++i) s.G.col(i).head(s.r) = gens[static_cast<std::size_t>(i)];
  s.xc.head(s.r) = x - c;
  s.K.leftCols(s.r) = p.K;
  for (int k = 0; k < kNumSubspaces; ++k) {
    const Matrix6 S = subspace_projector(static_cast<Subspace>(k));
    s.rows[static_cast<std::size_t>(k)] = S.diagonal();
    s.in_range[static_cast<std::size_t>(k)] = ((Matrix6::Identity() - p.H) * S).norm() <= kSubspaceInRange * S.norm();
  }
  s.scale = s.G.colwise().norm().sum() + x.norm();
  return s;
}

/// Running minima over candidate normals (one per thread, merged at the end).
struct alignas(64) Minima {
  std::array<double, kNumSubspaces> sub;
  double sphere = std::numeric_limits<double>::infinity();
  std::uint64_t subsets = 0;
  std::uint64_t facets = 0;
  Minima() { sub.fill(std::numeric_limits<double>::infinity()); }
  /// The support distance below which a unit normal ν with K ν = Knu lowers some reported
  /// minimum: max(sphere, best_k ‖S_k K ν‖ over the subspaces inside range(M_tt); the others are
  /// reported as 0).
  [[nodiscard]] double threshold(const Setup& s, const Vec6& Knu) const {
    const Vec6 sq = Knu.cwiseAbs2();
    double t = sphere;
    for (std::size_t k = 0; k < sub.size(); ++k)
      if (s.in_range[k]) t = std::max(t, sub[k] * std::sqrt(s.rows[k].dot(sq)));
    return t;
  }
  /// Scores a unit normal ν (range coordinates) with support distance `dist` and K ν (the caller
  /// counts `facets`).
  void consider(double dist, const Vec6& Knu, const Setup& s) {
    sphere = std::min(sphere, dist);
    const Vec6 sq = Knu.cwiseAbs2();
    for (std::size_t k = 0; k < sub.size(); ++k) {
      const double w = std::sqrt(s.rows[k].dot(sq));
      if (w > 0.0) sub[k] = std::min(sub[k], dist / w);
    }
  }
  void merge(const Minima& o) {
    for (std::size_t k = 0; k < sub.size(); ++k) sub[k] = std::min(sub[k], o.sub[k]);
    sphere = std::min(sphere, o.sphere);
    subsets += o.subsets;
    facets += o.facets;
  }
};

/// Fills `out` from the minima; `complete` = every candidate was examined.
void finish(const PreparedProblem& p, const Setup& s, const Minima& mn, bool complete, GlobalAuthority& out) {
  out.subsets = mn.subsets;
  out.facets = mn.facets;
  out.sphere_upper = std::max(0.0, mn.sphere);
  for (int k = 0; k < kNumSubspaces; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    out.upper.radius[kk] = s.in_range[kk] && std::isfinite(mn.sub[kk]) ? std::max(0.0, mn.sub[kk]) : 0.0;
  }
  if (complete) {
    out.authority = out.upper;
    out.sphere_radius = out.sphere_upper;
  } else {
    // T ⊇ T_C for the pseudo-inverse C (Fact III.2): its closed-form authority is a lower bound.
    const AllocationMatrix C = dynamics::pseudo_inverse(p.M_tt);
    out.authority = authority(p, C);
    for (int k = 0; k < kNumSubspaces; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      out.authority.radius[kk] = std::min(out.authority.radius[kk], out.upper.radius[kk]);
    }
    out.sphere_radius = std::min(ball_radius(p, C, Matrix6::Identity()), out.sphere_upper);
  }
  // t^h on the boundary (radius 0 up to round-off) is hover-feasible; clearly outside is not.
  if (mn.sphere < -tol::kLpFeasibility * s.scale) {
    out.status = SolveStatus::kInfeasible;
    out.message = "t^h lies outside the global reachable set T: the vehicle cannot hover";
  }
}

/// Orthonormal basis of the plane of range coordinates orthogonal to the generators `idx`
/// (r − 2 of them), by modified Gram–Schmidt with one re-orthogonalisation. Returns false when the
/// generators are dependent: min/max of the Gram–Schmidt lengths (the |R_kk| of a QR) at most
/// tol::kRankRelative. Since σ_min ≤ min |R_kk| and σ_max ≥ max |R_kk|, a subset skipped here also
/// fails the SVD test of the direct route. `rmin`, `rmax` receive the extreme lengths.
bool plane_basis(const Setup& s, const int* idx, int k, Vec6& e1, Vec6& e2, double& rmin, double& rmax) {
  std::array<Vec6, 6> b;
  rmin = std::numeric_limits<double>::infinity();
  rmax = 0.0;
  auto orthogonalise = [&](Vec6& v, int upto) {
    for (int pass = 0; pass < 2; ++pass)
      for (int l = 0; l < upto; ++l) v -= b[static_cast<std::size_t>(l)].dot(v) * b[static_cast<std::size_t>(l)];
  };
  for (int l = 0; l < k; ++l) {
    Vec6 v = s.G.col(idx[l]);
    orthogonalise(v, l);
    const double len = v.norm();
    rmin = std::min(rmin, len);
    rmax = std::max(rmax, len);
    if (!(len > 0.0)) return false;
    b[static_cast<std::size_t>(l)] = v / len;
  }
  if (k > 0 && !(rmin > tol::kRankRelative * rmax)) return false;
  // Complete with the two coordinate axes that keep the most after projection.
  for (int extra = 0; extra < 2; ++extra) {
    double best = -1.0;
    Vec6 pick = Vec6::Zero();
    for (int a = 0; a < s.r; ++a) {
      Vec6 v = Vec6::Unit(a);
      orthogonalise(v, k + extra);
      const double len = v.norm();
      if (len > best) {
        best = len;
        pick = v / len;
      }
    }
    b[static_cast<std::size_t>(k + extra)] = pick;
  }
  e1 = b[static_cast<std::size_t>(k)];
  e2 = b[static_cast<std::size_t>(k + 1)];
  return true;
}

/// Scores every completion j > idx[k−1] of the (r − 2)-subset idx: ν ⊥ idx ∪ {j}. Work arrays
/// qx, qy (size m) hold the projections of all generators on the plane.
void score_group(const Setup& s, const int* idx, int k, std::vector<double>& qx, std::vector<double>& qy, Minima& mn) {
  const int first = k > 0 ? idx[k - 1] + 1 : 0;
  mn.subsets += static_cast<std::uint64_t>(s.m - first);
  Vec6 e1, e2;
  double rmin = 0.0, rmax = 0.0;
  if (!plane_basis(s, idx, k, e1, e2, rmin, rmax)) return;
  const int m = s.m;
  qx.assign(static_cast<std::size_t>(m), 0.0);
  qy.assign(static_cast<std::size_t>(m), 0.0);
  for (int a = 0; a < s.r; ++a) {
    const double* row = s.G.row(a).data();
    const double c1 = e1(a), c2 = e2(a);
    for (int i = 0; i < m; ++i) {
      qx[static_cast<std::size_t>(i)] += c1 * row[i];
      qy[static_cast<std::size_t>(i)] += c2 * row[i];
    }
  }
  const double wx = e1.dot(s.xc), wy = e2.dot(s.xc);
  Eigen::Matrix<double, 6, 2> KE;
  KE.col(0) = s.K * e1;
  KE.col(1) = s.K * e2;
  const double* px = qx.data();
  const double* py = qy.data();
  constexpr int kChunk = 16;
  for (int j = first; j < m; ++j) {
    const double len = std::sqrt(px[j] * px[j] + py[j] * py[j]);
    // The (r − 1)-subset's last Gram–Schmidt length is |q_j|: the same rank test as above.
    if (!(len > tol::kRankRelative * std::max(rmax, len)) ||
        (k > 0 && !(rmin > tol::kRankRelative * std::max(rmax, len))))
      continue;
    const double ax = -py[j] / len, ay = px[j] / len;  // ν in plane coordinates
    const double off = std::abs(ax * wx + ay * wy);
    // dist = Σ_i |νᵀ g_i| − |νᵀ(x − c)|, a sum of non-negative terms minus `off`. This normal
    // lowers radius k only if dist < best_k ‖S_k K ν‖ (and the sphere only if dist < best), so once
    // a partial sum reaches the largest of those the rest of the sum is skipped (exact pruning).
    // Generators are sorted by decreasing length, so partial sums grow fast.
    const Vec6 Knu = KE * Eigen::Vector2d(ax, ay);
    const double stop = mn.threshold(s, Knu) + off;
    double h = 0.0;
    int i0 = 0;
    using Chunk = Eigen::Array<double, kChunk, 1>;
    for (; i0 + kChunk <= m && h < stop; i0 += kChunk)
      h += (ax * Eigen::Map<const Chunk>(px + i0) + ay * Eigen::Map<const Chunk>(py + i0)).abs().sum();
    if (h < stop && i0 < m)
      h += (ax * Eigen::Map<const Eigen::ArrayXd>(px + i0, m - i0) + ay * Eigen::Map<const Eigen::ArrayXd>(py + i0, m - i0))
               .abs()
               .sum();
    ++mn.facets;
    if (h >= stop) continue;
    mn.consider(h - off, Knu, s);
  }
}

/// Next k-combination of {lo, …, m − 1} in lexicographic order; false after the last.
bool next_combination(int* idx, int k, int lo, int m) {
  int i = k - 1;
  while (i >= 0 && idx[i] == m - k + i) --i;
  if (i < 0 || idx[i] < lo) return false;
  ++idx[i];
  for (int l = i + 1; l < k; ++l) idx[l] = idx[l - 1] + 1;
  return true;
}

}  // namespace

std::string ZonotopeOptions::validate() const {
  std::ostringstream os;
  if (!(max_seconds >= 0.0) || !std::isfinite(max_seconds)) os << "global authority max_seconds: must be finite and >= 0, got " << max_seconds;
  else if (threads < 0) os << "global authority threads: must be >= 0, got " << threads;
  return os.str();
}

GlobalAuthority global_authority(const PreparedProblem& p, const ZonotopeOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError(why);
  const auto t0 = Clock::now();
  GlobalAuthority out;
  const Setup s = make_setup(p);
  const int r = s.r;
  Minima total;
  if (r == 1) {
    const double dist = s.G.row(0).cwiseAbs().sum() - std::abs(s.xc(0));
    total.consider(dist, s.K.col(0), s);
    ++total.facets;
    total.subsets = 1;
    out.total_subsets = 1;
    finish(p, s, total, true, out);
    out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  }
  out.total_subsets = binomial(s.m, r - 1);
  if (out.total_subsets > options.max_subsets) {
    out.status = SolveStatus::kLimit;
    out.message = "global authority: C(" + std::to_string(s.m) + ", " + std::to_string(r - 1) +
                  ") generator subsets exceed max_subsets";
    return out;
  }
  const int k = r - 2;  // size of the groups sharing one plane
  // Work items: the first generator of the group (all groups when k ≤ 1 are one item each).
  const int items = k == 0 ? 1 : s.m;
  std::atomic<int> next_item{0};
  std::atomic<std::uint64_t> done{0};
  std::atomic<bool> stop{false};
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int nthreads = std::max(1, std::min(options.threads > 0 ? options.threads : static_cast<int>(hw), items));
  std::vector<Minima> local(static_cast<std::size_t>(nthreads));
  auto worker = [&](int t) {
    std::vector<double> qx, qy;
    Minima& mn = local[static_cast<std::size_t>(t)];
    std::array<int, 6> idx{};
    for (int item = next_item++; item < items && !stop.load(std::memory_order_relaxed) && !options.cancel.requested();
         item = next_item++) {
      const std::uint64_t before = mn.subsets;
      if (k == 0) {
        score_group(s, idx.data(), 0, qx, qy, mn);
      } else {
        idx[0] = item;
        for (int l = 1; l < k; ++l) idx[static_cast<std::size_t>(l)] = item + l;
        if (idx[static_cast<std::size_t>(k - 1)] < s.m) {
          std::uint64_t count = 0;
          do {
            score_group(s, idx.data(), k, qx, qy, mn);
            if ((++count & 255u) == 0 &&
                (options.cancel.requested() ||
                 (options.max_seconds > 0.0 &&
                  std::chrono::duration<double>(Clock::now() - t0).count() > options.max_seconds))) {
              stop = true;
              break;
            }
          } while (next_combination(idx.data(), k, item + 1, s.m) && idx[0] == item);
        }
      }
      done += mn.subsets - before;
    }
  };
  std::function<void()> poll;
  if (options.progress) poll = [&] { options.progress(done.load(), out.total_subsets); };
  run_workers(nthreads, worker, poll);
  for (const auto& mn : local) total.merge(mn);
  const bool complete = total.subsets >= out.total_subsets;
  finish(p, s, total, complete, out);
  if (!complete && out.status == SolveStatus::kOptimal) {
    const bool cancelled = options.cancel.requested();
    out.status = cancelled ? SolveStatus::kInterrupted : SolveStatus::kLimit;
    std::ostringstream os;
    os << "global authority: ";
    if (cancelled)
      os << "interrupted";
    else
      os << "time budget of " << options.max_seconds << " s reached";
    os << " after " << total.subsets << " of " << out.total_subsets
       << " generator subsets; authority is the certified lower bound and upper the certified upper bound";
    out.message = os.str();
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

GlobalAuthority global_authority_by_subsets(const PreparedProblem& p, const ZonotopeOptions& options) {
  const auto t0 = Clock::now();
  GlobalAuthority out;
  const Setup s = make_setup(p);
  const int r = s.r, m = s.m;
  Minima mn;
  auto consider = [&](const Eigen::VectorXd& nu) {
    Vec6 nu6 = Vec6::Zero();
    nu6.head(r) = nu;
    const double dist = (s.G.transpose() * nu6).cwiseAbs().sum() - std::abs(nu6.dot(s.xc));
    mn.consider(dist, s.K * nu6, s);
    ++mn.facets;
  };
  if (r == 1) {
    consider(Eigen::VectorXd::Ones(1));
    mn.subsets = out.total_subsets = 1;
  } else {
    out.total_subsets = binomial(m, r - 1);
    if (out.total_subsets > options.max_subsets) {
      out.status = SolveStatus::kLimit;
      out.message = "global authority: C(" + std::to_string(m) + ", " + std::to_string(r - 1) +
                    ") generator subsets exceed max_subsets";
      return out;
    }
    std::vector<int> idx(static_cast<std::size_t>(r - 1));
    for (int i = 0; i < r - 1; ++i) idx[static_cast<std::size_t>(i)] = i;
    Eigen::MatrixXd sub(r, r - 1);
    do {
      for (int i = 0; i < r - 1; ++i) sub.col(i) = s.G.col(idx[static_cast<std::size_t>(i)]).head(r);
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(sub, Eigen::ComputeFullU);
      const auto& sv = svd.singularValues();
      ++mn.subsets;
      if (sv(r - 2) > tol::kRankRelative * sv(0)) consider(svd.matrixU().col(r - 1));
    } while (next_combination(idx.data(), r - 1, 0, m));
  }
  finish(p, s, mn, true, out);
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace dodeca::allocation
