#pragma once
/// @file Rotor-wake thrust-loss model (option, off by default; Section VI.C, Fig. 17, Table II).
///
/// The wake of rotor i is its disc (radius r, centre p_i, normal η_i) swept along −η_i (the
/// direction the rotor pushes air). Rotor j loses the fraction `loss_per_overlap × o_j` of its
/// thrust (and drag torque), where o_j = min(1, Σ_i A_ij / (π r²)) and A_ij is the area common to
/// disc j and the wake of i in the plane normal to η_i (two circles of radius r at the lateral
/// distance), counted when j lies downstream of i by 0 < s ≤ max_downstream_m.
/// Deviation: the paper only reports the effect (≈ 14 % more hover input for configurations with
/// rotor overlap); this geometric model is ours. Tilted target discs are treated as circles.

#include <string>
#include <vector>

#include "dodeca/sim/rigid_body.hpp"

namespace dodeca::sim {

/// Radius of the prototype's 39.3 cm propeller (Section VI.A.b), metres.
inline constexpr double kPropellerRadius = 0.393 / 2.0;

/// Thrust loss of a fully overlapped rotor (0.4235 by bisection, rounded), calibrated so that the three tetrahedron
/// configurations need on average ≈ 14 % more hover input than without wake (Section VI.C); see
/// docs/flight.md for the calibration (tests/sim/wake_test.cpp recomputes it).
inline constexpr double kDefaultWakeLoss = 0.42;

/// Wake interactions beyond this downstream distance are neglected (m): the paper's data
/// suggest interactions between non-adjacent layers are small (Section VI.C); 1.5 layer
/// spacings of the prototype (layer spacing 1.678 × 0.193 m).
inline constexpr double kDefaultWakeReach = 0.486;

struct WakeOptions {
  bool enabled = false;
  double disc_radius_m = kPropellerRadius;
  double loss_per_overlap = kDefaultWakeLoss;
  double max_downstream_m = kDefaultWakeReach;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Area common to two circles of radius r whose centres are d apart.
[[nodiscard]] double circle_overlap_area(double r, double d);

/// Overlap fraction o_j of every rotor (0 = free, 1 = fully in wakes).
[[nodiscard]] VectorX wake_overlap(const PlantModel& plant, const WakeOptions& opt);

/// Thrust effectiveness w_j = 1 − loss × o_j of every rotor (all ones when disabled).
[[nodiscard]] VectorX wake_effectiveness(const PlantModel& plant, const WakeOptions& opt);

/// Static estimate of the hover input with the wake: minimum-norm u with M_tt diag(w) u = t^h,
/// averaged over rotors; and the same without wake. Used for calibration.
struct WakeHoverEstimate {
  double mean_input_nominal = 0.0;
  double mean_input_wake = 0.0;
  [[nodiscard]] double increase() const { return mean_input_wake / mean_input_nominal - 1.0; }
};
[[nodiscard]] WakeHoverEstimate wake_hover_estimate(const PlantModel& plant, const WakeOptions& opt);

}  // namespace dodeca::sim
