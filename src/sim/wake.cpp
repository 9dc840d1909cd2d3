#include "dodeca/sim/wake.hpp"

#include <cmath>
#include <numbers>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/status.hpp"

namespace dodeca::sim {

std::string WakeOptions::validate() const {
  if (!(disc_radius_m > 0.0) || !std::isfinite(disc_radius_m))
    return "wake.disc_radius_m: must be finite and > 0, got " + std::to_string(disc_radius_m);
  if (!(loss_per_overlap >= 0.0) || !(loss_per_overlap < 1.0))
    return "wake.loss_per_overlap: must be in [0, 1), got " + std::to_string(loss_per_overlap);
  if (!(max_downstream_m > 0.0)) return "wake.max_downstream_m: must be > 0, got " + std::to_string(max_downstream_m);
  return {};
}

double circle_overlap_area(double r, double d) {
  d = std::abs(d);
  if (d >= 2.0 * r) return 0.0;
  return 2.0 * r * r * std::acos(d / (2.0 * r)) - 0.5 * d * std::sqrt(4.0 * r * r - d * d);
}

VectorX wake_overlap(const PlantModel& plant, const WakeOptions& opt) {
  if (const std::string why = opt.validate(); !why.empty()) throw InputError(why);
  const int n = plant.rotors();
  if (static_cast<int>(plant.rotor_positions_m.size()) != n || static_cast<int>(plant.rotor_directions.size()) != n)
    throw InputError("plant.rotor_positions_m: the wake model needs the position and direction of every rotor");
  VectorX o = VectorX::Zero(n);
  const double r = opt.disc_radius_m;
  const double disc = std::numbers::pi * r * r;
  for (int j = 0; j < n; ++j) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      const Vector3& eta = plant.rotor_directions[static_cast<std::size_t>(i)];
      const Vector3 d = plant.rotor_positions_m[static_cast<std::size_t>(j)] -
                        plant.rotor_positions_m[static_cast<std::size_t>(i)];
      const double s = -d.dot(eta);  // downstream distance along the wake (−η_i)
      if (s <= 0.0 || s > opt.max_downstream_m) continue;
      const double rho = (d + s * eta).norm();
      sum += circle_overlap_area(r, rho) / disc;
    }
    o(j) = std::min(1.0, sum);
  }
  return o;
}

VectorX wake_effectiveness(const PlantModel& plant, const WakeOptions& opt) {
  if (!opt.enabled) return VectorX::Ones(plant.rotors());
  return VectorX::Ones(plant.rotors()) - opt.loss_per_overlap * wake_overlap(plant, opt);
}

WakeHoverEstimate wake_hover_estimate(const PlantModel& plant, const WakeOptions& opt) {
  Wrench t_h = Wrench::Zero();
  t_h(kFz) = plant.mass_kg * kGravity;
  WakeOptions on = opt;
  on.enabled = true;
  const VectorX w = wake_effectiveness(plant, on);
  const ActuationMatrix M_w = plant.M_tt * w.asDiagonal();
  WakeHoverEstimate e;
  e.mean_input_nominal = (dynamics::pseudo_inverse(plant.M_tt) * t_h).mean();
  e.mean_input_wake = (dynamics::pseudo_inverse(M_w) * t_h).mean();
  return e;
}

}  // namespace dodeca::sim
