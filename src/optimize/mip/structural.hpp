#pragma once
/// @file The structural constraint eqs. (40)–(44) in the mixed-integer model: K w = c over the
/// extended joint list J_V (eq. 41) with K = Σ χ_x k_x (eq. 42), the products χ_x (k_x w)
/// linearised by big-M, ‖w‖ ≤ λ by tangent cuts (cone_cuts.hpp). Internal (see model.hpp).

#include <optional>
#include <vector>

#include "model.hpp"

namespace dodeca::optimize::mip {

/// The structural constraint's data. Scaling (docs/optimize.md): the displacement is ŵ = w/λ
/// (so ‖ŵ‖ ≤ 1, box |ŵ_j| ≤ 1) and loads are in units of c_ref = m g/20 (a joint's weight share),
/// so the balance rows (λ/c_ref) Σ_x (k_x ŵ_x)_d = c_d/c_ref have O(1) load terms and stiffness
/// terms λ k/c_ref (about 1e-2 .. 2e4 at λ = 2 mm). The per-site columns ("ŷ") are the copies ŵ_x
/// of ŵ on site x's joints with `deflection_copies` (box 1), otherwise the products
/// y_{x,d}/c_ref = χ_x (λ/c_ref)(k_x ŵ)_d (box M̂).
struct Structural {
  double lambda = 0.0;    ///< λ (m)
  double load_ref = 1.0;  ///< c_ref (N): scale of the joint loads
  int nj = 0;             ///< |J_V|
  int wv0 = 0;            ///< first column of ŵ (6 nj)
  /// First per-site column of each site (120 columns), −1 for a site that is always occupied (the
  /// root, or every site with fixed positions): there χ_x = 1 and k_x ŵ enters the balance rows directly.
  std::vector<int> y0;
  ExtendedJointList ext;
  std::vector<Vector3> eta;  ///< rotor direction of each option
  std::vector<double> eps;   ///< spin sign of each option
  double k_th = 0.0, k_to = 0.0, weight = 0.0;  ///< weight = m g of one module
  double tol = 0.0, fractional_tol = 0.0;
  bool fixed_placement = false;  ///< every site always occupied (K constant)
  int wv(int j, int c) const { return wv0 + kJointDofs * j + c; }
  int y(int s, int l) const { return y0[static_cast<std::size_t>(s)] + l; }
};

/// K⁺c (m) on J_V for the K of the occupied sites (eq. 42, assembled from k_D) and a load c on J_V:
/// zero on the joints of empty sites. The occupied joints' K, their rigid modes (eq. 21) and the
/// structure library's sparse K⁺ solver. Empty if the placed frame is a mechanism.
[[nodiscard]] VectorX model_displacement(const ExtendedJointList& ext, const std::vector<int>& occupied, const VectorX& c);

/// The hover load c on J_V from the column values x (w_{s,k}, χ_s): linear in the variables; at
/// integral points w_{s,k} = ū b_{s,k} and c is the load of `hover_load`.
[[nodiscard]] VectorX model_load(const Layout& L, const double* x);

/// The exact min-norm ŵ* = K⁺c/λ of the configuration at an integral point x (eqs. 43–44: every
/// feasible ŵ there is ŵ* + null(K) with (ŵ*)ᵀ(null part) = 0, so the tangent cut at a = ŵ*
/// decides ‖K⁺c‖ ≤ λ exactly). Empty for a mechanism.
[[nodiscard]] VectorX exact_w(const Layout& L, const double* x);

/// ‖ŵ*‖ − 1 at an integral point (relative violation of ‖K⁺c‖ ≤ λ); +inf for a mechanism, 0 if off.
[[nodiscard]] double structural_violation(const Layout& L, const double* x);

/// ‖K⁺c‖ (m) by the model's data (J_V, k_D) for a placement (module per site or none) at its
/// uniform hover input ū = n m g/(k_th Σ η_z). NaN for a mechanism or Σ η_z ≤ 0.
[[nodiscard]] double placement_deflection(const ExtendedJointList& ext,
                                          const std::vector<std::optional<ModuleSpec>>& placement,
                                          const ModuleParams& params);

/// Appends the structural columns (ŵ, then the per-site ŷ) and rows to `lp`: the big-M rows of
/// the per-site columns (copies or products), the balance rows K ŵ = c/λ (eq. 43, scaled) without
/// the 6 rows of one root joint, and ŵ ∈ range(K) (zero on empty joints, orthogonal to the
/// rigid modes). The placement bounds of χ must be set already (always-occupied sites get no ŷ).
/// Returns the constraint's data for the cut generator.
[[nodiscard]] std::shared_ptr<const Structural> add_structural_rows(const Layout& L, const ModelData& d,
                                                                    const MipOptions& o, const ModuleParams& params,
                                                                    LinearModel& lp);

}  // namespace dodeca::optimize::mip
