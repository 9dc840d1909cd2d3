#include "all_animals_bound.hpp"

#include <algorithm>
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
    double h = 0.0;
    if (arm_ <= 0.0) {
      h = n_ * psi(0.0);
    } else {
      const int full = std::min(n_, static_cast<int>(std::floor(arm_sum_ / arm_)));
      h = full * psi(arm_);
      if (full < n_) h += psi(arm_sum_ - full * arm_) + (n_ - full - 1) * psi(0.0);
    }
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

}  // namespace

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
