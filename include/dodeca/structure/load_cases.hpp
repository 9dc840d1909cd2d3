#pragma once
/// @file Beyond the paper: physical load cases (hover, full-thrust manoeuvre) with inertia relief,
/// member axial loads and Euler buckling safety factors.
///
/// Loads of module i (its rotor thrust k_th u_i η_i, its rotor drag torque k_to ε_i u_i η_i as in
/// Fact II.6, and its weight −m g e_z) act at the module centre; they are applied to the module's
/// 20 vertex joints as 20 equal shares (statically equivalent: the vertices are symmetric about
/// the centre, so equal forces add no moment). The module mass is lumped at the same joints.
/// Inertia relief: any unbalanced resultant accelerates the free vehicle rigidly; the d'Alembert
/// loads −M Φ α (Φ the rigid modes, α = (ΦᵀMΦ)⁻¹ΦᵀP) make the load exactly balanced (eq. 22)
/// before v = K⁺P (eq. 23). In exact hover α = 0.

#include <string>

#include "dodeca/structure/indicators.hpp"

namespace dodeca::structure {

/// Which load case.
enum class LoadCase {
  kHover,       ///< u = u^h = M_tt⁺ t^h (eq. 10), the minimum-norm hover input
  kFullThrust,  ///< every rotor at u_max (a climbing manoeuvre; inertia relief balances it)
};

[[nodiscard]] const char* to_string(LoadCase c) noexcept;

/// Member buckling under a load case: Euler's critical load with effective-length factor K.
struct BucklingOptions {
  /// Effective-length factor: 1 = pinned–pinned (conservative for the rigid joints of the frame,
  /// which restrain end rotation partially; 0.5 would be fully clamped).
  double effective_length_factor = 1.0;
  [[nodiscard]] std::string validate() const;
};

struct LoadCaseResult {
  std::string name;
  VectorX control_input;      ///< u_i per module
  VectorX load;               ///< balanced joint loads P (6n^jt, N and N m), inertia relief included
  Wrench rigid_acceleration;  ///< α: [a (m/s²); ω̇ (rad/s²)] about the joint centroid
  MatrixX displacement;       ///< 3 × n^jt joint translations (m)
  VectorX axial_load;         ///< n^mb axial loads (N, tension positive)
  double max_displacement_m = 0.0;
  double max_compression_n = 0.0;  ///< largest compressive load (≥ 0)
  double max_tension_n = 0.0;
  int most_compressed_member = -1;
  double euler_critical_load_n = 0.0;  ///< π² E I / (K L)² (all members have the same L)
  /// min over compressed members of P_cr / |N|; +inf (reported as null) if nothing is compressed.
  double min_buckling_safety = 0.0;
  int critical_member = -1;
};

/// Joint loads P (6n^jt, N and N m) of the module loads at control inputs u (one per module):
/// module i's thrust k_th u_i η_i, drag torque k_to ε_i u_i η_i (Fact II.6) and weight −m g e_z,
/// each applied to its 20 vertex joints in 20 equal shares (see the file comment). `frame` must
/// be the frame of `config` (build_frame). No inertia relief: P is balanced only if u hovers.
/// @throws InputError if the frame's module count or u's size differs from the configuration's.
[[nodiscard]] VectorX module_joint_loads(const Configuration& config, const Frame& frame, const VectorX& u);

/// Evaluates a load case on the frame of `config` (fa must be its frame). @throws InputError if
/// fa does not belong to config (joint count), or fa is a mechanism (std::logic_error).
[[nodiscard]] LoadCaseResult evaluate_load_case(const Configuration& config, const FrameAnalysis& fa, LoadCase which,
                                                const BucklingOptions& buckling = {});

}  // namespace dodeca::structure
