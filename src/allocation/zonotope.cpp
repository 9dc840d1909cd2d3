#include "dodeca/allocation/zonotope.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "dodeca/tolerances.hpp"

namespace dodeca::allocation {
namespace {

std::uint64_t binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  long double b = 1;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b > 1.8e19L ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(b + 0.5L);
}

}  // namespace

GlobalAuthority global_authority(const PreparedProblem& p, const ZonotopeOptions& options) {
  GlobalAuthority out;
  const int r = p.rank;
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
  const int m = static_cast<int>(gens.size());
  Eigen::MatrixXd G(r, m);
  for (int i = 0; i < m; ++i) G.col(i) = gens[static_cast<std::size_t>(i)];
  std::array<Eigen::MatrixXd, kNumSubspaces> SK;
  for (int k = 0; k < kNumSubspaces; ++k) SK[static_cast<std::size_t>(k)] = subspace_projector(static_cast<Subspace>(k)) * p.K;
  std::array<bool, kNumSubspaces> in_range{};
  for (int k = 0; k < kNumSubspaces; ++k) {
    const Matrix6 S = subspace_projector(static_cast<Subspace>(k));
    in_range[static_cast<std::size_t>(k)] = ((Matrix6::Identity() - p.H) * S).norm() <= kSubspaceInRange * S.norm();
  }
  std::array<double, kNumSubspaces> best;
  best.fill(std::numeric_limits<double>::infinity());
  double sphere = std::numeric_limits<double>::infinity();

  auto consider = [&](const Eigen::VectorXd& nu) {
    const double dist = (G.transpose() * nu).cwiseAbs().sum() - std::abs(nu.dot(x - c));
    sphere = std::min(sphere, dist);
    for (int k = 0; k < kNumSubspaces; ++k) {
      const double w = (SK[static_cast<std::size_t>(k)] * nu).norm();
      if (w > 0.0) best[static_cast<std::size_t>(k)] = std::min(best[static_cast<std::size_t>(k)], dist / w);
    }
    ++out.facets;
  };

  if (r == 1) {
    Eigen::VectorXd nu = Eigen::VectorXd::Ones(1);
    consider(nu);
    out.subsets = 1;
  } else {
    const std::uint64_t total = binomial(m, r - 1);
    if (total > options.max_subsets) {
      out.status = SolveStatus::kLimit;
      out.message = "global authority: C(" + std::to_string(m) + ", " + std::to_string(r - 1) + ") generator subsets exceed max_subsets";
      return out;
    }
    std::vector<int> idx(static_cast<std::size_t>(r - 1));
    for (int i = 0; i < r - 1; ++i) idx[static_cast<std::size_t>(i)] = i;
    Eigen::MatrixXd sub(r, r - 1);
    while (true) {
      for (int i = 0; i < r - 1; ++i) sub.col(i) = G.col(idx[static_cast<std::size_t>(i)]);
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(sub, Eigen::ComputeFullU);
      const auto& sv = svd.singularValues();
      ++out.subsets;
      if (sv(r - 2) > tol::kRankRelative * sv(0)) consider(svd.matrixU().col(r - 1));
      // next combination
      int i = r - 2;
      while (i >= 0 && idx[static_cast<std::size_t>(i)] == m - (r - 1) + i) --i;
      if (i < 0) break;
      ++idx[static_cast<std::size_t>(i)];
      for (int k = i + 1; k < r - 1; ++k) idx[static_cast<std::size_t>(k)] = idx[static_cast<std::size_t>(k - 1)] + 1;
    }
  }
  out.sphere_radius = std::max(0.0, sphere);
  for (int k = 0; k < kNumSubspaces; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    out.authority.radius[kk] = in_range[kk] && std::isfinite(best[kk]) ? std::max(0.0, best[kk]) : 0.0;
  }
  // t^h on the boundary (radius 0 up to round-off) is hover-feasible; clearly outside is not.
  const double scale = G.colwise().norm().sum() + x.norm();
  if (sphere < -tol::kLpFeasibility * scale) {
    out.status = SolveStatus::kInfeasible;
    out.message = "t^h lies outside the global reachable set T: the vehicle cannot hover";
  }
  return out;
}

}  // namespace dodeca::allocation
