#include "allocation_bound.hpp"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dodeca/tolerances.hpp"

namespace dodeca::optimize::detail {

namespace {

using Matrix63 = Eigen::Matrix<double, 6, 3>;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Smoothing temperatures, relative to the starting bound per module: each L-BFGS run starts where
/// the previous one ended, and the exact bound is evaluated unsmoothed at every point it visits.
constexpr std::array<double, 3> kTemperatures{1e-1, 1e-2, 1e-3};
/// L-BFGS stops a temperature when the smoothed bound improves by less than this (relative).
constexpr double kRelativeImprovement = 1e-7;
constexpr auto kVariables = static_cast<unsigned>(kAllocationRowVariables);

Matrix63 unit_block(int off) {
  Matrix63 E = Matrix63::Zero();
  for (int k = 0; k < 3; ++k) E(off + k, k) = 1.0;
  return E;
}

/// The smoothed bound and its gradient for one temperature; remembers the best exact bound seen.
struct Smoothed {
  Smoothed(const std::vector<std::vector<Vector6d>>& c, const AllocationBoxes& b) : columns(c), box(b) {}
  const std::vector<std::vector<Vector6d>>& columns;
  const AllocationBoxes& box;
  double mu = 1.0;
  double cut = -kInf;
  nlopt_opt opt = nullptr;
  double best = kInf;
  std::array<double, kVariables> best_x{};
  std::vector<double> f;  // per piece of one module: its value
  std::vector<Vector6d> v;  // per column: Dᵀm in its first 3 entries

  double operator()(const double* x, double* grad) {
    const int off = box.subspace_offset;
    const AllocationRow r = allocation_row_from(x, off);
    const double h = 0.5 * (box.u_max - box.u_min), mid = 0.5 * (box.u_max + box.u_min);
    double smooth = r.nu.dot(box.t_h), exact = smooth;
    Matrix63 gD = Matrix63::Zero();
    Vector6d gnu = box.t_h;
    for (const auto& cols : columns) {
      f.resize(3 * cols.size());
      v.resize(cols.size());
      double top = -kInf;
      for (std::size_t c = 0; c < cols.size(); ++c) {
        const double a = r.nu.dot(cols[c]);
        v[c].head<3>() = r.D.transpose() * cols[c];
        const double g = v[c].head<3>().norm();
        v[c](3) = g;
        f[3 * c] = -box.u_min * a;
        f[3 * c + 1] = -box.u_max * a;
        f[3 * c + 2] = h * g - mid * a;
        top = std::max({top, f[3 * c], f[3 * c + 1], f[3 * c + 2]});
      }
      exact += top;
      double total = 0.0;
      for (double& y : f) total += (y = std::exp((y - top) / mu));
      smooth += top + mu * std::log(total);
      if (!grad) continue;
      for (std::size_t c = 0; c < cols.size(); ++c) {
        const double w_lo = f[3 * c] / total, w_hi = f[3 * c + 1] / total, w_mid = f[3 * c + 2] / total;
        gnu -= (w_lo * box.u_min + w_hi * box.u_max + w_mid * mid) * cols[c];
        if (v[c](3) > 0.0) gD += (w_mid * h / v[c](3)) * cols[c] * v[c].head<3>().transpose();
      }
    }
    if (exact < best) {
      best = exact;
      std::copy(x, x + kVariables, best_x.begin());
    }
    if (exact <= cut && opt) nlopt_force_stop(opt);
    if (grad) {
      const double trace = gD(off, 0) + gD(off + 1, 1) + gD(off + 2, 2);
      gD -= trace / 3.0 * unit_block(off);
      std::copy(gD.data(), gD.data() + 18, grad);
      std::copy(gnu.data(), gnu.data() + 6, grad + 18);
    }
    return std::isfinite(smooth) ? smooth : std::numeric_limits<double>::max();
  }
};

double smoothed_objective(unsigned, const double* x, double* grad, void* data) {
  return (*static_cast<Smoothed*>(data))(x, grad);
}

}  // namespace

AllocationRow allocation_row_from(const double* x, int subspace_offset) {
  AllocationRow r;
  r.D = Eigen::Map<const Matrix63>(x);
  const double trace = r.D(subspace_offset, 0) + r.D(subspace_offset + 1, 1) + r.D(subspace_offset + 2, 2);
  r.D += (1.0 - trace) / 3.0 * unit_block(subspace_offset);
  r.nu = Eigen::Map<const Vector6d>(x + 18);
  return r;
}

double allocation_term(const AllocationRow& row, const Vector6d& m, const AllocationBoxes& box) {
  const double a = row.nu.dot(m);
  const double g = (row.D.transpose() * m).norm();
  const double h = 0.5 * (box.u_max - box.u_min), mid = 0.5 * (box.u_max + box.u_min);
  return std::max({-box.u_min * a, -box.u_max * a, h * g - mid * a});
}

double allocation_constant(const AllocationRow& row, const AllocationBoxes& box) {
  return row.nu.dot(box.t_h) + row.nu.norm() * tol::kLpFeasibility * std::max(box.t_h.norm(), 1.0);
}

std::optional<AllocationRowResult> best_allocation_row(const std::vector<std::vector<Vector6d>>& columns,
                                                       const AllocationBoxes& box, const AllocationRow* start,
                                                       double cut, int evaluations) {
  if (columns.empty()) return std::nullopt;
  std::array<double, kVariables> x{};  // zero: D = E/3, ν = 0
  if (start) {  // its D has trace 1 on S already, so the parametrisation gives it back
    std::copy(start->D.data(), start->D.data() + 18, x.begin());
    std::copy(start->nu.data(), start->nu.data() + 6, x.begin() + 18);
  }
  Smoothed s(columns, box);
  s.cut = cut;
  (void)s(x.data(), nullptr);  // the start's exact bound sets the temperature scale
  const double scale = std::max(std::abs(s.best), 1e-9) / static_cast<double>(columns.size());
  nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, kVariables);
  if (!opt) return std::nullopt;
  s.opt = opt;
  nlopt_set_min_objective(opt, smoothed_objective, &s);
  nlopt_set_maxeval(opt, std::max(1, evaluations / static_cast<int>(kTemperatures.size())));
  nlopt_set_ftol_rel(opt, kRelativeImprovement);
  for (double t : kTemperatures) {
    if (s.best <= cut) break;
    s.mu = t * scale;
    x = s.best_x;
    double value = 0.0;
    const nlopt_result res = nlopt_optimize(opt, x.data(), &value);
    if (res == NLOPT_FORCED_STOP) break;
    // Any other outcome (a roundoff-limited line search included) keeps the best exact point seen.
  }
  nlopt_destroy(opt);
  AllocationRowResult out;
  out.row = allocation_row_from(s.best_x.data(), box.subspace_offset);
  double b = allocation_constant(out.row, box);
  for (const auto& cols : columns) {
    double top = -kInf;
    for (const auto& m : cols) top = std::max(top, allocation_term(out.row, m, box));
    b += top;
  }
  if (!std::isfinite(b)) return std::nullopt;
  out.bound = b;
  return out;
}

}  // namespace dodeca::optimize::detail
