#pragma once
/// @file Physical parameters of one module (docs/module_model.md). SI units.

#include <string>

#include "dodeca/types.hpp"

namespace dodeca {

/// Standard gravity g (m/s²), eq. (10).
inline constexpr double kGravity = 9.80665;

/// The documented estimate of the prototype module's own inertia (kg m²), from its components:
/// see docs/module_model.md. Isotropic, as the icosahedral frame's is exactly.
[[nodiscard]] Matrix3 prototype_module_inertia();

/// Frame member section: a thick-walled circular tube (Section IV.A, docs/module_model.md).
struct TubeParams {
  double outer_diameter_m = 0.010;
  double wall_m = 0.001;
  double youngs_modulus_pa = 70e9;
  double shear_modulus_pa = 13.5e9;
  /// Reason the section is invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Parameters of one module (defaults: preset "prototype"), identical for all modules of a vehicle.
/// Control input u = normalised squared rotor speed in [u_min, u_max].
struct ModuleParams {
  std::string preset = "prototype";
  double mass_kg = 1.7;
  /// Inertia about the module centre, body axes (kg m²). Used as J^mdl in eq. (4).
  Matrix3 inertia_kgm2 = prototype_module_inertia();
  /// Frame inradius in metres: converts the geometry's inradius units to SI.
  double inradius_m = 0.193;
  double thrust_coefficient_n = 55.6;   ///< k_th: thrust at u = 1 (N)
  double torque_coefficient_nm = 0.89;  ///< k_to: drag torque at u = 1 (N m)
  double u_min = 0.0;
  double u_max = 1.0;
  TubeParams tube;

  /// Reason the parameters are invalid ("module.mass_kg: must be > 0, got -1"), or empty.
  [[nodiscard]] std::string validate() const;
};

/// Parameters of a named preset ("prototype"). @throws InputError for an unknown name.
[[nodiscard]] ModuleParams module_preset(const std::string& name);

}  // namespace dodeca
