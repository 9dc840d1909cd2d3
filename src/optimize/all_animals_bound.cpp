#include "all_animals_bound.hpp"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/optimize/certify.hpp"

namespace dodeca::optimize::detail {

namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
/// Directions w of the objective's subspace tried (Fibonacci sphere).
constexpr int kSphereDirections = 96;
/// Golden-section steps per coordinate of the free part of d, and passes over its three coordinates.
constexpr int kGoldenSteps = 60;
constexpr int kCoordinatePasses = 4;
/// Half-width of the search interval of each free coordinate of d: its terms scale like k_th d_f
/// against the subspace part's k_th ρ, so a few hundred covers every minimiser of a module of
/// a few kilograms.
constexpr double kFreeRange = 200.0;

/// The largest Σ_i ψ(ρ_i) over the arms a connected animal allows, ψ convex and nondecreasing.
template <class Psi>
double largest_arm_total(int n, double arm, double arm_sum, const Psi& psi) {
  if (arm <= 0.0) return n * psi(0.0);
  const int full = std::min(n, static_cast<int>(std::floor(arm_sum / arm)));
  double h = full * psi(arm);
  if (full < n) h += psi(arm_sum - full * arm) + (n - full - 1) * psi(0.0);
  return h;
}

/// One allowed choice at the centre of mass: its column m(0) and its force k_th η.
struct CentredChoice {
  Vector6 column;
  Vector3 force;
};

class AllAnimalsBound {
 public:
  AllAnimalsBound(int n, Objective objective, const ModuleParams& params, const std::vector<int>& allowed)
      : n_(n), off_(objective == Objective::kThrust ? 0 : 3), params_(params),
        arm_(largest_arm(n, params)), arm_sum_(largest_arm_sum(n, params)) {
    for (int r : allowed)
      for (Spin s : {Spin::kCW, Spin::kCCW}) {
        const Wrench m = actuation_column(r, s, Vector3::Zero(), params);
        choices_.push_back({m, m.head<3>()});
      }
    t_h_ = Vector6::Zero();
    t_h_(kFz) = n * params.mass_kg * kGravity;
  }

  double minimum() const {
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kSphereDirections; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / kSphereDirections, rho = std::sqrt(std::max(0.0, 1.0 - z * z));
      Vector6 d = Vector6::Zero();
      d.segment<3>(off_) = Vector3(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
      best = std::min(best, descend(d));
    }
    return best;
  }

 private:
  /// (h − ⟨d, t^h⟩)/‖S d‖ with h the largest sum of the file comment.
  double value(const Vector6& d) const {
    const Vector3 d_tau = d.tail<3>();
    auto psi = [&](double rho) {
      double most = -std::numeric_limits<double>::infinity();
      for (const auto& c : choices_) {
        const double a = d.dot(c.column), b = rho * c.force.cross(d_tau).norm();
        for (double x : {a - b, a + b}) most = std::max(most, std::max(params_.u_min * x, params_.u_max * x));
      }
      return most;
    };
    const double h = largest_arm_total(n_, arm_, arm_sum_, psi);
    return (h - d.dot(t_h_)) / d.segment<3>(off_).norm();
  }

  /// Cyclic golden-section descent over the three coordinates of d outside S (z first: the hover
  /// force's), from zero. Every d gives a valid bound; the descent only makes it smaller.
  double descend(Vector6 d) const {
    const int free = 3 - off_;
    double v = value(d);
    for (int pass = 0; pass < kCoordinatePasses; ++pass)
      for (int k : {2, 0, 1}) {
        const int idx = free + k;
        double lo = -kFreeRange, hi = kFreeRange;
        const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
        auto at = [&](double x) {
          Vector6 e = d;
          e(idx) = x;
          return value(e);
        };
        double x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo), f1 = at(x1), f2 = at(x2);
        for (int s = 0; s < kGoldenSteps; ++s) {
          if (f1 < f2) {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - ratio * (hi - lo);
            f1 = at(x1);
          } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + ratio * (hi - lo);
            f2 = at(x2);
          }
        }
        const double x = f1 < f2 ? x1 : x2, f = std::min(f1, f2);
        if (f < v) {
          d(idx) = x;
          v = f;
        }
      }
    return v;
  }

  int n_, off_;
  const ModuleParams& params_;
  double arm_, arm_sum_;
  std::vector<CentredChoice> choices_;
  Vector6 t_h_;
};

/// Evaluations of the derivative-free minimisation over rows, and its first step in every
/// coordinate (D's entries start at 1/3, ν's at 0: both of order 0.1 at the minimiser).
constexpr int kRowEvaluations = 20000;
constexpr double kInitialStep = 0.05;

struct RowProblem {
  int n;
  Objective objective;
  const ModuleParams* params;
  const std::vector<int>* allowed;
};

double row_objective(unsigned, const double* x, double*, void* data) {
  const auto& p = *static_cast<const RowProblem*>(data);
  const AllocationRow r = allocation_row_from(x, p.objective == Objective::kThrust ? 0 : 3);
  const double b = all_animals_row_bound(p.n, p.objective, *p.params, *p.allowed, r);
  return std::isfinite(b) ? b : std::numeric_limits<double>::max();
}

}  // namespace

double all_animals_row_bound(int n, Objective objective, const ModuleParams& params,
                             const std::vector<int>& allowed_rotors, const AllocationRow& row) {
  AllocationBoxes box;
  box.subspace_offset = objective == Objective::kThrust ? 0 : 3;
  box.t_h(kFz) = n * params.mass_kg * kGravity;
  box.u_min = params.u_min;
  box.u_max = params.u_max;
  const double h = 0.5 * (params.u_max - params.u_min), mid = 0.5 * (params.u_max + params.u_min);
  // Per choice at the centre of mass: a0 = ⟨ν, m(0)⟩, g0 = ‖Dᵀ m(0)‖ and the slopes in ρ.
  struct Slopes {
    double a0, g0, alpha, beta;
  };
  std::vector<Slopes> choices;
  const Eigen::Matrix3d D_tau_t = row.D.bottomRows<3>().transpose();
  for (int r : allowed_rotors)
    for (Spin s : {Spin::kCW, Spin::kCCW}) {
      const Wrench m = actuation_column(r, s, Vector3::Zero(), params);
      const Vector3 f = m.head<3>();
      Eigen::Matrix3d cross;
      cross << 0, -f(2), f(1), f(2), 0, -f(0), -f(1), f(0), 0;
      const Eigen::Matrix3d A = D_tau_t * cross;  // Dᵀ m(p) = Dᵀ m(0) − A p
      const double beta = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>()
                                                       .computeDirect(A.transpose() * A, Eigen::EigenvaluesOnly)
                                                       .eigenvalues()(2)));
      // Rounding of the 3 × 3 eigenvalue, relative: the slope is only ever made larger.
      choices.push_back({row.nu.dot(m), (row.D.transpose() * m).norm(), f.cross(row.nu.tail<3>()).norm(),
                         beta * (1.0 + 1e-12) + 1e-15});
    }
  if (choices.empty()) return std::numeric_limits<double>::infinity();
  auto psi = [&](double rho) {
    double most = -std::numeric_limits<double>::infinity();
    for (const auto& c : choices) {
      const double da = rho * c.alpha;
      most = std::max({most, -params.u_min * c.a0 + std::abs(params.u_min) * da, -params.u_max * c.a0 + std::abs(params.u_max) * da,
                       h * (c.g0 + rho * c.beta) - mid * c.a0 + std::abs(mid) * da});
    }
    return most;
  };
  return allocation_constant(row, box) + largest_arm_total(n, largest_arm(n, params), largest_arm_sum(n, params), psi);
}

double all_animals_rows_bound(int n, Objective objective, const ModuleParams& params,
                              const std::vector<int>& allowed_rotors) {
  constexpr auto kVariables = static_cast<unsigned>(kAllocationRowVariables);
  RowProblem p{n, objective, &params, &allowed_rotors};
  std::array<double, kVariables> x{};  // zero: D = E/3, ν = 0
  double best = row_objective(kVariables, x.data(), nullptr, &p);
  if (nlopt_opt opt = nlopt_create(NLOPT_LN_SBPLX, kVariables)) {
    nlopt_set_min_objective(opt, row_objective, &p);
    nlopt_set_maxeval(opt, kRowEvaluations);
    std::array<double, kVariables> step;
    step.fill(kInitialStep);
    nlopt_set_initial_step(opt, step.data());
    double value = 0.0;
    // Whatever its outcome, x is the best point Sbplx evaluated; it is evaluated again here.
    (void)nlopt_optimize(opt, x.data(), &value);
    nlopt_destroy(opt);
    best = std::min(best, row_objective(kVariables, x.data(), nullptr, &p));
  }
  if (!std::isfinite(best) || best >= std::numeric_limits<double>::max()) return std::numeric_limits<double>::infinity();
  return best + kBoundRounding * std::max(std::abs(best), 1.0);
}

double largest_arm(int n, const ModuleParams& params) {
  return geometry::kNeighbourDistance * params.inradius_m * (n - 1) / 2.0;
}

double largest_arm_sum(int n, const ModuleParams& params) {
  return geometry::kNeighbourDistance * params.inradius_m * (static_cast<double>(n) * n - 1.0) / 3.0;
}

double all_animals_bound(int n, Objective objective, const ModuleParams& params, const std::vector<int>& allowed_rotors) {
  const double b = AllAnimalsBound(n, objective, params, allowed_rotors).minimum();
  return b + kBoundRounding * std::max(std::abs(b), 1.0);
}

}  // namespace dodeca::optimize::detail
