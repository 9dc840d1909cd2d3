#pragma once
/// @file The vehicle model of a configuration (Section II.C, Definition III.1). SI units.

#include <string>

#include "dodeca/config/configuration.hpp"
#include "dodeca/status.hpp"
#include "dodeca/types.hpp"

namespace dodeca {

/// Mass m_κ = n m^mdl (eq. 3).
[[nodiscard]] double vehicle_mass(const Configuration& c);

/// Inertia J_κ about the centre of mass, body axes (eq. 4), positions in metres.
[[nodiscard]] Matrix3 vehicle_inertia(const Configuration& c);

/// Thrust matrix M_th = k_th [η_0 … η_{n−1}] (Fact II.6, eq. 5).
[[nodiscard]] Eigen::Matrix<double, 3, Eigen::Dynamic> thrust_matrix(const Configuration& c);

/// Torque matrix M_to = k_to [ε_i η_i] + k_th [p_i × η_i] (Fact II.6, eq. 6), p in metres.
[[nodiscard]] Eigen::Matrix<double, 3, Eigen::Dynamic> torque_matrix(const Configuration& c);

/// Actuation matrix M_tt = [M_th; M_to] (Definition III.1). Column i: wrench per unit u_i.
[[nodiscard]] ActuationMatrix actuation_matrix(const Configuration& c);

/// Hover actuation vector t^h = [0, 0, m_κ g, 0, 0, 0] (eq. 10).
[[nodiscard]] Wrench hover_wrench(const Configuration& c);

/// Singular values of M_tt, descending.
[[nodiscard]] Eigen::VectorXd actuation_singular_values(const ActuationMatrix& M_tt);

/// DOF = rank M_tt (Definition III.1), by SVD: σ_i > tol::kRankRelative · σ_max (rank 6 without it
/// when dynamics::gram_proves_full_rank, the same decision).
[[nodiscard]] int degrees_of_freedom(const ActuationMatrix& M_tt);

/// Result of the hover-feasibility LP.
struct HoverFeasibility {
  bool feasible = false;
  SolveStatus status = SolveStatus::kFailure;
  std::string message;            ///< solver status text or why not feasible
  Eigen::VectorXd u;              ///< a hover input (if feasible): M_tt u = t^h, u in bounds
  double residual = 0.0;          ///< ‖M_tt u − t^h‖_∞ of `u`
  /// Thrust-to-weight margin: the largest λ such that λ t^h is reachable with u in bounds
  /// (an LP; λ ≥ 1 iff hover is feasible). 0 if no positive multiple is reachable.
  double thrust_to_weight = 0.0;
};

/// Is t^h ∈ T = {M_tt u | u_min ≤ u ≤ u_max} (Definition III.3)? Solved as an LP with Clp.
[[nodiscard]] HoverFeasibility hover_feasibility(const Configuration& c);

/// Everything `dodeca info` reports, computed once.
struct VehicleSummary {
  std::string name;
  int modules = 0;
  int layers = 0;
  int dof = 0;
  double mass_kg = 0.0;
  Matrix3 inertia_kgm2 = Matrix3::Zero();
  Vector3 center_of_mass = Vector3::Zero();  ///< always 0 by construction; reported as a check
  ActuationMatrix actuation_matrix;
  Eigen::VectorXd singular_values;
  HoverFeasibility hover;
  Eigen::VectorXd rotor_tilts_deg;
  Eigen::VectorXd hover_input_pinv;  ///< u^h = M_tt⁺ t^h (minimum-norm hover input)
};

[[nodiscard]] VehicleSummary summarize(const Configuration& c);

}  // namespace dodeca
